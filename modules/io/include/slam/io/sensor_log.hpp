#pragma once
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationIMU.h>
#include <mrpt/obs/CObservationOdometry.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace slam::io {

/// Four wheel encoder counts for one interval (ticks since the previous sample).
/// MRPT's CObservationOdometry holds only one left/right pair, so the four
/// wheels travel in our own small type.
struct EncoderSample {
  double t = 0;                      ///< seconds
  std::int32_t fr = 0, fl = 0, rr = 0, rl = 0;
};

/// One Kinect frame pair, not yet loaded: images are read on demand
/// (see rgbd_images.hpp) so a run never holds every frame in memory.
struct RgbdFrame {
  double t = 0;                      ///< disparity stamp, seconds
  std::string disparity_path;        ///< 16-bit PNG
  double rgb_t = 0;                  ///< stamp of the paired RGB frame
  std::string rgb_path;              ///< 8-bit colour PNG; empty if unpaired
};

/// Everything a recorded run holds, independent of its file format.
/// Each vector is in file order (which for CARMEN logs is not always stamp
/// order; see the loaders). Absent sensors leave their vector empty.
struct SensorLog {
  std::string source;  ///< path the log came from, for messages
  /// The file each sensor came from, for messages; empty = `source`.
  struct Files {
    std::string encoders, imu, scans, odometry;
  } files;
  std::vector<EncoderSample> encoders;
  std::vector<mrpt::obs::CObservationIMU::Ptr> imu;
  std::vector<mrpt::obs::CObservation2DRangeScan::Ptr> scans;
  /// Odometry poses reported by the platform (CARMEN ODOM lines, rawlog
  /// odometry observations), in their own time order.
  std::vector<mrpt::obs::CObservationOdometry::Ptr> odometry;
  /// Odometry pose stored with each scan (CARMEN FLASER pose, rawlog action
  /// integration); same length as `scans` when present, else empty.
  std::vector<mrpt::poses::CPose2D> scan_odometry;
  std::vector<RgbdFrame> rgbd;
  /// Counts of anomalies the loader tolerated (e.g. "scan stamps running backwards").
  std::vector<std::string> warnings;
};

/// Seconds since the epoch of an MRPT time stamp (and back).
double to_seconds(mrpt::Clock::time_point t);
mrpt::Clock::time_point from_seconds(double s);

}  // namespace slam::io
