#!/usr/bin/env bash
# Installs dependencies (tools/setup.sh) and builds the project into build/.
# Extra arguments go to tools/setup.sh (e.g. --with-fuzz).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/setup.sh" "$@"
build="${SLAM_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"
