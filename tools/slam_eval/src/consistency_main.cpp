// slam_consistency: how much a trajectory's map contradicts its own scans
// (pose_graph::score_consistency, the score slam_app's [check] uses), for any
// trajectory of a CARMEN log: a reference, dead reckoning, another tool's.
//
// Usage:
//   slam_consistency --log LOG.clf[.gz] --estimate TRAJ.tum [--lidar-x M] [--fov-deg 180]
//                    [--local-travel-m 20] [--min-travel-m 0.15] [--min-turn-rad 0.1]
//                    [--resolution-m 0.1] [--max-range-m 10] [--json OUT]
// The trajectory holds one pose per scan, in scan order (slam_app's trajectory.tum).
// Exit status: 0 success; 1 bad input (message names the file); 2 bad command line.
#include <fstream>
#include <iostream>
#include <string>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"
#include "slam/pose_graph/consistency.hpp"

namespace {

constexpr const char* kUsage =
    "usage: slam_consistency --log LOG.clf[.gz] --estimate TRAJ.tum [--lidar-x M] [--fov-deg 180]\n"
    "                        [--local-travel-m 20] [--min-travel-m 0.15] [--min-turn-rad 0.1]\n                        [--resolution-m 0.1] [--max-range-m 10] [--json OUT]\n";

int run(int argc, char** argv) {
  std::string log_path, estimate, json;
  slam::io::CarmenOptions co;
  slam::pose_graph::ConsistencyOptions o;
  // slam_app's [check] defaults (pipeline::MapCheckOptions).
  o.resolution = 0.10, o.max_range = 10.0, o.min_travel = 0.15, o.min_turn = 0.10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << kUsage << "slam_consistency: " << a << " needs a value\n";
      return 2;
    }
    const std::string v = argv[++i];
    try {
      if (a == "--log") log_path = v;
      else if (a == "--estimate") estimate = v;
      else if (a == "--json") json = v;
      else if (a == "--lidar-x") co.laser_x = std::stod(v);
      else if (a == "--fov-deg") co.fov_deg = std::stod(v);
      else if (a == "--local-travel-m") o.local_travel = std::stod(v);
      else if (a == "--min-travel-m") o.min_travel = std::stod(v);
      else if (a == "--min-turn-rad") o.min_turn = std::stod(v);
      else if (a == "--resolution-m") o.resolution = std::stod(v);
      else if (a == "--max-range-m") o.max_range = std::stod(v);
      else {
        std::cerr << kUsage << "slam_consistency: unknown option " << a << "\n";
        return 2;
      }
    } catch (const std::logic_error&) {
      std::cerr << kUsage << "slam_consistency: " << a << ": '" << v << "' is not a number\n";
      return 2;
    }
  }
  if (log_path.empty() || estimate.empty()) {
    std::cerr << kUsage;
    return 2;
  }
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
  if (!json.empty()) {
    std::ofstream f(json);
    f << "{\"free_share\":" << r.free_share << ",\"local_free_share\":" << r.local_free_share
      << ",\"excess\":" << r.excess() << ",\"agreement\":" << r.agreement << ",\"beams\":" << r.beams << "}\n";
    if (!f) throw slam::io::InputError(json + ": cannot write");
  }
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
