#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "slam/rbpf_slam/options.hpp"

namespace slam::pipeline {

/// [slam]: the Rao-Blackwellised particle filter over the lidar scans.
struct SlamStageOptions {
  bool enabled = true;
  int snapshot_every = 0;
  std::string initial_map;   ///< a saved map (.gridmap / map_server .yaml) to continue; empty = a new map
  std::string initial_pose;  ///< "X,Y,YAW": where the log starts in initial_map; empty = global localization
  rbpf_slam::RbpfOptions filter;
  /// Called after each scan the filter processed, with the scans done so far
  /// (not an ini key: a hook for callers and tests).
  std::function<void(std::size_t)> after_scan;
};

template <class Keys>
void declare_options(Keys& k, SlamStageOptions& o) {
  k.add("enabled", o.enabled, "Run the particle filter (false: the estimate is dead reckoning).");
  declare_options(k, o.filter);
  k.add("snapshot_every", o.snapshot_every, "Write snapshots/snapshot_<scan>.png every N scans; 0 = off.");
  k.path("initial_map", o.initial_map, "Continue this saved map (.gridmap, or a map_server .yaml) with the log, in its frame. Empty: a new map.");
  k.add("initial_pose", o.initial_pose, "With initial_map: the log's start X,Y,YAW (m, m, rad) in the map's frame. Empty: found by global localization ([localize] settings).");
}

}  // namespace slam::pipeline
