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
//                   Reversing repaired as slam_app's [carmen] repair_reversing;
//                   the odometry also predicts and pulls the matches, as in slam_app.
//   --set           overrides a [refine] key of slam_app (see config/reference.ini).
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "slam/config/option_table.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/odometry/scan_odometry.hpp"
#include "slam/pose_graph/refine.hpp"

namespace {

using slam::pose_graph::RefineOptions;

/// Applies NAME=VALUE overrides to RefineOptions by their [refine] keys (the slam_app ones).
void apply_overrides(RefineOptions& o, const std::vector<std::string>& sets) {
  slam::config::OptionTable table;
  table.add_section("refine", "", o);
  slam::config::IniFile ini("--set", "");
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos) throw std::runtime_error("--set expects NAME=VALUE, got '" + kv + "'");
    ini.set("refine", kv.substr(0, eq), kv.substr(eq + 1));
  }
  table.load(ini, ".", {});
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
  std::string out, init_out, init_in, map_out, odom = "interp";
  RefineOptions ro;
  std::vector<std::string> sets;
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
    else if (a == "--init") init_in = next();
    else if (a == "--map-out") map_out = next();
    else if (a == "--laser-x") carmen.laser_x = std::atof(next().c_str());
    else if (a == "--odom") odom = next();
    else if (a == "--set") {
      sets.push_back(next());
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
    apply_overrides(ro, sets);
    auto log = slam::io::load_carmen(carmen);
    // The same odometry as slam_app with config/carmen.ini ([carmen] odometry, repair_reversing).
    const auto odometry = slam::odometry::odometry_at_scans(log, odom == "interp", true);
    for (const auto& w : log.warnings) std::cerr << "warning: " << w << "\n";
    std::vector<mrpt::poses::CPose2D> poses;
    std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
    std::vector<double> stamps;
    for (const auto& p : odometry) stamps.push_back(p.t), poses.push_back(p.pose);
    std::vector<mrpt::poses::CPose2D> initial = poses;
    if (!init_in.empty()) {
      const auto rows = slam::io::read_tum(init_in);
      if (rows.size() != poses.size()) slam::io::fail(init_in, "needs one pose per scan");
      for (std::size_t i = 0; i < rows.size(); ++i) initial[i] = mrpt::poses::CPose2D(rows[i].pose);
    }
    if (!init_out.empty()) write(init_out, stamps, initial);
    slam::pose_graph::RefineStats st;
    const auto refined = slam::pose_graph::refine_trajectory(initial, scans, ro, &st, poses, stamps);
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
