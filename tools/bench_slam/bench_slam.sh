#!/usr/bin/env bash
# SLAM benchmark on a simulated world: accuracy (ATE vs ground truth and vs
# dead reckoning, map walls), speed and peak RSS for several particle counts,
# the single-map mode, and MRPT's own rbpf-slam on the same data.
#   tools/bench_slam/bench_slam.sh [--world hallway] [--out DIR] [--particles "30 100 300 1000"] [--no-mrpt]
# Needs slam_app, slam_sim, slam_eval (and log2rawlog for MRPT) built in $SLAM_BUILD_DIR (default build/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${SLAM_BUILD_DIR:-$root/build}"
world=hallway out=/tmp/bench_slam particles="30 100 300 1000" mrpt=1
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --particles) particles="$2"; shift 2 ;;
    --no-mrpt) mrpt=0; shift ;;
    *) echo "bench_slam.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
data="$out/data_$world"
mkdir -p "$out"
if [ ! -f "$data/ground_truth/lidar.tum" ]; then
  "$build/tools/slam_sim/slam_sim" --ini "$root/config/sim/$world.ini" --out "$data" >&2
fi
gt="$data/ground_truth/lidar.tum"
ate() {  # aligned ATE RMSE (m) of a TUM file
  "$build/tools/slam_eval/slam_eval" --estimate "$1" --ground-truth "$gt" | awk '/aligned  :/ {print $4; exit}'
}
run() {  # name, then --set overrides
  local name="$1"; shift
  local dir="$out/$name"
  local sets=()
  for kv in "$@"; do sets+=(--set "$kv"); done
  /usr/bin/time -f "%e %M" -o "$dir.time" "$build/apps/slam_app/slam_app" --ini "$root/config/demo.ini" --quiet \
    --set "input.path=$data" --set input.use_camera=false "${sets[@]}" --out "$dir"
  read -r wall rss_kib < "$dir.time"
  local a d map
  a=$(ate "$dir/trajectory.tum")
  d=$(ate "$dir/dead_reckoning.tum")
  map=$(python3 "$root/tools/bench_slam/map_check.py" "$dir" "$data/ground_truth")
  python3 - "$name" "$wall" "$rss_kib" "$a" "$d" "$map" "$dir/summary.json" <<'PY'
import json, sys
name, wall, rss, ate, dr, mp, summ = sys.argv[1:]
s = json.load(open(summ)); sl = s.get('slam', {})
m = json.loads(mp)
print(f"{name:22s} wall {float(wall):7.2f} s  rss {int(rss)/1024:7.1f} MiB  ATE {float(ate)*100:6.2f} cm  "
      f"DR {float(dr)*100:6.1f} cm  DR/ATE {float(dr)/max(float(ate),1e-9):6.1f}x  updates {sl.get('updates',0):.0f}  "
      f"resamplings {sl.get('resample_count',0):.0f}  walls recall {m['wall_recall_1cell']:.3f} precision {m['occupied_precision_1cell']:.3f}  "
      f"stages {json.dumps(sl.get('stage_seconds',{}))}")
PY
}
echo "world $world: $(grep -c -v '^#' "$gt") lidar stamps"
for n in $particles; do run "rbpf_p$n" "slam.particles=$n"; done
run single_map_p100 slam.particles=100 slam.single_map=true
if [ "$mrpt" = 1 ]; then
  if [ -x "$build/tools/log2rawlog/log2rawlog" ] && command -v rbpf-slam >/dev/null; then
    # log2rawlog reads CARMEN logs only so far; the baseline is reported as skipped until it takes this data.
    if SLAM_BUILD_DIR="$build" "$root/tools/baseline/mrpt_rbpf_slam.sh" --log "$data" --out "$out/mrpt" \
        --particles 100 --laser-x 0.30 >/dev/null 2>"$out/mrpt.err"; then
      echo "mrpt rbpf-slam p100    wall/rss: $(cat "$out/mrpt/time.txt" 2>/dev/null || cat "$out/mrpt/time.raw")  ATE $(ate "$out/mrpt/trajectory.tum") m"
    else
      echo "mrpt rbpf-slam: failed: $(head -c 300 "$out/mrpt.err")"
    fi
  else
    echo "mrpt rbpf-slam: skipped (needs log2rawlog and rbpf-slam)"
  fi
fi
