#pragma once
#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "slam/pose_graph/consistency.hpp"
#include "slam/pose_graph/refine.hpp"
#include "stage.hpp"

namespace slam::pipeline {

/// A trajectory's map check (one pose per scan of the log).
struct MapScore {
  pose_graph::ConsistencyReport report;
  double seconds = 0;
  bool suspect(const MapCheckOptions& o) const { return report.excess() > o.max_excess; }
};

MapScore score_map(const MapCheckOptions& o, const io::SensorLog& log, const std::vector<odometry::TimedPose>& trajectory);

/// Share of `closures` (pose of scan `to` in the frame of scan `from`) that
/// `trajectory` misses by more than `tolerance` m: loops it does not close.
double closures_missed(const std::vector<pose_graph::Closure>& closures,
                       const std::vector<odometry::TimedPose>& trajectory, double tolerance = 1.0);

/// Which trajectory the run keeps: the refinement, unless it fails the check
/// and contradicts itself more than the filter's trajectory (plus the margin)
/// while the filter's trajectory closes most of the refinement's loops
/// (`filter_missed`: closures_missed of the filter's trajectory; a filter's
/// map whose revisits never overlapped contradicts itself little).
bool keep_refined(const MapCheckOptions& o, const MapScore& filter, const MapScore& refined, double filter_missed = 0);

/// Shares, excess, verdict, the least consistent scans with their stamps.
Json to_json(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory);

/// "3.1 % of beams end in free space of the map, 0.2 % within 20 m stretches (...); least consistent scans 812 (t 1234.5 s, 40 %), ..."
std::string describe(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory);

}  // namespace slam::pipeline
