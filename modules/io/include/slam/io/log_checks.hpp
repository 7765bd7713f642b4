#pragma once
#include "slam/io/sensor_log.hpp"

namespace slam::io {

/// Checks a loaded log for what no single line or key can show, before any
/// processing (a broken recorder, a wrong clock, a dead sensor):
///  - each sensor's stamps advance: all stamps of a sensor equal is an error
///    (for scans that carry their own pose, as CARMEN laser lines do, a
///    warning: they can still be placed in file order); stamps repeating the
///    previous one are counted (when more than 1 % do);
///  - the sensors overlap in time: no scan within the encoders' time span is
///    an error (only scans inside it can be placed); scans outside it, an IMU
///    that covers too little of it, and scans outside the odometry reports'
///    span are counted;
///  - the scans hold valid beams: none in any scan is an error (the map would
///    be empty); scans with fewer than 5 % valid beams are counted.
/// Counts go to `log.warnings` as "<file>: ..."; errors are InputErrors naming
/// the sensor's file (log.files, else log.source).
void check_log(SensorLog& log);

}  // namespace slam::io
