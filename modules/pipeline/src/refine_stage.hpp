#pragma once
#include <cstdint>
#include <vector>

#include "slam/io/map_image.hpp"
#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pipeline/stage_options.hpp"
#include "slam/pose_graph/refine.hpp"
#include "stage.hpp"

namespace slam::rbpf_slam {
class GridMap;
}

namespace slam::pipeline {

struct RefineStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< one refined pose per input pose, same stamps
  Json summary;                                 ///< summary.json's "refine" object
  std::vector<pose_graph::Closure> closures;    ///< the loop closures of the final graph (scan indices)
  double seconds = 0;
};

/// Refines `estimate` (one pose per scan of `log`, in scan order) with the
/// pose graph, the odometry predicting and pulling the matches.
RefineStageResult run_refine_stage(const RefineStageOptions& o, const io::SensorLog& log,
                                   const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry);

/// A map belongs to its trajectory: rebuilds it on `trajectory` (the scans
/// the filter would insert, with its map options) and writes it
/// (write_map_outputs). Returns where it lies; `cells` (optional) gets its
/// map.pgm's pixels.
io::GeoRef rebuild_map(const rbpf_slam::RbpfOptions& mapping, const io::SensorLog& log,
                       const std::vector<odometry::TimedPose>& trajectory,
                       const std::vector<odometry::TimedPose>& odometry, const RunContext& run,
                       const rbpf_slam::GridMap* base_map = nullptr, std::vector<std::uint8_t>* cells = nullptr);

}  // namespace slam::pipeline
