// slam_consistency: how much a trajectory's map contradicts its own scans
// (pose_graph::score_consistency, the score slam_app's [check] uses), for any
// trajectory of a CARMEN log: a reference, dead reckoning, another tool's.
//
// `slam_consistency --help` lists the options.
#include <CLI/CLI.hpp>

#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "slam/config/command_line.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/tum.hpp"
#include "slam/pose_graph/consistency.hpp"

namespace {

int run(int argc, char** argv) {
  std::string log_path, estimate, json;
  slam::io::CarmenOptions co;
  slam::pose_graph::ConsistencyOptions o;
  // slam_app's [check] defaults (pipeline::MapCheckOptions).
  o.resolution = 0.10, o.max_range = 10.0, o.min_travel = 0.15, o.min_turn = 0.10;
  CLI::App cli{"slam_consistency: how much a trajectory's map contradicts its own scans (slam_app's [check] score).\n"
               "The trajectory holds one pose per scan, in scan order (slam_app's trajectory.tum).",
               "slam_consistency"};
  const auto& number = slam::config::number();
  cli.add_option("--log", log_path, "CARMEN log (plain or .gz)")->required();
  cli.add_option("--estimate", estimate, "Trajectory, TUM format, one pose per scan")->required();
  cli.add_option("--json", json, "Also write the figures as JSON");
  cli.add_option("--lidar-x", co.laser_x, "Laser position on the robot, forward, m")->check(number)->capture_default_str();
  cli.add_option("--fov-deg", co.fov_deg, "Field of view of the beams, deg")->check(number)->capture_default_str();
  cli.add_option("--local-travel-m", o.local_travel, "Local window, m of travel")->check(number)->capture_default_str();
  cli.add_option("--min-travel-m", o.min_travel, "Scans used: one per this much travel, m")->check(number)->capture_default_str();
  cli.add_option("--min-turn-rad", o.min_turn, "... or this much turn, rad")->check(number)->capture_default_str();
  cli.add_option("--resolution-m", o.resolution, "Grid cell, m")->check(number)->capture_default_str();
  cli.add_option("--max-range-m", o.max_range, "Beams used up to this range, m")->check(number)->capture_default_str();
  cli.footer("Exit status: 0 success; 1 bad input (the message names the file); 2 bad command line.");
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  co.path = log_path;
  const auto log = slam::io::load_carmen(co);
  const auto traj = slam::io::read_tum(estimate);
  if (traj.size() != log.scans.size())
    throw slam::io::InputError(estimate + ": " + std::to_string(traj.size()) + " poses, but " + log_path + " has " +
                               std::to_string(log.scans.size()) + " scans (one pose per scan expected)");
  std::vector<mrpt::poses::CPose2D> poses;
  for (const auto& p : traj) poses.emplace_back(p.pose.x(), p.pose.y(), p.pose.yaw());
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
  const auto r = slam::pose_graph::score_consistency(scans, poses, o);
  std::cout << "free share " << r.free_share << ", local " << r.local_free_share << ", excess " << r.excess()
            << ", agreement " << r.agreement << ", beams " << r.beams << ", scans used " << r.scans_used << "\n";
  if (!json.empty())
    slam::io::write_json_file(json, {{"free_share", r.free_share},
                                     {"local_free_share", r.local_free_share},
                                     {"excess", r.excess()},
                                     {"agreement", r.agreement},
                                     {"beams", r.beams},
                                     {"scans_used", r.scans_used}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "slam_consistency: error: " << e.what() << "\n";
    return 1;
  }
}
