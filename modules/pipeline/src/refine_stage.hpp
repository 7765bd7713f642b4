#pragma once
#include <string>
#include <vector>

#include "slam/io/sensor_log.hpp"
#include "slam/odometry/wheel_odometry.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::app {

/// [refine]: optional pose-graph refinement of the filter's trajectory
/// (scan-matching constraints, loop closures, MRPT SPA optimisation).
struct RefineStageOptions {
  bool enabled = false;
  pose_graph::RefineOptions graph;
};

template <class Keys>
void declare_options(Keys& k, RefineStageOptions& o) {
  k.add("enabled", o.enabled, "Refine the filter's best trajectory with a pose graph.");
  declare_options(k, o.graph);
}

struct RefineStageResult {
  std::vector<odometry::TimedPose> trajectory;  ///< one refined pose per input pose, same stamps
  std::string summary_json;                     ///< a JSON object for summary.json's "refine" field
  double seconds = 0;
};

/// Refines `estimate` (one pose per scan of `log`, in scan order).
RefineStageResult run_refine_stage(const RefineStageOptions& o, const io::SensorLog& log,
                                   const std::vector<odometry::TimedPose>& estimate,
                                   const std::vector<odometry::TimedPose>& odometry);

}  // namespace slam::app
