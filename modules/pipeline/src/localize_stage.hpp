#pragma once
#include <memory>
#include <string>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/localization/field_map.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "stage.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::pipeline {

/// "X,Y,YAW" (commas or spaces) as a pose; throws std::runtime_error naming `key`.
mrpt::poses::CPose2D parse_pose(const std::string& key, const std::string& text);

/// Reads and checks a saved map: io errors name the file; a resolution other
/// than `expected_resolution` (the config's [slam] resolution) adds a warning
/// and the map's own resolution is used.
std::unique_ptr<localization::FieldMap> load_field_map(const std::string& path, const localization::FieldOptions& o,
                                                       double expected_resolution, std::vector<std::string>& warnings);

/// A start pose against the map: outside it or in an obstacle is an error
/// (std::runtime_error naming `key`), on unknown ground or within the
/// clearance of an obstacle a warning.
void check_start_pose(const localization::FieldMap& map, const mrpt::poses::CPose2D& pose, const std::string& key,
                      std::vector<std::string>& warnings);

/// Where the log's first scan lies in the map: the filter runs forward,
/// from `guess` (with the [localize] initial spreads) or by global
/// localization when it is null, until it converges, then tracks the log
/// backwards to its first scan. Returns false (the reason in `why`) when it
/// never converges.
bool find_start_pose(const localization::FieldMap& map, const LocalizeStageOptions& o,
                     const odometry::MotionNoise& noise, const io::SensorLog& log,
                     const std::vector<odometry::TimedPose>& odometry_at_scans, const mrpt::poses::CPose2D* guess,
                     mrpt::poses::CPose2D& pose, std::string& why);

struct LocalizeStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< in the map's frame, one pose per scan
  std::vector<std::string> warnings;
  Json summary;  ///< summary.json's "localization" object
  io::GeoRef map_geo;
  double seconds = 0;
};

/// Localizes every scan on the map ([localize] map) and writes map.png (the
/// map with the path), trajectory_online.tum (the estimate as known at each
/// stamp) and, with snapshot_every, snapshots/ into the output folder.
LocalizeStageResult run_localize_stage(const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                                       double expected_resolution, const io::SensorLog& log,
                                       const std::vector<odometry::TimedPose>& odometry_at_scans,
                                       const RunContext& run);

}  // namespace slam::pipeline
