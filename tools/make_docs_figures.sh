#!/usr/bin/env bash
# Regenerates the README's figures from the built-in demo:
#   docs/demo_map.png      occupancy map (white free, black walls) with the
#                          SLAM path in red and dead reckoning in blue
#   docs/demo_texture.png  floor texture map with the estimated path
# Runs tools/run_demo.sh (set up, build, simulate once, slam_app into
# out/demo; extra arguments go to slam_app, e.g. --set slam.particles=30) and
# copies its map.png and texture_path.png: the viewing images, each 5 cm map
# cell a block of pixels (the demo's 10 x 8 m floor gives ~1 800 x 1 300 px);
# each must stay under 1 MB for the README.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/run_demo.sh" "$@"
mkdir -p "$root/docs"
limit=$((1024 * 1024))
copy() {  # source name in out/demo, target name in docs/
  local src="$root/out/demo/$1" dst="$root/docs/$2"
  [ -f "$src" ] || { echo "make_docs_figures: $src was not written" >&2; exit 1; }
  local size
  size=$(stat -c %s "$src")
  if [ "$size" -ge "$limit" ]; then
    echo "make_docs_figures: $src is $size bytes (limit $limit); not copied" >&2
    exit 1
  fi
  cp "$src" "$dst"
  echo "make_docs_figures: $dst ($size bytes)"
}
copy map.png demo_map.png
copy texture_path.png demo_texture.png
