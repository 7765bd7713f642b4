// bench_refine: runs the pose-graph refinement on a CARMEN log, starting from
// its raw odometry, and writes the initial and refined trajectories (TUM,
// stamped with the laser stamps) for tools/slam_eval.
//
// Usage:
//   bench_refine --log FILE.clf[.gz] --out REFINED.tum [--init-out ODOM.tum]
//                [--laser-x M] [--odom interp|flaser] [--set NAME=VALUE ...]
//                [--map-out MAP.png]
//
//   --odom interp   odometry interpolated from the ODOM lines at each scan
//                   stamp (default; fits the scans better where the FLASER
//                   pose lags);  flaser: the pose stored with each scan.
//   --set           overrides a RefineOptions field (names as in refine.hpp).
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pose_graph/refine.hpp"

namespace {

using slam::pose_graph::RefineOptions;

std::map<std::string, std::function<void(RefineOptions&, double)>> option_table() {
  std::map<std::string, std::function<void(RefineOptions&, double)>> t;
#define SLAM_OPT(name) t[#name] = [](RefineOptions& o, double v) { o.name = static_cast<decltype(o.name)>(v); }
  SLAM_OPT(keyframe_distance); SLAM_OPT(keyframe_angle); SLAM_OPT(min_range); SLAM_OPT(max_range);
  SLAM_OPT(match_voxel); SLAM_OPT(grid_resolution); SLAM_OPT(grid_sigma); SLAM_OPT(local_map_keyframes);
  SLAM_OPT(local_linear_window); SLAM_OPT(local_angular_window); SLAM_OPT(local_angular_step);
  SLAM_OPT(local_prior_linear_sigma); SLAM_OPT(local_prior_angular_sigma); SLAM_OPT(local_min_score);
  SLAM_OPT(submap_keyframes); SLAM_OPT(loop_every); SLAM_OPT(loop_max_candidates);
  SLAM_OPT(loop_min_gap); SLAM_OPT(loop_angular_window); SLAM_OPT(loop_angular_step);
  SLAM_OPT(loop_branch_depth); SLAM_OPT(loop_confirm_m); SLAM_OPT(loop_confirm_xy); SLAM_OPT(loop_confirm_phi); SLAM_OPT(loop_cached_submaps); SLAM_OPT(loop_min_score); SLAM_OPT(loop_min_eigen_ratio); SLAM_OPT(sequential_sigma_xy);
  SLAM_OPT(sequential_sigma_phi); SLAM_OPT(odometry_sigma_xy); SLAM_OPT(odometry_sigma_phi); SLAM_OPT(loop_sigma_xy);
  SLAM_OPT(loop_sigma_phi); SLAM_OPT(outlier_xy); SLAM_OPT(outlier_phi); SLAM_OPT(optimize_every);
  SLAM_OPT(optimizer_iterations); SLAM_OPT(optimize_growth); SLAM_OPT(final_optimizer_iterations); SLAM_OPT(refine_non_keyframes); SLAM_OPT(threads);
#undef SLAM_OPT
  return t;
}

void write(const std::string& path, const std::vector<double>& t, const std::vector<mrpt::poses::CPose2D>& p) {
  std::vector<slam::io::TumPose> rows(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) rows[i] = {t[i], mrpt::poses::CPose3D(p[i].x(), p[i].y(), 0, p[i].phi(), 0, 0)};
  slam::io::write_tum(path, rows, "bench_refine");
}

/// Occupancy-like picture of the scans at the given poses (for eyeballing alignment).
void write_map(const std::string& path, const std::vector<mrpt::poses::CPose2D>& poses,
               const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans, double res) {
  std::vector<std::pair<double, double>> pts;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (std::size_t i = 0; i < scans.size(); i += 3) {
    const auto& s = *scans[i];
    const mrpt::poses::CPose2D laser = poses[i] + mrpt::poses::CPose2D(s.sensorPose.x(), s.sensorPose.y(), s.sensorPose.yaw());
    for (std::size_t j = 0; j < s.getScanSize(); ++j) {
      const double r = s.getScanRange(j);
      if (!s.getScanRangeValidity(j) || r > 20 || r < 0.1) continue;
      const auto p = laser + mrpt::math::TPoint2D(r * std::cos(s.getScanAngle(j)), r * std::sin(s.getScanAngle(j)));
      pts.emplace_back(p.x, p.y);
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  }
  const int w = static_cast<int>((x1 - x0) / res) + 1, h = static_cast<int>((y1 - y0) / res) + 1;
  std::vector<std::uint8_t> img(static_cast<std::size_t>(w) * h, 255);
  for (const auto& [x, y] : pts) {
    auto& v = img[static_cast<std::size_t>(h - 1 - static_cast<int>((y - y0) / res)) * w + static_cast<int>((x - x0) / res)];
    v = static_cast<std::uint8_t>(std::max(0, v - 60));
  }
  slam::io::write_gray_image(path, w, h, img);
}

}  // namespace

int main(int argc, char** argv) {
  slam::io::CarmenOptions carmen;
  std::string out, init_out, map_out, odom = "interp";
  RefineOptions ro;
  const auto table = option_table();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << ": missing value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--log") carmen.path = next();
    else if (a == "--out") out = next();
    else if (a == "--init-out") init_out = next();
    else if (a == "--map-out") map_out = next();
    else if (a == "--laser-x") carmen.laser_x = std::atof(next().c_str());
    else if (a == "--odom") odom = next();
    else if (a == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('=');
      const auto it = table.find(kv.substr(0, eq));
      if (eq == std::string::npos || it == table.end()) {
        std::cerr << "--set: unknown option '" << kv << "'\n";
        return 2;
      }
      it->second(ro, std::atof(kv.c_str() + eq + 1));
    } else {
      std::cerr << "unknown argument '" << a << "'\n";
      return 2;
    }
  }
  if (carmen.path.empty() || out.empty() || (odom != "interp" && odom != "flaser")) {
    std::cerr << "usage: bench_refine --log FILE --out REFINED.tum [--init-out ODOM.tum] [--laser-x M] "
                 "[--odom interp|flaser] [--set NAME=VALUE ...]\n";
    return 2;
  }
  try {
    const auto log = slam::io::load_carmen(carmen);
    const auto traj = slam::odometry::from_odometry_observations(log);
    std::vector<mrpt::poses::CPose2D> poses;
    std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans;
    std::vector<double> stamps;
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const double t = slam::io::to_seconds(log.scans[i]->timestamp);
      stamps.push_back(t);
      scans.push_back(log.scans[i]);
      poses.push_back(odom == "interp" && !traj.empty() ? slam::odometry::interpolate(traj, t) : log.scan_odometry.at(i));
    }
    if (!init_out.empty()) write(init_out, stamps, poses);
    slam::pose_graph::RefineStats st;
    const auto refined = slam::pose_graph::refine_trajectory(poses, scans, ro, &st);
    write(out, stamps, refined);
    if (!map_out.empty()) write_map(map_out, refined, scans, 0.1);
    std::cout << "scans " << st.scans << " keyframes " << st.keyframes << " sequential " << st.sequential_edges
              << " odometry_edges " << st.odometry_edges << " submaps " << st.submaps << " loops_tested "
              << st.loop_closures_tested << " accepted " << st.loop_closures_accepted << " rejected "
              << st.loop_closures_rejected << " optimizations " << st.optimizations << " seconds " << st.seconds << " (sequential " << st.seconds_sequential << " loops " << st.seconds_loops
              << " optimize " << st.seconds_optimize << " non_keyframes " << st.seconds_non_keyframes << ")"
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
