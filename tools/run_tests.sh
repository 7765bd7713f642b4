#!/usr/bin/env bash
# Set up, build and run the whole test suite (ctest), then the fuzz targets
# for a bounded time with AddressSanitizer and UBSan.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/tools/build.sh" --with-fuzz --with-mcap
build="${SLAM_BUILD_DIR:-$root/build}"
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure
if [ -x "$root/tools/fuzz/run.sh" ] || [ -f "$root/tools/fuzz/run.sh" ]; then
  bash "$root/tools/fuzz/run.sh" "${SLAM_FUZZ_SECONDS:-60}"
fi
