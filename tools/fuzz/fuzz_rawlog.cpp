// libFuzzer target: slam::io::load_rawlog on a file made from the input
// (gzip or plain, as the bytes come). Only InputError may escape, within
// libFuzzer's RSS limit (corrupt counts must not size allocations); a loaded
// log must be self-consistent.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_files.hpp"
#include "slam/io/error.hpp"
#include "slam/io/rawlog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = slam::fuzz::input_file("rawlog", ".rawlog");
  slam::fuzz::write_input(path, data, size);
  try {
    const auto log = slam::io::load_rawlog(path);
    if (log.scans.empty()) std::abort();
    if (!log.scan_odometry.empty() && log.scan_odometry.size() != log.scans.size()) std::abort();
    for (const auto& s : log.scans)
      if (!s) std::abort();
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
