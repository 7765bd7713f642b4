// libFuzzer target: the CARMEN parser (parse_carmen_text) on arbitrary text.
// The first byte picks options. Only InputError may escape; a parsed log
// must be self-consistent.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  slam::io::CarmenOptions o;
  o.rear_laser = data[0] & 1;
  o.max_range = (data[0] & 2) ? 20.0 : 0.0;
  o.fov_deg = (data[0] & 4) ? 270.0 : 180.0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto log = slam::io::parse_carmen_text(text, o, "fuzz.clf");
    if (log.scans.empty() || log.scan_odometry.size() != log.scans.size()) std::abort();
    for (const auto& s : log.scans) {
      if (s->getScanSize() == 0 || !(s->aperture > 0) || !std::isfinite(s->maxRange)) std::abort();
      for (std::size_t k = 0; k < s->getScanSize(); ++k)
        if (!std::isfinite(s->getScanRange(k))) std::abort();
    }
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
