#pragma once
#include <deque>
#include <memory>
#include <vector>

#include "graph.hpp"
#include "slam/scan_matching/likelihood_grid.hpp"
#include "slam/pose_graph/refine.hpp"

namespace slam::pose_graph {

using scan_matching::LikelihoodGrid;

/// A frozen run of keyframes for loop closure, in the frame of its first keyframe.
struct Submap {
  int first = 0, last = 0;  ///< keyframe range
  std::vector<Point2> points;
  Point2 centre;  ///< mean keyframe position, submap frame
  std::shared_ptr<const std::vector<LikelihoodGrid>> pyramid;  ///< built on demand (Submaps::ensure_pyramids)
};

/// The submaps of a growing graph: one every submap_keyframes / 2 keyframes,
/// each submap_keyframes long, with a bounded cache of their search pyramids.
class Submaps {
 public:
  explicit Submaps(const RefineOptions& o) : o_(o) {}

  /// Freezes a submap ending at keyframe k when one is due.
  void add_if_complete(const Graph& graph, int k);
  /// Old enough submaps whose centres lie near keyframe k, nearest first
  /// (at most loop_max_candidates).
  std::vector<int> candidates(const Graph& graph, int k) const;
  /// Builds the missing grid pyramids of these submaps; keeps the most
  /// recently used ones only (memory), which changes speed, not results.
  void ensure_pyramids(const std::vector<int>& ids);

  const Submap& operator[](int id) const { return submaps_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return submaps_.size(); }

 private:
  const RefineOptions& o_;
  std::vector<Submap> submaps_;
  std::deque<int> cache_;  // submaps holding a pyramid, least recently used first
};

}  // namespace slam::pose_graph
