#pragma once
#include <atomic>

#include "app_config.hpp"

namespace slam::app {

/// Set by SIGINT: the pipeline stops at the next scan and still writes
/// everything for the part processed.
extern std::atomic<bool> g_stop_requested;

/// Loads the data, runs odometry (and SLAM), writes every output. The app's
/// only job is to build the config and call run(). Throws on bad input.
class Pipeline {
 public:
  explicit Pipeline(AppConfig config) : config_(std::move(config)) {}
  void run();

 private:
  AppConfig config_;
};

}  // namespace slam::app
