#!/usr/bin/env bash
# Runs MRPT's own rbpf-slam (Debian mrpt-apps) headless on a CARMEN log or an
# ECE276A-format folder converted with our io module, with the settings of
# MRPT's shipped gridmapping_RBPF_ICPbased_intel.ini (ICP-based proposal).
#   tools/baseline/mrpt_rbpf_slam.sh --log LOG|--rawlog FILE --out DIR [--particles 20] [--laser-x M]
# Writes DIR/trajectory.tum (rbpf-slam's estimate at every step, laser stamps),
# DIR/time.txt (wall seconds and peak RSS, from /usr/bin/time) and rbpf-slam's logs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${SLAM_BUILD_DIR:-$root/build}"
log="" rawlog="" out="" particles=20 laser_x=0
while [ $# -gt 0 ]; do
  case "$1" in
    --log) log="$2"; shift 2 ;;
    --rawlog) rawlog="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --particles) particles="$2"; shift 2 ;;
    --laser-x) laser_x="$2"; shift 2 ;;
    *) echo "mrpt_rbpf_slam.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] && { [ -n "$log" ] || [ -n "$rawlog" ]; } || { echo "usage: $0 --log LOG|--rawlog FILE --out DIR" >&2; exit 2; }
template=/usr/share/mrpt/config_files/rbpf-slam/gridmapping_RBPF_ICPbased_intel.ini
command -v rbpf-slam >/dev/null && [ -f "$template" ] || {
  echo "mrpt_rbpf_slam.sh: needs rbpf-slam and $template: run tools/setup.sh --with-baseline" >&2; exit 1; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"
if [ -z "$rawlog" ]; then
  rawlog="$out/input.rawlog"
  "$build/tools/log2rawlog/log2rawlog" --in "$log" --out "$rawlog" --odometry odom --laser-x "$laser_x" >&2
fi
# Headless: no window, no 3-D scene, no per-step images.
sed -e "s|^rawlog_file=.*|rawlog_file=$rawlog|" \
    -e "s|^logOutput_dir=.*|logOutput_dir=$out/rbpf|" \
    -e 's|^SHOW_PROGRESS_IN_WINDOW=.*|SHOW_PROGRESS_IN_WINDOW=0|' \
    -e 's|^SAVE_3D_SCENE=.*|SAVE_3D_SCENE=0|' \
    -e 's|^SAVE_MAP_IMAGES=.*|SAVE_MAP_IMAGES=0|' \
    -e 's|^verbosity_level.*|verbosity_level = WARN|' \
    -e "s|^sampleSize=.*|sampleSize=$particles|" "$template" > "$out/rbpf-slam.ini"
/usr/bin/time -f "%e %M" -o "$out/time.raw" rbpf-slam "$out/rbpf-slam.ini" > "$out/rbpf-slam.log" 2>&1
read -r wall rss_kib < "$out/time.raw"
printf 'wall_s %s\npeak_rss_mib %.1f\n' "$wall" "$(echo "$rss_kib / 1024" | bc -l)" > "$out/time.txt"
# log_estimated_path.txt rows: step x y z yaw pitch roll timestamp.
awk '!/^%/ && NF >= 8 {printf "%.6f %s %s 0 0 0 %.9f %.9f\n", $8, $2, $3, sin($5/2), cos($5/2)}' \
  "$out/rbpf/log_estimated_path.txt" > "$out/trajectory.tum"
cat "$out/time.txt"
