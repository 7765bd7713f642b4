#pragma once
#include <string>

#include "slam/localization/field_options.hpp"
#include "slam/localization/options.hpp"

namespace slam::pipeline {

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
  /// Two-filter smoothing: a second filter tracks the log backwards from the
  /// last converged scan, and where both are converged and agree (within
  /// cluster_xy / cluster_yaw) trajectory.tum holds their inverse-variance
  /// weighted mean (localization::fuse). 1.5-1.7x the CPU time.
  bool smooth = false;
  /// Look-alike places: two places whose fits differ by at most alike_fit
  /// while the second holds the ambiguous_weight, for alike_distance m of
  /// travel, give the "ambiguous" warning even when the filter then settles
  /// on one (small differences of the map decided, not the building).
  double alike_fit = 0.02;
  double alike_distance = 2.0;
  localization::LocalizerOptions filter;
  localization::FieldOptions field;
};

template <class Keys>
void declare_options(Keys& k, LocalizeStageOptions& o) {
  k.path("map", o.map, "The saved map: a .gridmap (as slam_app writes it) or a map_server .yaml. Empty: SLAM as usual.");
  k.add("initial", o.initial, "Start pose X,Y,YAW (m, m, rad) in the map's frame: tracking from there. Empty: global localization.");
  k.add("initial_spread_xy", o.initial_spread_xy, "Std of the start particles around initial (m).");
  k.add("initial_spread_yaw", o.initial_spread_yaw, "Std of the start particles' heading (rad).");
  k.add("seed", o.seed, "Random seed: the same seed gives the same result.");
  k.add("snapshot_every", o.snapshot_every, "Write snapshots/snapshot_<scan>.png (map, particles, path) every N scans; 0 = off.");
  k.add("backfill", o.backfill, "Poses before convergence (and while lost) from tracking the log backwards from where it converged.");
  k.add("smooth", o.smooth, "Two-filter smoothing: a second filter runs backwards from the last converged scan; where both agree the trajectory is their weighted mean (1.5-1.7x the CPU time on the real logs).");
  k.add("alike_fit", o.alike_fit, "Two places whose scan fits differ by at most this (0..1) look alike...");
  k.add("alike_distance", o.alike_distance, "...and looking alike for this many m of travel gives the 'ambiguous' warning, even once converged.");
  declare_options(k, o.filter);
  declare_options(k, o.field);
}

}  // namespace slam::pipeline
