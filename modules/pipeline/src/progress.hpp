#pragma once
#include <chrono>
#include <cstddef>
#include <string>

namespace slam::pipeline {

/// One progress line on stderr (done/total, rate, ETA), redrawn at most
/// five times a second, and only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();
  void update(std::size_t done);
  void finish();

 private:
  void draw(std::size_t done, bool final);
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace slam::pipeline
