#include "submaps.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "keyframes.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/scan_matching/scan_points.hpp"

namespace slam::pose_graph {

using mrpt::poses::CPose2D;

void Submaps::add_if_complete(const Graph& graph, int k) {
  const int size = std::max(2, o_.submap_keyframes), stride = std::max(1, size / 2);
  const int first = k + 1 - size;
  if (first < 0 || first % stride != 0) return;
  Submap s;
  s.first = first, s.last = k;
  const CPose2D inv = -graph.poses[first];
  for (int j = first; j <= k; ++j) {
    const CPose2D p = inv + graph.poses[j];
    append_transformed(graph.keyframes[j].map_points, p, s.points);
    s.centre.x += p.x() / (k - first + 1), s.centre.y += p.y() / (k - first + 1);
  }
  submaps_.push_back(std::move(s));
}

std::vector<int> Submaps::eligible(const Graph& graph, int k, const CPose2D& pose, std::vector<double>& distance) const {
  std::vector<int> ids;
  distance.clear();
  for (int s = 0; s < static_cast<int>(submaps_.size()); ++s) {
    const Submap& m = submaps_[s];
    if (m.last > k - o_.loop_min_gap) continue;
    const auto c = graph.poses[m.first] + mrpt::math::TPoint2D(m.centre.x, m.centre.y);
    ids.push_back(s), distance.push_back(std::hypot(c.x - pose.x(), c.y - pose.y()));
  }
  return ids;
}

std::vector<int> Submaps::candidates(const Graph& graph, int k, const CPose2D& pose) const {
  std::vector<double> d;
  const std::vector<int> all = eligible(graph, k, pose, d);
  std::vector<std::pair<double, int>> near;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (d[i] < o_.loop_search_radius) near.emplace_back(d[i], all[i]);
  std::sort(near.begin(), near.end());
  if (static_cast<int>(near.size()) > o_.loop_max_candidates) near.resize(std::max(0, o_.loop_max_candidates));
  std::vector<int> ids;
  for (const auto& n : near) ids.push_back(n.second);
  return ids;
}

void Submaps::ensure_pyramids(const std::vector<int>& ids) {
  std::vector<int> missing;
  for (int id : ids) {
    cache_.erase(std::remove(cache_.begin(), cache_.end(), id), cache_.end());
    cache_.push_back(id);
    if (!submaps_[id].pyramid) missing.push_back(id);
  }
  parallel::for_each(missing.size(), [&](std::size_t i) {
    Submap& m = submaps_[missing[i]];
    m.pyramid = std::make_shared<const std::vector<LikelihoodGrid>>(
        build_pyramid(LikelihoodGrid(m.points, o_.grid_resolution, o_.grid_sigma), o_.loop_branch_depth));
  });
  while (static_cast<int>(cache_.size()) > std::max(o_.loop_cached_submaps, static_cast<int>(ids.size()))) {
    submaps_[cache_.front()].pyramid.reset();
    cache_.pop_front();
  }
}

std::shared_ptr<const std::vector<LikelihoodGrid>> Submaps::merged_pyramid(const Graph& graph, int k, int id,
                                                                            int r) const {
  const CPose2D inv = -graph.poses[submaps_[id].first];
  std::vector<Point2> pts;
  const int lo = std::max(0, id - r), hi = std::min(static_cast<int>(submaps_.size()) - 1, id + r);
  for (int s = lo; s <= hi; ++s)
    if (s == id || submaps_[s].last <= k - o_.loop_min_gap)
      append_transformed(submaps_[s].points, inv + graph.poses[submaps_[s].first], pts);
  return std::make_shared<const std::vector<LikelihoodGrid>>(
      build_pyramid(LikelihoodGrid(scan_matching::voxel_filter(pts, o_.grid_resolution), o_.grid_resolution,
                                   o_.grid_sigma),
                    o_.loop_branch_depth));
}

void Submaps::release_pyramids(const std::vector<int>& ids) {
  for (int id : ids) {
    cache_.erase(std::remove(cache_.begin(), cache_.end(), id), cache_.end());
    submaps_[id].pyramid.reset();
  }
}

}  // namespace slam::pose_graph
