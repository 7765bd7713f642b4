#pragma once
#include <atomic>

#include "slam/pipeline/config.hpp"

namespace slam::io {
class OutputFolder;
}

namespace slam::pipeline {

/// A whole run, as KISS-ICP's facade composes its steps: load the recording
/// and its odometry, run the particle filter over the scans, refine the
/// estimate with the pose graph and rebuild the map on it, texture the floor,
/// and write every output into [output] dir (see the README's Outputs):
/// trajectories (TUM), the map (PNG, map_server PGM + YAML, MRPT gridmap),
/// path.png, the texture and its 3-D exports, and summary.json. Every stage
/// runs on the caller's slam::parallel arena.
class Pipeline {
 public:
  explicit Pipeline(Config config) : config_(std::move(config)) {}

  /// Runs it all. A set `stop` (SIGINT, SIGTERM) ends the filter early;
  /// everything is still written for the part processed. The outputs replace
  /// the folder's previous ones as a set (io::OutputFolder), or not at all.
  /// Throws on bad input (io::InputError naming the file and the problem),
  /// Interrupted (recording.hpp) when stopped before there is anything to write.
  void run(const std::atomic<bool>* stop = nullptr);
  /// After run(): the map check ([check]) found the final map suspect (it
  /// contradicts its own scans, or the refinement was rejected).
  bool suspect() const { return suspect_; }

 private:
  void run_into(io::OutputFolder& output, const std::atomic<bool>* stop);
  Config config_;
  bool suspect_ = false;
};

}  // namespace slam::pipeline
