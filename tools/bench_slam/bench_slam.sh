#!/usr/bin/env bash
# SLAM benchmark on a simulated world: accuracy (ATE vs ground truth and vs
# dead reckoning, map walls), speed and peak RSS for several particle counts,
# the single-map mode, and MRPT's own rbpf-slam on the same data.
#   tools/bench_slam/bench_slam.sh [--world hallway] [--out DIR] [--particles "30 100 300 1000"]
#       [--repeat N] [--no-single] [--no-mrpt] [--mrpt-particles 100] [--set SECTION.KEY=VALUE]...
#       [--docs FILE | --no-docs]
# Results: OUT/results.json, and docs/bench/slam.json (--docs elsewhere, --no-docs none; a run
# with --set overrides writes no docs file unless --docs is given), from which
# tools/make_readme_tables.py makes the README's table.
# Each row: wall s (best of --repeat runs; other engineers may share the
# machine), CPU s (user + sys of that run), lidar scans per wall second, peak
# RSS, aligned ATE of the estimate and of dead reckoning, their ratio, the
# map's wall recall/precision and the filter's stage timers. --set overrides
# go to every slam_app run (e.g. slam.max_clear_range=15).
# Needs slam_app, slam_sim, slam_eval (and log2rawlog for MRPT) built in $SLAM_BUILD_DIR (default build/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${SLAM_BUILD_DIR:-$root/build}"
world=hallway out=/tmp/bench_slam particles="30 100 300 1000" mrpt=1 single=1 repeat=1 mrpt_particles=100
extra=() docs="$root/docs/bench/slam.json" docs_set=0
mkdir -p "${TMPDIR:-/tmp}"
meta="$(mktemp)"
python3 "$root/tools/bench_meta.py" start "$meta" "$0" "$@"
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --particles) particles="$2"; shift 2 ;;
    --no-mrpt) mrpt=0; shift ;;
    --no-single) single=0; shift ;;
    --repeat) repeat="$2"; shift 2 ;;
    --mrpt-particles) mrpt_particles="$2"; shift 2 ;;
    --set) extra+=("$2"); shift 2 ;;
    --docs) docs="$2"; docs_set=1; shift 2 ;;
    --no-docs) docs=""; docs_set=1; shift ;;
    *) echo "bench_slam.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ "$docs_set" = 0 ] && [ "${#extra[@]}" -gt 0 ] && docs=""
data="$out/data_$world"
mkdir -p "$out"
rows="$out/rows.jsonl"
: > "$rows"
if [ ! -f "$data/ground_truth/lidar.tum" ]; then
  "$build/tools/slam_sim/slam_sim" --ini "$root/config/sim/$world.ini" --out "$data" >&2
fi
gt="$data/ground_truth/lidar.tum"
dataset=$(awk -F= '/^\[/ {sec = $0} sec == "[world]" && $1 ~ /^ *dataset *$/ {gsub(/[ \t]/, "", $2); print $2; exit}' \
  "$root/config/sim/$world.ini")
dataset="${dataset:-20}"
ate() {  # aligned ATE RMSE (m) of a TUM file
  "$build/tools/slam_eval/slam_eval" --estimate "$1" --ground-truth "$gt" | awk '/aligned  :/ {print $4; exit}'
}
run() {  # name, then --set overrides
  local name="$1"; shift
  local dir="$out/$name"
  local sets=()
  for kv in "${extra[@]}" "$@"; do sets+=(--set "$kv"); done
  local best="" k
  for ((k = 0; k < repeat; k++)); do
    /usr/bin/time -f "%e %U %S %M" -o "$dir.time.$k" "$build/apps/slam_app/slam_app" --ini "$root/config/demo.ini" \
      --quiet --set "input.path=$data" --set "input.dataset=$dataset" --set input.use_camera=false "${sets[@]}" --out "$dir"
    if [ -z "$best" ] || awk -v a="$(cut -d' ' -f1 "$dir.time.$k")" -v b="$(cut -d' ' -f1 "$best")" 'BEGIN{exit !(a < b)}'; then
      best="$dir.time.$k"
    fi
  done
  cp "$best" "$dir.time"
  read -r wall user sys rss_kib < "$dir.time"
  local a d map
  a=$(ate "$dir/trajectory.tum")
  d=$(ate "$dir/dead_reckoning.tum")
  map=$(python3 "$root/tools/bench_slam/map_check.py" "$dir" "$data/ground_truth")
  python3 - "$name" "$wall" "$user" "$sys" "$rss_kib" "$a" "$d" "$map" "$dir/summary.json" "$rows" "$*" <<'PY'
import json, sys
name, wall, user, sys_s, rss, ate, dr, mp, summ, rows, sets = sys.argv[1:]
s = json.load(open(summ)); sl = s.get('slam', {})
m = json.loads(mp)
scans = sl.get('scans_processed', 0)
with open(rows, 'a') as f:
    f.write(json.dumps({"run": name, "sets": sets.split(), "wall_s": float(wall), "cpu_s": float(user) + float(sys_s),
                        "peak_rss_mib": int(rss) / 1024, "ate_m": float(ate), "dead_reckoning_ate_m": float(dr),
                        "particles": sl.get('particles'), "single_map": sl.get('single_map'), "scans": scans,
                        "wall_recall_1cell": m['wall_recall_1cell'],
                        "occupied_precision_1cell": m['occupied_precision_1cell']}) + "\n")
print(f"{name:22s} wall {float(wall):7.2f} s  cpu {float(user) + float(sys_s):7.2f} s  {scans / max(float(wall), 1e-9):6.0f} scans/s  "
      f"rss {int(rss)/1024:7.1f} MiB  ATE {float(ate)*100:6.2f} cm  "
      f"DR {float(dr)*100:6.1f} cm  DR/ATE {float(dr)/max(float(ate),1e-9):6.1f}x  updates {sl.get('updates',0):.0f}  "
      f"resamplings {sl.get('resample_count',0):.0f}  walls recall {m['wall_recall_1cell']:.3f} precision {m['occupied_precision_1cell']:.3f}  "
      f"stages {json.dumps({k: round(v, 2) for k, v in sl.get('stage_seconds', {}).items()})}")
PY
}
echo "world $world: $(grep -c -v '^#' "$gt") lidar stamps, $(awk '!/^#/ {if (!t0) t0 = $1; t1 = $1} END {printf "%.1f", t1 - t0}' "$gt") s"
for n in $particles; do run "rbpf_p$n" "slam.particles=$n"; done
[ "$single" = 1 ] && run single_map_p100 slam.particles=100 slam.single_map=true
if [ "$mrpt" = 1 ]; then
  if [ -x "$build/tools/log2rawlog/log2rawlog" ] && command -v rbpf-slam >/dev/null; then
    # The same data as an action-observation rawlog: odometry at the scan
    # stamps from the encoders and the IMU, as slam_app computes it.
    rawlog="$out/${world}.rawlog"
    [ -f "$rawlog" ] || "$build/tools/log2rawlog/log2rawlog" --ece276a "$data" --dataset "$dataset" --lidar-x 0.30 \
      --out "$rawlog" >&2
    if SLAM_BUILD_DIR="$build" "$root/tools/baseline/mrpt_rbpf_slam.sh" --rawlog "$rawlog" --out "$out/mrpt" \
        --particles "$mrpt_particles" >/dev/null 2>"$out/mrpt.err"; then
      read -r mwall mrss < "$out/mrpt/time.raw"  # rbpf-slam is single-threaded: CPU ~ wall
      ma=$(ate "$out/mrpt/trajectory.tum")
      printf '{"run": "mrpt_rbpf_slam_p%s", "mrpt": true, "particles": %s, "wall_s": %s, "peak_rss_mib": %s, "ate_m": %s}\n' \
        "$mrpt_particles" "$mrpt_particles" "$mwall" "$(awk -v r="$mrss" 'BEGIN {print r / 1024}')" "$ma" >> "$rows"
      awk -v n="mrpt_rbpf_slam_p$mrpt_particles" -v w="$mwall" -v r="$mrss" -v a="$ma" \
        -v ours="$(cut -d' ' -f1 "$out/rbpf_p100.time" 2>/dev/null || echo 0)" 'BEGIN {
        printf "%-22s wall %7.2f s  rss %7.1f MiB  ATE %6.2f cm", n, w, r / 1024, a * 100
        if (ours > 0) printf "  wall / ours(p100) %.1fx", w / ours
        printf "\n" }'
    else
      echo "mrpt rbpf-slam: failed: $(head -c 300 "$out/mrpt.err")"
    fi
  else
    echo "mrpt rbpf-slam: skipped (needs log2rawlog and rbpf-slam)"
  fi
fi
python3 - "$rows" "$out/results.json.tmp" "$world" "$gt" <<'PY'
import json, sys
rows, out, world, gt = sys.argv[1:]
stamps = [float(l.split()[0]) for l in open(gt) if l.strip() and not l.startswith('#')]
json.dump({"world": world, "lidar_scans": len(stamps), "data_s": max(stamps) - min(stamps),
           "runs": [json.loads(l) for l in open(rows)]}, open(out, "w"), indent=1)
PY
python3 "$root/tools/bench_meta.py" finish "$meta" "$out/results.json.tmp" "$out/results.json"
rm -f "$out/results.json.tmp" "$meta"
if [ -n "$docs" ]; then
  mkdir -p "$(dirname "$docs")"
  cp "$out/results.json" "$docs"
  echo "results: $out/results.json, $docs"
fi
