#!/usr/bin/env bash
# Texture benchmark on simulated data (tools/slam_sim): colour error against the
# true floor texture with ground-truth poses and with the SLAM estimate, the
# RANSAC plane fit against the height threshold on a ramp, and speed on a
# course-size run (texture frames/s against the SLAM stage; 3-D export separately).
#
# usage: tools/bench_texture/bench_texture.sh BUILD_DIR OUT_DIR [--quick]
#   BUILD_DIR must hold slam_sim, slam_app and texture_error
#   (ninja -C BUILD_DIR slam_sim slam_app texture_error).
#   --quick skips the course-size speed run.
# Writes OUT_DIR/bench.json and prints a table.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$(cd "${1:?usage: bench_texture.sh BUILD_DIR OUT_DIR [--quick]}" && pwd)"
out="${2:?usage: bench_texture.sh BUILD_DIR OUT_DIR [--quick]}"
quick="${3:-}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
sim="$build/tools/slam_sim/slam_sim"
app="$build/apps/slam_app/slam_app"
err="$build/tools/bench_texture/texture_error"
for exe in "$sim" "$app" "$err"; do
  [[ -x "$exe" ]] || { echo "bench_texture: $exe not built" >&2; exit 1; }
done
flat_ini="$root/config/sim/demo.ini"
ramp_ini="$here/ramp.ini"
ramp_region="3.6 0.4 7.2 1.6"  # the ramp's footprint (inner part) in ramp.ini
course_ini="$here/course.ini"

simulate() {  # name ini
  [[ -f "$out/$1/data/ground_truth/trajectory.tum" ]] && return 0
  echo "== simulating $1" >&2
  "$sim" --ini "$2" --out "$out/$1/data" --quiet
}

# run NAME DATA CASE key=value... : slam_app with the camera on; CASE names the output folder.
run() {
  local name="$1" data="$2" case="$3"
  shift 3
  local ini="$out/$name/$case.ini"
  {
    printf '[input]\nformat = ece276a\npath = %s\ndataset = 20\nuse_camera = true\n[texture]\n' "$data"
    for kv in "$@"; do printf '%s = %s\n' "${kv%%=*}" "${kv#*=}"; done
  } >"$ini"
  echo "== $name / $case" >&2
  "$app" --ini "$ini" --out "$out/$name/$case" --quiet
}

# The estimate's frame is the robot's start pose: place its texture with the true start pose.
start_pose() {  # name -> "x y yaw" of the first ground-truth pose
  awk '!/^#/ && NF == 8 { printf "%s %s %.9f\n", $2, $3, atan2(2 * ($8 * $7 + $5 * $6), 1 - 2 * ($6 * $6 + $7 * $7)); exit }' \
    "$out/$1/data/ground_truth/trajectory.tum"
}

score() {  # name case [region] -> JSON
  local frame="0 0 0"
  [[ "$2" == slam_* ]] && frame="$(start_pose "$1")"
  "$err" "$out/$1/$2/texture.yaml" "$out/$1/data/ground_truth/floor_texture.yaml" 0.15 $frame ${3:-}
}

simulate flat "$flat_ini"
simulate ramp "$ramp_ini"
truth_flat="$out/flat/data/ground_truth/trajectory.tum"
truth_ramp="$out/ramp/data/ground_truth/trajectory.tum"
run flat "$out/flat/data" truth_ransac trajectory="$truth_flat" floor_method=ransac
run flat "$out/flat/data" truth_height trajectory="$truth_flat" floor_method=height
run flat "$out/flat/data" slam_ransac floor_method=ransac
run ramp "$out/ramp/data" truth_ransac trajectory="$truth_ramp" floor_method=ransac
run ramp "$out/ramp/data" truth_height trajectory="$truth_ramp" floor_method=height
run ramp "$out/ramp/data" slam_ransac floor_method=ransac
run ramp "$out/ramp/data" slam_height floor_method=height


cases="flat/truth_ransac flat/truth_height flat/slam_ransac ramp/truth_ransac ramp/truth_height ramp/slam_ransac ramp/slam_height"
if [[ "$quick" != "--quick" ]]; then
  simulate course "$course_ini"
  run course "$out/course/data" truth_ransac trajectory="$out/course/data/ground_truth/trajectory.tum" stride=2
  run course "$out/course/data" slam_ransac stride=2
  run course "$out/course/data" slam_3d stride=2 export_3d=true
  cases="$cases course/truth_ransac course/slam_ransac"
fi

{
  echo "{"
  for c in $cases; do
    echo "\"$c\": $(score "${c%/*}" "${c#*/}"),"
  done
  for c in ramp/truth_ransac ramp/truth_height ramp/slam_ransac ramp/slam_height; do
    echo "\"$c@ramp\": $(score "${c%/*}" "${c#*/}" "$ramp_region"),"
  done
  echo "\"end\": null}"
} >"$out/errors.json"

python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
errors = json.load(open(os.path.join(out, "errors.json")))
errors.pop("end")
print("%-22s %7s %8s %6s %s" % ("case", "cells", "coverage", "MAE", "best shift (cells)"))
for k, e in errors.items():
    cov = "%.3f" % e["coverage"] if "coverage" in e else "-"
    print("%-22s %7d %8s %6.2f %.2f  (MAE there %.2f)" % (k, e["cells"], cov, e["mae"], e["best_shift_cells"],
                                                       e["mae_at_best_shift"]))
bench = {"errors": errors}
for case in ("slam_ransac", "slam_3d"):
    p = os.path.join(out, "course", case, "summary.json")
    if not os.path.exists(p):
        continue
    s = json.load(open(p))
    t, st = s["texture"], s["stages"]
    slam_s = st.get("slam_s")
    cpu_ms = t.get("cpu_ms_per_frame")  # CPU per frame over all texture threads (load-independent)
    bench[case] = {"frames": t["frames_textured"], "frames_per_s": t["frames_per_s"], "cpu_ms_per_frame": cpu_ms,
                   "texture_s": st["texture_s"],
                   "slam_s": slam_s, "export_3d_gather_s": t.get("export_3d_gather_s"),
                   "export_3d_write_s": t.get("export_3d_write_s"), "peak_rss_mib": s["peak_rss_mib"]}
    print("course/%s: %d frames, %.1f frames/s, %s ms CPU/frame, texture stage %.1f s, SLAM stage %s s%s" % (
        case, t["frames_textured"], t["frames_per_s"], "%.2f" % cpu_ms if cpu_ms is not None else "n/a",
        st["texture_s"],
        "%.1f" % slam_s if slam_s is not None else "n/a (no SLAM stage in this build)",
        ", 3-D gather %.1f s + write %.1f s" % (t["export_3d_gather_s"], t["export_3d_write_s"])
        if t.get("export_3d") else ""))
json.dump(bench, open(os.path.join(out, "bench.json"), "w"), indent=1)
PY
