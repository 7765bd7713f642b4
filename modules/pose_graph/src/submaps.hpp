#pragma once
#include <algorithm>
#include <deque>
#include <memory>
#include <utility>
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
  /// Old enough submaps whose centres lie near `pose` (keyframe k's, or
  /// where a pending closure puts it), nearest first (at most loop_max_candidates).
  std::vector<int> candidates(const Graph& graph, int k, const mrpt::poses::CPose2D& pose) const;
  /// For the wide search: old enough submaps whose centre keyframe k may
  /// see given the drift bound (`bound(id)` m), nearest first, skipping
  /// those tried within loop_wide_retry keyframes; at most loop_wide_candidates.
  /// Marks the ones returned as tried at k.
  template <class Bound>
  std::vector<int> wide_candidates(const Graph& graph, int k, Bound bound);
  /// Builds the missing grid pyramids of these submaps; keeps the most
  /// recently used ones only (memory), which changes speed, not results.
  void ensure_pyramids(const std::vector<int>& ids);
  /// A pyramid of submap `id` merged with up to `r` neighbours on each side
  /// (those that end loop_min_gap keyframes before k), in submap id's frame.
  /// Not cached: the wide search uses each once per loop_wide_retry.
  std::shared_ptr<const std::vector<LikelihoodGrid>> merged_pyramid(const Graph& graph, int k, int id, int r) const;
  /// Frees these submaps' pyramids (the wide search's far submaps: tried
  /// once per loop_wide_retry, they would only crowd the cache).
  void release_pyramids(const std::vector<int>& ids);

  const Submap& operator[](int id) const { return submaps_[static_cast<std::size_t>(id)]; }
  std::size_t size() const { return submaps_.size(); }

 private:
  const RefineOptions& o_;
  std::vector<int> eligible(const Graph& graph, int k, const mrpt::poses::CPose2D& pose,
                            std::vector<double>& distance) const;

  std::vector<Submap> submaps_;
  std::vector<int> wide_tried_;  // keyframe of each submap's last wide search
  std::deque<int> cache_;  // submaps holding a pyramid, least recently used first
};

template <class Bound>
std::vector<int> Submaps::wide_candidates(const Graph& graph, int k, Bound bound) {
  std::vector<double> d;
  const std::vector<int> ids = eligible(graph, k, graph.poses[k], d);
  std::vector<std::pair<double, int>> near;
  wide_tried_.resize(submaps_.size(), -1000000);
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (d[i] < bound(ids[i]) + o_.loop_search_radius && k - wide_tried_[ids[i]] >= o_.loop_wide_retry)
      near.emplace_back(d[i], ids[i]);
  std::sort(near.begin(), near.end());
  if (static_cast<int>(near.size()) > o_.loop_wide_candidates) near.resize(std::max(0, o_.loop_wide_candidates));
  std::vector<int> out;
  for (const auto& n : near) out.push_back(n.second), wide_tried_[n.second] = k;
  return out;
}

}  // namespace slam::pose_graph
