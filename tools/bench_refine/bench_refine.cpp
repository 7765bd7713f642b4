// bench_refine: runs the pose-graph refinement on a CARMEN log, starting from
// its odometry, and writes the initial and refined trajectories (TUM, stamped
// with the laser stamps) for tools/slam_eval. The log and its odometry come
// from the pipeline library's load_recording, exactly as slam_app loads them
// ([carmen] odometry and repair_reversing, [odometry] max_speed, the log
// checks); the refinement is slam_app's [refine] (pose_graph::refine_trajectory),
// started from the odometry instead of the filter's estimate.
// `bench_refine --help` lists the options.
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "slam/config/command_line.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/tum.hpp"
#include "slam/pipeline/config.hpp"
#include "slam/pipeline/recording.hpp"
#include "slam/pose_graph/refine.hpp"

namespace {

/// slam_app's config for the run: `ini_path` (a slam_app ini such as
/// config/carmen.ini) if given, else config/carmen.ini's input settings (a
/// CARMEN log whose poses are the laser's), with the --set overrides:
/// SECTION.KEY=VALUE, or NAME=VALUE for a [refine] key.
slam::pipeline::Config bench_config(const std::string& ini_path, std::vector<std::string> sets) {
  for (auto& kv : sets) {
    const auto eq = kv.find('='), dot = kv.find('.');
    if (eq != std::string::npos && (dot == std::string::npos || dot > eq)) kv = "refine." + kv;
  }
  if (!ini_path.empty()) return slam::pipeline::load_config(ini_path, sets);
  slam::config::IniFile ini("(config/carmen.ini input defaults)", "[input]\nformat = carmen\n[robot]\nlidar_x = 0\nlidar_y = 0\nlidar_z = 0\n");
  std::vector<std::string> cwd_keys;
  for (const auto& kv : sets) {
    const auto eq = kv.find('='), dot = kv.find('.');
    if (eq == std::string::npos) throw slam::io::InputError("--set expects NAME=VALUE, got '" + kv + "'");
    ini.set(kv.substr(0, dot), kv.substr(dot + 1, eq - dot - 1), kv.substr(eq + 1));
    cwd_keys.push_back(kv.substr(0, eq));
  }
  slam::pipeline::Config c;
  slam::pipeline::option_table(c).load(ini, ".", cwd_keys, " (see slam_app --help)");
  return c;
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

void print_stats(const slam::pose_graph::RefineStats& st) {
  std::cout << "scans " << st.scans << " keyframes " << st.keyframes << " sequential " << st.sequential_edges
            << " odometry_edges " << st.odometry_edges << " submaps " << st.submaps << " loops_tested "
            << st.loop_closures_tested << " accepted " << st.loop_closures_accepted << " rejected "
            << st.loop_closures_rejected << " optimizations " << st.optimizations << " seconds " << st.seconds
            << " (sequential " << st.seconds_sequential << " loops " << st.seconds_loops << " optimize "
            << st.seconds_optimize << " non_keyframes " << st.seconds_non_keyframes << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string log, ini, out, init_out, init_in, map_out, odom;
  double laser_x = 0;
  std::vector<std::string> sets;
  CLI::App cli{"bench_refine: the pose-graph refinement on a CARMEN log from its odometry; writes the initial "
               "and refined trajectories (TUM, laser stamps) for slam_eval.",
               "bench_refine"};
  cli.add_option("--log", log, "CARMEN log (plain or .gz)")->required();
  cli.add_option("--out", out, "The refined trajectory (TUM)")->required();
  cli.add_option("--ini", ini, "slam_app ini whose [input]/[robot]/[carmen]/[odometry]/[refine] apply "
                               "(default: config/carmen.ini's input settings)");
  cli.add_option("--init-out", init_out, "Also write the initial trajectory (TUM)");
  cli.add_option("--init", init_in, "Start from this trajectory (TUM, one pose per scan) instead of the odometry");
  cli.add_option("--map-out", map_out, "Also write a picture of the scans at the refined poses (PNG)");
  auto* laser = cli.add_option("--laser-x", laser_x, "Laser position on the robot, forward, m (robot.lidar_x; default 0)")
                    ->check(slam::config::number());
  cli.add_option("--odom", odom,
                 "interp: odometry interpolated from the ODOM lines at each scan stamp ([carmen] odometry = odom, the "
                 "default); flaser: the pose stored with each scan (= laser)")
      ->check(CLI::IsMember({"interp", "flaser"}));
  cli.add_option("--set", sets, "SECTION.KEY=VALUE, or NAME=VALUE for a [refine] key of slam_app (see "
                                "config/reference.ini); repeatable")
      ->take_all()
      ->expected(1);
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  sets.push_back("input.path=" + log);  // resolved against the working directory, as slam_app's --set
  try {
    auto config = bench_config(ini, sets);
    config.input.format = "carmen";
    if (laser->count()) config.robot.lidar_x = laser_x;
    if (!odom.empty()) config.carmen.odometry = odom == "interp" ? "odom" : "laser";
    const auto rec = slam::pipeline::load_recording(config);
    for (const auto& w : rec.log.warnings) std::cerr << "warning: " << w << "\n";
    std::vector<mrpt::poses::CPose2D> poses;
    std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(rec.log.scans.begin(), rec.log.scans.end());
    std::vector<double> stamps;
    for (const auto& p : rec.dead_reckoning) stamps.push_back(p.t), poses.push_back(p.pose);
    std::vector<mrpt::poses::CPose2D> initial = poses;
    if (!init_in.empty()) {
      const auto rows = slam::io::read_tum(init_in);
      if (rows.size() != poses.size()) slam::io::fail(init_in, "needs one pose per scan");
      for (std::size_t i = 0; i < rows.size(); ++i) initial[i] = mrpt::poses::CPose2D(rows[i].pose);
    }
    if (!init_out.empty()) write(init_out, stamps, initial);
    slam::pose_graph::RefineStats st;
    const auto refined = slam::pose_graph::refine_trajectory(initial, scans, config.refine.graph, &st, poses, stamps);
    write(out, stamps, refined);
    if (!map_out.empty()) write_map(map_out, refined, scans, 0.1);
    print_stats(st);
  } catch (const std::exception& e) {
    std::cerr << "bench_refine: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
