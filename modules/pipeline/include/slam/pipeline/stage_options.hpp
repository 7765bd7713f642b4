#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "slam/localization/options.hpp"
#include "slam/pose_graph/consistency.hpp"
#include "slam/pose_graph/refine_options.hpp"
#include "slam/rbpf_slam/options.hpp"
#include "slam/texture/texture_builder.hpp"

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

template <class Keys>
void declare_options(Keys& k, LocalizeStageOptions& o) {
  k.path("map", o.map, "The saved map: a .gridmap (as slam_app writes it) or a map_server .yaml. Empty: SLAM as usual.");
  k.add("initial", o.initial, "Start pose X,Y,YAW (m, m, rad) in the map's frame: tracking from there. Empty: global localization.");
  k.add("initial_spread_xy", o.initial_spread_xy, "Std of the start particles around initial (m).");
  k.add("initial_spread_yaw", o.initial_spread_yaw, "Std of the start particles' heading (rad).");
  k.add("seed", o.seed, "Random seed: the same seed gives the same result.");
  k.add("snapshot_every", o.snapshot_every, "Write snapshots/snapshot_<scan>.png (map, particles, path) every N scans; 0 = off.");
  k.add("backfill", o.backfill, "Poses before convergence (and while lost) from tracking the log backwards from where it converged.");
  k.add("alike_fit", o.alike_fit, "Two places whose scan fits differ by at most this (0..1) look alike...");
  k.add("alike_distance", o.alike_distance, "...and looking alike for this many m of travel gives the 'ambiguous' warning, even once converged.");
  declare_options(k, o.filter);
  declare_options(k, o.field);
}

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

/// [texture]: the floor texture map (and optional 3-D exports) from the RGB-D frames.
struct TextureStageOptions {
  std::string trajectory;
  double rgb_pair_tolerance = 0.05;
  double resolution = 0.05, margin = 5.0;
  std::string paint_cells = "free";  ///< all | known | free: which occupancy-map cells the texture may paint
  texture::TextureOptions builder;
};

template <class Keys>
void declare_options(Keys& k, TextureStageOptions& o) {
  k.path("trajectory", o.trajectory, "TUM trajectory to texture with (e.g. the ground truth); empty = the final SLAM estimate.");
  k.add("rgb_pair_tolerance", o.rgb_pair_tolerance, "Seconds: a disparity frame pairs with the nearest RGB frame this close; others are skipped and counted.");
  k.add("resolution", o.resolution, "Cell size (m) when no occupancy map sets the grid.");
  k.add("margin", o.margin, "Metres around the trajectory when no occupancy map sets the grid.");
  k.choice("paint_cells", o.paint_cells, {"all", "known", "free"}, "Which cells of the occupancy map the floor texture may paint: free (a pose error cannot smear the floor into walls or beyond them), known (free or occupied), or all.");
  declare_options(k, o.builder);
}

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
  /// A refinement that fails is still kept when it contradicts itself no more
  /// than the filter's map does plus this; otherwise the filter's is kept.
  double refine_margin = 0.002;
  /// ... unless the filter's trajectory misses more than this share of the
  /// refinement's closures by over 1 m: then its map contradicts itself
  /// little only because its revisits never overlapped, and the refinement
  /// is kept (both are suspect).
  double unclosed_share = 0.5;
  bool strict = false;  ///< a suspect map makes slam_app exit with code 3 (also --strict)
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
  k.add("unclosed_share", o.unclosed_share,
        "... unless the filter's trajectory misses more than this share of the refinement's closures by over 1 m "
        "(its loops are not closed): then the refinement is kept; both count as suspect.");
  k.add("strict", o.strict, "A suspect map makes slam_app exit with code 3 after writing its outputs (also --strict).");
  k.add("local_travel", o.score.local_travel, "m of travel per local stretch (each scored against its own map).");
  k.add("resolution", o.score.resolution, "m per cell of the evidence grid.");
  k.add("max_range", o.score.max_range, "m; longer beams are not scored.");
  k.add("min_travel", o.score.min_travel, "m; scans closer than this (and min_turn) to the last one used are skipped.");
  k.add("min_turn", o.score.min_turn, "rad; see min_travel.");
}

}  // namespace slam::pipeline
