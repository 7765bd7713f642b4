#include "slam/io/sensor_log.hpp"

#include <mrpt/system/datetime.h>

namespace slam::io {

double to_seconds(mrpt::Clock::time_point t) { return mrpt::Clock::toDouble(t); }
mrpt::Clock::time_point from_seconds(double s) { return mrpt::Clock::fromDouble(s); }

}  // namespace slam::io
