#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "slam/io/atomic_file.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"

namespace slam::io {
namespace {

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};

/// Appends printf-formatted text (short fields only).
template <class... A>
void put(std::string& out, const char* fmt, A... args) {
  char buf[128];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  out.append(buf, static_cast<std::size_t>(std::max(0, std::min(n, static_cast<int>(sizeof buf) - 1))));
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void put_ranges(std::string& out, const mrpt::obs::CObservation2DRangeScan& scan) {
  const double max_range = scan.maxRange;
  for (std::size_t k = 0; k < scan.getScanSize(); ++k) {
    double r = scan.getScanRange(k);
    // Keep "no return" codes (>= max range) and dropouts (<= 0) as they are;
    // any other invalid beam must read back as invalid.
    if (!scan.getScanRangeValidity(k) && r > 0 && r < max_range) r = 0;
    put(out, " %.3f", r);
  }
}

/// Output sink: gzip or plain, into the atomic temporary.
class Sink {
 public:
  Sink(const std::string& path, const std::string& temp) : path_(path), gz_(ends_with(path, ".gz")) {
    if (gz_) {
      gz_file_.reset(gzopen(temp.c_str(), "wb6"));
      if (!gz_file_) fail(path_, std::string("cannot open for writing: ") + std::strerror(errno));
    } else {
      file_ = std::fopen(temp.c_str(), "wb");
      if (!file_) fail(path_, std::string("cannot open for writing: ") + std::strerror(errno));
    }
  }
  ~Sink() {
    if (file_) std::fclose(file_);
  }
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;

  void write(const std::string& s) {
    if (s.empty()) return;
    const bool ok = gz_ ? gzwrite(gz_file_.get(), s.data(), static_cast<unsigned>(s.size())) == static_cast<int>(s.size())
                        : std::fwrite(s.data(), 1, s.size(), file_) == s.size();
    if (!ok) fail(path_, "write error (disk full?)");
  }
  void close() {
    if (gz_) {
      if (gzclose(gz_file_.release()) != Z_OK) fail(path_, "write error while closing the gzip stream");
    } else {
      const bool ok = std::fclose(file_) == 0;
      file_ = nullptr;
      if (!ok) fail(path_, "write error while closing");
    }
  }

 private:
  std::string path_;
  bool gz_;
  std::unique_ptr<gzFile_s, GzCloser> gz_file_;
  std::FILE* file_ = nullptr;
};

}  // namespace

void write_carmen(const std::string& path, const SensorLog& log, const CarmenWriteOptions& o) {
  if (log.scan_odometry.size() != log.scans.size())
    throw std::invalid_argument("write_carmen: " + std::to_string(log.scans.size()) + " scans but " +
                                std::to_string(log.scan_odometry.size()) + " scan poses");
  const char* host = o.hostname.empty() ? "slam" : o.hostname.c_str();
  std::string head;
  for (const auto& h : o.header) head += "# " + h + "\n";
  if (!o.robot_laser && !log.scans.empty()) {
    const float max_range = log.scans.front()->maxRange;
    const float aperture = log.scans.front()->aperture;
    for (const auto& s : log.scans)
      if (s->maxRange != max_range || std::abs(s->aperture - aperture) > 1e-6f)
        throw std::invalid_argument("write_carmen: FLASER lines need one maximum range and field of view for all scans");
    put(head, "# FLASER beams span %.4f deg, right to left\n", aperture * 180.0 / M_PI);
    put(head, "PARAM robot_front_laser_max %.3f %s 0\n", max_range, host);
  }

  AtomicFile file(path);
  Sink sink(path, file.temp_path());
  sink.write(head);
  std::string out;
  std::size_t s = 0, d = 0;
  while (s < log.scans.size() || d < log.odometry.size()) {
    const bool odom = d < log.odometry.size() &&
                      (s == log.scans.size() || log.odometry[d]->timestamp <= log.scans[s]->timestamp);
    if (odom) {
      const auto& m = *log.odometry[d++];
      const double t = to_seconds(m.timestamp);
      const double tv = m.hasVelocities ? m.velocityLocal.vx : 0.0, rv = m.hasVelocities ? m.velocityLocal.omega : 0.0;
      put(out, "ODOM %.6f %.6f %.6f %.6f %.6f 0", m.odometry.x(), m.odometry.y(), m.odometry.phi(), tv, rv);
      put(out, " %.6f %s %.6f\n", t, host, t);
    } else {
      const auto& scan = *log.scans[s];
      const auto& robot = log.scan_odometry[s++];
      const double t = to_seconds(scan.timestamp);
      const std::size_t n = scan.getScanSize();
      if (o.robot_laser) {
        const double aperture = scan.aperture;
        const double start = scan.sensorPose.yaw() - aperture / 2;
        const double res = n > 1 ? aperture / static_cast<double>(n - 1) : aperture;
        const auto laser = robot + mrpt::poses::CPose2D(scan.sensorPose.x(), scan.sensorPose.y(), 0.0);
        put(out, "ROBOTLASER1 0 %.6f %.6f %.8f %.3f 0.01 0 %zu", start, aperture, res, double(scan.maxRange), n);
        put_ranges(out, scan);
        put(out, " 0 %.6f %.6f %.6f", laser.x(), laser.y(), laser.phi());
        put(out, " %.6f %.6f %.6f 0 0 0 0 0", robot.x(), robot.y(), robot.phi());
      } else {
        put(out, "FLASER %zu", n);
        put_ranges(out, scan);
        put(out, " %.6f %.6f %.6f", robot.x(), robot.y(), robot.phi());
        put(out, " %.6f %.6f %.6f", robot.x(), robot.y(), robot.phi());
      }
      put(out, " %.6f %s %.6f\n", t, host, t);
    }
    if (out.size() > (1u << 20)) sink.write(out), out.clear();
  }
  sink.write(out);
  sink.close();
  file.commit();
}

}  // namespace slam::io
