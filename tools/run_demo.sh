#!/usr/bin/env bash
# The main job on the built-in demo: set up, build, simulate the demo data set
# (once; cached by the content of the world file and its seed), run slam_app.
# Outputs land in out/demo/ (see README.md for what each file is).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/build.sh"
build="${SLAM_BUILD_DIR:-$root/build}"
world="$root/config/sim/demo.ini"
data="$build/demo_data"
key="$(sha256sum "$world" | cut -d' ' -f1)"
if [ "$(cat "$data/.world_hash" 2>/dev/null)" != "$key" ]; then
  echo "run_demo: simulating the demo data set into $data"
  rm -rf "$data.tmp"
  "$build/tools/slam_sim/slam_sim" --ini "$world" --out "$data.tmp"
  echo "$key" > "$data.tmp/.world_hash"
  rm -rf "$data"
  mv "$data.tmp" "$data"
else
  echo "run_demo: demo data set is up to date in $data"
fi
"$build/apps/slam_app/slam_app" --ini "$root/config/demo.ini" --set "input.path=$data" --out "$root/out/demo" "$@"
echo "run_demo: results in $root/out/demo"
