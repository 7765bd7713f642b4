#pragma once
#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pose_graph/consistency.hpp"

namespace slam::app {

/// [check]: does the final map agree with its own scans? A revisit placed
/// wrongly (a loop closed onto a look-alike place, or drift too large to
/// close) puts walls where the earlier visit looked through.
struct MapCheckOptions {
  bool enabled = true;
  /// The map is suspect when the share of beams ending in free space of the
  /// whole map exceeds the share against maps of local stretches alone by
  /// more than this (what distant parts of the trajectory contradict; moving
  /// people, glass and noise count in both and cancel).
  double max_excess = 0.02;
  /// The refinement is kept when its map passes, or when it contradicts
  /// itself no more than the filter's does by this margin; otherwise the
  /// filter's trajectory is kept, with a warning.
  double refine_margin = 0.002;
  bool strict = false;  ///< a suspect map makes the run exit with code 3 (also --strict)
  pose_graph::ConsistencyOptions score = [] {
    pose_graph::ConsistencyOptions o;
    // 0.1 m cells (a beam counts when its cell and the 8 around are free:
    // contradictions by more than ~0.15 m) and beams up to 10 m (long grazing
    // beams end beside walls even on a correct map).
    o.resolution = 0.10, o.max_range = 10.0, o.local_travel = 20.0, o.min_travel = 0.15, o.min_turn = 0.10;
    return o;
  }();
};

template <class Keys>
void declare_options(Keys& k, MapCheckOptions& o) {
  k.add("enabled", o.enabled, "Score the final map against its own scans (summary.json \"consistency\").");
  k.add("max_excess", o.max_excess,
        "The map is suspect when the share of beams ending in its free space exceeds the share within "
        "local_travel stretches by more than this.");
  k.add("refine_margin", o.refine_margin,
        "A refinement that fails max_excess is still kept when it contradicts itself at most this much more than "
        "the filter's map; else the filter's trajectory is kept.");
  k.add("strict", o.strict, "A suspect map makes slam_app exit with code 3 after writing its outputs (also --strict).");
  k.add("local_travel", o.score.local_travel, "m of travel per local stretch (each scored against its own map).");
  k.add("resolution", o.score.resolution, "m per cell of the evidence grid.");
  k.add("max_range", o.score.max_range, "m; longer beams are not scored.");
  k.add("min_travel", o.score.min_travel, "m; scans closer than this (and min_turn) to the last one used are skipped.");
  k.add("min_turn", o.score.min_turn, "rad; see min_travel.");
}

/// A trajectory's score (one pose per scan of the log).
struct MapScore {
  pose_graph::ConsistencyReport report;
  double seconds = 0;
  bool suspect(const MapCheckOptions& o) const { return report.excess() > o.max_excess; }
};

MapScore score_map(const MapCheckOptions& o, const io::SensorLog& log, const std::vector<odometry::TimedPose>& trajectory);

/// Which trajectory the run keeps: the refinement, unless it fails the check
/// and contradicts itself more than the filter's trajectory (plus the margin).
bool keep_refined(const MapCheckOptions& o, const MapScore& filter, const MapScore& refined);

/// JSON object: shares, excess, verdict, the least consistent scans with their stamps.
std::string to_json(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory);

/// "12.3 % of beams end in free space of the map, 0.4 % within 20 m stretches; least consistent scans 812 (t 1234.5 s), ..."
std::string describe(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory);

}  // namespace slam::app
