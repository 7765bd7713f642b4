#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in their own build folder
# and runs each for the given time with seed corpora made on the fly.
#   tools/fuzz/run.sh [seconds per target, default 60]
# SLAM_FUZZ_SEED (default 1) fixes libFuzzer's random seed, so a CI run is repeatable;
# SLAM_FUZZ_SEED=0 lets libFuzzer pick one (a longer campaign off CI).
# Exits non-zero if any target crashes, leaks, hangs or trips a sanitizer;
# reproducers are kept as build-fuzz/run/crash-<target>-*.
set -euo pipefail
seconds="${1:-60}"
seed="${SLAM_FUZZ_SEED:-1}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build="${SLAM_FUZZ_BUILD_DIR:-$here/../../build-fuzz}"
command -v clang++ >/dev/null || { echo "run.sh: clang++ not found (tools/setup.sh --with-fuzz)" >&2; exit 2; }

generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j 2

work="$build/run"
rm -rf "$work"
mkdir -p "$work"
"$build/make_seeds" "$work/seeds"

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=()
for target in npy npz carmen cdr png rawlog bag; do
  dict=()
  [ "$target" = npz ] && dict=(-dict="$work/seeds/npy.dict")
  [ -f "$work/seeds/$target.dict" ] && dict=(-dict="$work/seeds/$target.dict")
  mkdir -p "$work/corpus-$target"
  # Past findings (tools/fuzz/findings/<target>-*) are replayed first, so a fixed one stays fixed.
  findings=("$here/findings/$target"-*)
  if [ -e "${findings[0]}" ] && ! "$build/fuzz_$target" "${findings[@]}" > "$work/findings_$target.log" 2>&1; then
    failed+=("$target (a past finding)")
    tail -n 40 "$work/findings_$target.log"
  fi
  echo "=== fuzz_$target for ${seconds}s"
  if ! "$build/fuzz_$target" -max_total_time="$seconds" -seed="$seed" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 "${dict[@]}" -artifact_prefix="$work/crash-$target-" \
      "$work/corpus-$target" "$work/seeds/$target" > "$work/fuzz_$target.log" 2>&1; then
    failed+=("$target")
    tail -n 60 "$work/fuzz_$target.log"
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$work/fuzz_$target.log" || true
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "run.sh: FAILED: ${failed[*]} (reproducers: $work/crash-*)" >&2
  exit 1
fi
echo "run.sh: all fuzz targets ran ${seconds}s without findings"
