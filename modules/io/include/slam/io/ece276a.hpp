#pragma once
#include <string>

#include "slam/io/sensor_log.hpp"

namespace slam::io {

/// Which parts of a UCSD ECE276A data set to load. Encoders are always read;
/// lidar and camera are optional per run (dead reckoning needs neither).
struct Ece276aOptions {
  std::string folder;    ///< holds Encoders<N>.npz, ... and dataRGBD/
  int dataset = 20;      ///< the <N> in the file names
  bool imu = true;       ///< read Imu<N>.npz
  bool lidar = true;     ///< read Hokuyo<N>.npz
  bool camera = false;   ///< read Kinect<N>.npz and index dataRGBD/ PNGs
  double rgb_pair_tolerance = 0.05;  ///< s; farther RGB frames leave a frame unpaired
  /// Hokuyo pose on the robot body (x forward, y left, z up), metres; yaw, rad.
  double lidar_x = 0.0, lidar_y = 0.0, lidar_z = 0.0, lidar_yaw = 0.0;
};

/// Loads one ECE276A data set. Throws InputError naming the file (and key)
/// for any missing file, missing key, wrong dtype or shape, disagreeing
/// array lengths, non-finite or backwards time stamps, or missing PNG.
SensorLog load_ece276a(const Ece276aOptions& options);

}  // namespace slam::io
