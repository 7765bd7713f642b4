#pragma once
#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"

namespace slam::io {

/// How to read a CARMEN text log (`.clf` / `.log`, plain or gzip).
struct CarmenOptions {
  std::string path;
  /// Aperture of FLASER/RLASER scans: their n beams span this front field of
  /// view evenly (first beam at -fov/2, right to left). ROBOTLASER1 lines carry
  /// their own start angle and resolution, which are used instead.
  double fov_deg = 180.0;
  /// Front laser pose on the robot (x forward, y left, m; yaw, rad). This is
  /// the scans' sensorPose: the laser pose in the lines is not used, because
  /// derived logs repeat the robot pose there.
  double laser_x = 0.0, laser_y = 0.0, laser_yaw = 0.0;
  /// Beams >= max_range (and beams <= 0) are invalid. 0 = from the log: the
  /// ROBOTLASER1 maximum-range field, else PARAM robot_front_laser_max /
  /// robot_rear_laser_max or a "# scan params ... range_max=" header comment,
  /// else default_max_range.
  double max_range = 0.0;
  /// Used when neither options nor log give a maximum range: the SICK LMS
  /// range limit; its "no return" codes are 81.83..81.91 m.
  double default_max_range = 80.0;
  /// Also read the rear laser (RLASER, ROBOTLASER2) as scans, labelled
  /// "RLASER", with the pose below. Off: those lines are skipped (counted).
  bool rear_laser = false;
  double rear_laser_x = 0.0, rear_laser_y = 0.0, rear_laser_yaw = 3.14159265358979323846;
};

/// Loads a CARMEN log in file order: FLASER/ROBOTLASER1 (and RLASER if
/// asked) become `scans` with their robot (odometry) pose in `scan_odometry`;
/// ODOM lines become `odometry` (pose and velocities). PARAM lines feed the
/// maximum range; comments, blank lines and known other messages (NEFF,
/// TRUEPOS, SYNC, RAWLASER*, ...) are skipped; unknown message types are
/// skipped and counted in `warnings`, as are stamps running backwards (the
/// file order is kept). Throws InputError "<file>: line <n>: ..." for any
/// malformed line, and for a missing, unreadable or truncated file or one
/// without laser scans.
SensorLog load_carmen(const CarmenOptions& options);

/// The parser behind load_carmen, on text already in memory (`options.path`
/// is ignored); `name` stands for the file in messages. Exposed for tests
/// and fuzzing.
SensorLog parse_carmen_text(const std::string& text, const CarmenOptions& options, const std::string& name);

/// How write_carmen lays out a log.
struct CarmenWriteOptions {
  /// ROBOTLASER1 lines (they carry their own start angle, resolution and
  /// maximum range) instead of FLASER (n beams over a front field of view the
  /// reader must be told, and the maximum range as one PARAM line).
  bool robot_laser = false;
  std::string hostname = "slam";
  /// Written first, each as a '#' comment line.
  std::vector<std::string> header;
};

/// Writes `log`'s scans (robot pose: scan_odometry, one per scan) and
/// odometry reports as a CARMEN text log, atomically; gzip-compressed when
/// `path` ends in ".gz". The two streams are merged by stamp, each keeping
/// its own order (an odometry report first at equal stamps). Ranges are
/// written as stored, to the millimetre, except an invalid beam inside
/// (0, maxRange), which is written as 0 so load_carmen reads it as invalid
/// too. Stamps keep microseconds. ROBOTLASER1 lines give the laser at the
/// robot pose (+) the scan's sensorPose (x, y), start angle sensorPose yaw -
/// aperture / 2, so load_carmen with laser_yaw 0 reads the same beam
/// directions back. Throws InputError naming the file when it cannot be
/// written, and std::invalid_argument when scan_odometry does not hold one
/// pose per scan or a FLASER log mixes maximum ranges.
void write_carmen(const std::string& path, const SensorLog& log, const CarmenWriteOptions& options = {});

}  // namespace slam::io
