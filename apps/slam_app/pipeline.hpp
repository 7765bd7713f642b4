#pragma once
#include <atomic>
#include <stdexcept>

#include "app_config.hpp"

namespace slam::io {
class OutputFolder;
}

namespace slam::app {

/// Set by SIGINT or SIGTERM: the pipeline stops at the next scan and still
/// writes everything for the part processed.
extern std::atomic<bool> g_stop_requested;

/// Thrown when a stop request leaves nothing to write (it came while the
/// data was loading): the run ends without outputs, and no input is blamed.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads the data, runs odometry (and SLAM), writes every output. The app's
/// only job is to build the config and call run(). Throws on bad input.
class Pipeline {
 public:
  explicit Pipeline(AppConfig config) : config_(std::move(config)) {}
  void run();
  /// After run(): the map check ([check]) found the final map contradicting its own scans.
  bool suspect() const { return suspect_; }

 private:
  void run_into(io::OutputFolder& output);
  AppConfig config_;
  bool suspect_ = false;
};

}  // namespace slam::app
