#pragma once
#include "slam/pose_graph/consistency.hpp"

namespace slam::pipeline {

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
