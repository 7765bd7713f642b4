#pragma once
#include "slam/pose_graph/refine_options.hpp"

namespace slam::pipeline {

/// [refine]: optional pose-graph refinement of the filter's trajectory.
struct RefineStageOptions {
  bool enabled = false;
  pose_graph::RefineOptions graph;
};

template <class Keys>
void declare_options(Keys& k, RefineStageOptions& o) {
  k.add("enabled", o.enabled, "Refine the filter's best trajectory with a pose graph.");
  declare_options(k, o.graph);
}

}  // namespace slam::pipeline
