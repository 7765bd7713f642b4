#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "slam/sim/scenario.hpp"

namespace slam::sim {

/// Runs on the caller's slam::parallel arena; the files do not depend on its thread count.
struct SimOptions {
  /// Called as work progresses: stage name, items done, items in the stage.
  std::function<void(const std::string& stage, std::size_t done, std::size_t total)> progress;
};

struct SimSummary {
  double duration = 0, path_length = 0;
  std::size_t encoders = 0, imu = 0, scans = 0, disparity = 0, rgb = 0;
  double min_clearance = 0;           ///< closest approach of the body centre to any wall or obstacle, m
  std::vector<std::string> warnings;  ///< e.g. the path grazing a wall
};

/// Generates a complete ECE276A-format data set for the scenario in
/// `out_dir` (created if needed): Encoders<N>.npz, Hokuyo<N>.npz, Imu<N>.npz,
/// Kinect<N>.npz, dataRGBD/{Disparity,RGB}<N>/*.png, and ground_truth/
/// (trajectory.tum, lidar.tum, disparity.tum, rgb.tum, occupancy.png/.yaml,
/// floor_texture.png/.yaml, world.json). Every file is written atomically;
/// the same scenario and seed give byte-identical files.
SimSummary simulate(const Scenario& scenario, const std::string& out_dir, const SimOptions& options = {});

}  // namespace slam::sim
