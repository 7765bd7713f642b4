#pragma once
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/poses/CPose2D.h>

#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"

namespace slam::io {

struct RawlogOptions {
  /// Scans whose sensorLabel is not this are skipped (counted); empty = all.
  std::string scan_label;
};

/// Loads an MRPT `.rawlog` (gzip or plain), one object at a time. Both forms:
///  - action-observation: CActionCollection / CSensoryFrame pairs; the
///    CActionRobotMovement2D increments are integrated from (0,0,0) and each
///    scan of the following sensory frame gets that pose in `scan_odometry`
///    (a CObservationOdometry in the same frame, as write_rawlog puts there,
///    gives the exact pose instead);
///  - observation-only: CObservation2DRangeScan -> scans (no scan_odometry),
///    CObservationOdometry -> odometry, CObservationIMU -> imu.
/// Other observation or action types are skipped and counted in `warnings`.
/// Throws InputError naming the file for a missing, corrupt or truncated
/// file, or one without 2-D laser scans.
SensorLog load_rawlog(const std::string& path, const RawlogOptions& options = {});

struct RawlogWriteOptions {
  /// Uncertainty of each CActionRobotMovement2D (MRPT's Gaussian model by
  /// default, which is what rbpf-slam ini files usually assume).
  mrpt::obs::CActionRobotMovement2D::TMotionModelOptions motion_model;
  /// Also put the absolute odometry pose into each sensory frame as a
  /// CObservationOdometry, so load_rawlog recovers it exactly (rbpf-slam
  /// ignores it: it uses the action).
  bool odometry_observations = true;
  int gzip_level = 1;  ///< 0 = plain file
};

/// Writes the action-observation form that MRPT's rbpf-slam reads: for scan
/// i a CActionCollection holding a CActionRobotMovement2D with the odometry
/// increment odometry_at_scans[i-1] -> odometry_at_scans[i] (zero for the
/// first), stamped like the scan, then a CSensoryFrame with the scan.
/// `odometry_at_scans` must hold one pose per scan (e.g. log.scan_odometry,
/// or poses the caller interpolated from log.odometry). Written atomically.
void write_rawlog(const SensorLog& log, const std::string& path,
                  const std::vector<mrpt::poses::CPose2D>& odometry_at_scans, const RawlogWriteOptions& options = {});

}  // namespace slam::io
