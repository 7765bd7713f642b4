#pragma once
#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>

namespace slam::pipeline {

/// summary.json and its parts keep their keys in insertion order.
using Json = nlohmann::ordered_json;

/// What every stage is told about the run besides its own options.
struct RunContext {
  std::string dir;                         ///< output folder
  bool quiet = false;                      ///< no progress or summary on stderr
  const std::atomic<bool>* stop = nullptr;  ///< set: end early (SIGINT)
  bool stopped() const { return stop && stop->load(); }
};

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace slam::pipeline
