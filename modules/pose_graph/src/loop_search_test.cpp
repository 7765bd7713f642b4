// Loop search beyond the near radius (the wide search) and the rejection of
// closures the rest of the graph contradicts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "graph.hpp"
#include "optimizer.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/pose_graph/refine.hpp"
#include "test_world.hpp"

namespace {

using mrpt::poses::CPose2D;
using slam::pose_graph::refine_trajectory;
using slam::pose_graph::RefineOptions;
using slam::pose_graph::RefineStats;
using namespace slam::pose_graph::test;

double distance(const CPose2D& a, const CPose2D& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

double worst_error(const std::vector<CPose2D>& out, const std::vector<CPose2D>& truth) {
  double w = 0;
  for (std::size_t i = 0; i < out.size(); ++i) w = std::max(w, distance(out[i], truth[i]));
  return w;
}

/// The graph's own chain drifts as the odometry does: the sequential matches
/// never pass (local_min_score above any score), so every edge is the
/// odometry's increment and the loop arrives metres and degrees off; the
/// near search looks within 0.3 m only.
RefineOptions drifting_chain() {
  RefineOptions o;
  o.local_min_score = 2.0;
  o.loop_search_radius = 6, o.loop_linear_window = 0.3, o.loop_gate_xy = 0.3, o.loop_gate_per_m = 0;
  o.loop_min_gap = 30;
  return o;
}

TEST(WideLoopSearch, ClosesALoopBeyondTheNearWindow) {
  const auto truth = ring_path();
  const auto odo = drifting_odometry(truth, 1.06, 0.0005);
  const auto scans = scans_of(ring_world(), truth);
  RefineOptions near_only = drifting_chain();
  RefineStats near_stats;
  const auto a = refine_trajectory(odo, scans, near_only, &near_stats);
  ASSERT_GT(distance(odo.back(), truth.back()), 1.0) << "the drift must exceed the near window";
  EXPECT_EQ(near_stats.loop_closures_accepted, 0u) << "the near search should not reach the loop";
  EXPECT_GT(worst_error(a, truth), 0.5);

  RefineOptions wide = near_only;
  wide.loop_wide_every = 1, wide.loop_wide_candidates = 3, wide.loop_wide_retry = 5, wide.loop_wide_follow = true;
  wide.loop_wide_xy = 1.0, wide.loop_wide_per_m = 0.04, wide.loop_wide_max_window = 6;
  wide.loop_wide_angular = 0.35, wide.loop_wide_angular_per_m = 0;
  RefineStats st;
  const auto b = refine_trajectory(odo, scans, wide, &st);
  EXPECT_GT(st.loop_wide_searches, 0u);
  EXPECT_GT(st.loop_wide_matches, 0u);
  EXPECT_GT(st.loop_closures_accepted, 1u) << "a wide match is confirmed by the next keyframes";
  // The chain between closures is the odometry's: only the loop's end is fixed.
  const double near_end = distance(a.back(), truth.back()), wide_end = distance(b.back(), truth.back());
  EXPECT_LT(wide_end, 0.3) << "wide matches " << st.loop_wide_matches;
  EXPECT_LT(4 * wide_end, near_end);
  EXPECT_LT(worst_error(b, truth), worst_error(a, truth));
}

TEST(WideLoopSearch, LookAlikeCorridorsAreNotMerged) {
  // Two identical corridors 6 m apart, joined at their east end; the wide
  // window's cap (+- 8 m) would reach corridor A from corridor B, where
  // every scan fits perfectly. The path between them is too short to have
  // drifted 6 m (the drift bound per metre), so no such closure may be taken.
  const auto w = twin_corridors();
  const auto truth = twin_corridors_path();
  const auto odo = drifting_odometry(truth);
  RefineOptions o;
  o.loop_min_gap = 30, o.loop_wide_every = 1, o.loop_wide_candidates = 4, o.loop_wide_retry = 5;
  o.loop_wide_max_window = 8;
  RefineStats st;
  const auto out = refine_trajectory(odo, scans_of(w, truth), o, &st);
  EXPECT_GT(st.loop_wide_searches, 0u) << "corridor A must have been searched";
  EXPECT_LT(worst_error(out, truth), 0.5) << "accepted " << st.loop_closures_accepted << ", rejected "
                                         << st.loop_closures_rejected << ", wide matches " << st.loop_wide_matches;
}

TEST(WideLoopSearch, TheLocalSubmapPlacesAKeyframeInARowOfLookAlikeRooms) {
  // The wheels slip along the north corridor only (8 % short over 38 m): the
  // second lap comes back into the room row one room (3 m) ahead. One scan
  // fits the room the estimate says and its neighbours alike (the range is
  // too short to see the row's ends); the keyframes before it, round the
  // corner, fix which room it is.
  const auto truth = room_row_path();
  std::vector<CPose2D> odo{truth[0]};
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const CPose2D d = truth[i] - truth[i - 1];
    const double s = std::cos(truth[i].phi()) < -0.9 ? 0.947 : 1.0;
    odo.push_back(odo.back() + CPose2D(d.x() * s, d.y() * s, d.phi()));
  }
  const auto scans = scans_of(room_row_world(), truth, 5.0);
  RefineOptions o = drifting_chain();
  o.loop_wide_every = 1, o.loop_wide_candidates = 3, o.loop_wide_retry = 5, o.loop_wide_follow = true;
  o.loop_wide_xy = 1.0, o.loop_wide_per_m = 0.04, o.loop_wide_max_window = 6;
  o.loop_wide_angular = 0.35, o.loop_wide_angular_per_m = 0;
  RefineStats single_stats;
  const auto a = refine_trajectory(odo, scans, o, &single_stats);
  ASSERT_GT(distance(odo.back(), truth.back()), 1.0) << "the drift must exceed the near window";
  o.loop_wide_query_keyframes = 25, o.loop_wide_target_submaps = 1;
  RefineStats st;
  const auto b = refine_trajectory(odo, scans, o, &st);
  // The second pass along the row: from the last corner on.
  std::size_t row = truth.size() - 1;
  while (row > 0 && std::cos(truth[row - 1].phi()) > 0.99) --row;
  const auto second_pass = [&](const std::vector<CPose2D>& out) {
    return worst_error({out.begin() + row, out.end()}, {truth.begin() + row, truth.end()});
  };
  EXPECT_GT(second_pass(a), 1.0) << "one scan cannot tell the rooms apart";
  EXPECT_LT(second_pass(b), 0.3) << "accepted " << st.loop_closures_accepted << ", wide matches " << st.loop_wide_matches;
  std::vector<CPose2D> one_thread;
  slam::parallel::Arena(1).run([&] { one_thread = refine_trajectory(odo, scans, o); });
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_EQ(b[i], one_thread[i]) << "deterministic, whatever the threads";
}

TEST(WideLoopSearch, AWrongClosureOfferedIsRejected) {
  // A 40-node ring with exact sequential edges, three true closures and one
  // 2 m off: optimising keeps the true ones, drops the wrong one and leaves
  // the ring as it is.
  using namespace slam::pose_graph;
  Graph g;
  std::vector<CPose2D> truth;
  for (int i = 0; i < 40; ++i) {
    const double a = 2 * M_PI * i / 40;
    truth.emplace_back(5 * std::cos(a), 5 * std::sin(a), a + M_PI / 2);
  }
  g.poses = truth;
  auto edge = [&](int a, int b, const CPose2D& z, bool loop) {
    Edge e;
    e.from = a, e.to = b, e.z = z, e.loop = loop;
    e.sigma_xy = loop ? 0.05 : 0.02, e.sigma_phi = loop ? 0.0175 : 0.0087;
    g.edges.push_back(e);
  };
  for (int i = 1; i < 40; ++i) edge(i - 1, i, truth[i] - truth[i - 1], false);
  for (int i : {37, 38, 39}) edge(0, i, truth[i] - truth[0], true);
  edge(5, 30, (truth[30] - truth[5]) + CPose2D(2.0, 0, 0), true);
  RefineOptions o;
  RefineStats st;
  optimize(g, o, 30, kFinalRejectionRounds, st);
  EXPECT_EQ(st.loop_closures_rejected, 1u);
  EXPECT_FALSE(g.edges.back().active) << "the wrong closure must be dropped";
  for (std::size_t e = g.edges.size() - 4; e + 1 < g.edges.size(); ++e) EXPECT_TRUE(g.edges[e].active);
  EXPECT_LT(worst_error(g.poses, truth), 0.01);
}

}  // namespace
