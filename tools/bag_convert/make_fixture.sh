#!/usr/bin/env bash
# Regenerates the ROS 2 bag test fixture tests/data/sim_ros2/bag/ from the
# simulator (world tests/data/sim_ros2/sim.ini) with bag_convert, plus the
# ground truth the fixture test compares with. Build first (tools/build.sh).
#   tools/bag_convert/make_fixture.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${SLAM_BUILD_DIR:-$root/build}"
fixture="$root/tests/data/sim_ros2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$build/tools/slam_sim/slam_sim" --ini "$fixture/sim.ini" --out "$work/sim"
rm -rf "$fixture/bag"
# 10 Hz odometry, 25 Hz IMU: what small robots publish, and a small file.
"$build/tools/bag_convert/bag_convert" --ece276a "$work/sim" --dataset 20 --out "$fixture/bag" \
  --odom-every 4 --imu-every 2
cp "$work/sim/ground_truth/lidar.tum" "$fixture/ground_truth_lidar.tum"
du -sh "$fixture/bag"
