#pragma once
#include <memory>
#include <string>
#include <vector>

#include "option_table.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/localization/field_map.hpp"
#include "slam/localization/options.hpp"
#include "slam/odometry/motion_model.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::app {

/// [localize]: Monte-Carlo localization on a saved map instead of SLAM.
struct LocalizeStageOptions {
  std::string map;      ///< .gridmap (as slam_app writes it) or a map_server .yaml; empty = SLAM as usual
  std::string initial;  ///< "X,Y,YAW" (m, m, rad) in the map's frame; empty = global localization
  double initial_spread_xy = 0.3;   ///< m, std of the particles around `initial`
  double initial_spread_yaw = 0.1;  ///< rad
  int seed = 1;
  int snapshot_every = 0;  ///< snapshots/snapshot_<scan>.png every N scans; 0 = off
  /// Poses before the filter converged (and while it was lost) come from
  /// tracking the log backwards from where it converged next.
  bool backfill = true;
  /// Look-alike places: two places whose fits differ by at most alike_fit
  /// while the second holds the ambiguous_weight, for alike_distance m of
  /// travel, give the "ambiguous" warning even when the filter then settles
  /// on one (small differences of the map decided, not the building).
  double alike_fit = 0.02;
  double alike_distance = 2.0;
  localization::LocalizerOptions filter;
  localization::FieldOptions field;
};

void bind_localize_options(OptionTable& table, LocalizeStageOptions& o);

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
  std::string summary_json;  ///< summary.json's "localization" object
  io::GeoRef map_geo;
  double seconds = 0;
};

/// Localizes every scan on the map ([localize] map) and writes map.png (the
/// map with the path), trajectory_online.tum (the estimate as known at each
/// stamp) and, with snapshot_every, snapshots/ into `dir`.
LocalizeStageResult run_localize_stage(const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                                       double expected_resolution, const io::SensorLog& log,
                                       const std::vector<odometry::TimedPose>& odometry_at_scans,
                                       const std::string& dir, bool quiet);

}  // namespace slam::app
