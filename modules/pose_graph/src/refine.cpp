#include "slam/pose_graph/refine.hpp"

#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <stdexcept>
#include <thread>
#include <limits>
#include <queue>
#include <unordered_set>

#include "likelihood_grid.hpp"
#include "slam/pose_graph/consistency.hpp"
#include "scan_matcher.hpp"

namespace slam::pose_graph {
namespace {

using mrpt::poses::CPose2D;

/// Valid beams as points in the robot frame (laser mount applied).
std::vector<Point2> scan_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o,
                                double range_margin = 0) {
  std::vector<Point2> out;
  const CPose2D mount(scan.sensorPose.x(), scan.sensorPose.y(), scan.sensorPose.yaw());
  const double max_r = std::min(o.max_range, static_cast<double>(scan.maxRange) - 1e-3) - range_margin;
  for (std::size_t i = 0; i < scan.getScanSize(); ++i) {
    if (!scan.getScanRangeValidity(i)) continue;
    const double r = scan.getScanRange(i);
    if (!(r >= o.min_range && r <= max_r)) continue;
    const double a = scan.getScanAngle(i);
    const auto p = mount + mrpt::math::TPoint2D(r * std::cos(a), r * std::sin(a));
    out.push_back({p.x, p.y});
  }
  return out;
}

/// Valid beams as a polyline in the robot frame: consecutive end points are
/// joined where they lie on one straight surface (the join continues a
/// neighbouring join: its far end lies within `surface_max_offset` of that
/// join's line, so a grazing beam into a doorway does not bend the wall; is at most
/// `surface_max_gap` long and makes at least `surface_min_incidence` with
/// the beam, else it is a jump in depth), and the joins are sampled every
/// `step` m. With a beam every degree a wall seen at a grazing angle is hit
/// metres apart; as separate points it would only match a scan that hits it
/// at the same places, i.e. one taken from the same spot (a corridor then
/// pulls each scan back towards the one before).
std::vector<Point2> surface_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o, double step) {
  const CPose2D mount(scan.sensorPose.x(), scan.sensorPose.y(), scan.sensorPose.yaw());
  const double max_r = std::min(o.max_range, static_cast<double>(scan.maxRange) - 1e-3);
  std::vector<Point2> p;
  std::vector<std::size_t> beam;
  for (std::size_t i = 0; i < scan.getScanSize(); ++i) {
    if (!scan.getScanRangeValidity(i)) continue;
    const double r = scan.getScanRange(i);
    if (!(r >= o.min_range && r <= max_r)) continue;
    const double a = scan.getScanAngle(i);
    const auto q = mount + mrpt::math::TPoint2D(r * std::cos(a), r * std::sin(a));
    p.push_back({q.x, q.y});
    beam.push_back(i);
  }
  const std::size_t n = p.size();
  // Join j links p[j] and p[j + 1] (adjacent beams only).
  auto adjacent = [&](std::size_t j) { return j + 1 < n && beam[j + 1] == beam[j] + 1; };
  // Does point c lie on the line through a and b (within surface_max_offset)?
  auto on_line = [&](const Point2& a, const Point2& b, const Point2& c) {
    const double ux = b.x - a.x, uy = b.y - a.y, l = std::hypot(ux, uy);
    return l > 0 && std::abs(ux * (c.y - a.y) - uy * (c.x - a.x)) / l <= o.surface_max_offset;
  };
  const double sin_min = std::sin(o.surface_min_incidence);
  std::vector<Point2> out;
  for (std::size_t j = 0; j < n; ++j) {
    out.push_back(p[j]);
    if (!adjacent(j)) continue;
    const double sx = p[j + 1].x - p[j].x, sy = p[j + 1].y - p[j].y, len = std::hypot(sx, sy);
    const double bx = p[j + 1].x - mount.x(), by = p[j + 1].y - mount.y(), bl = std::hypot(bx, by);
    const double sine = len > 0 && bl > 0 ? std::abs(bx * sy - by * sx) / (len * bl) : 1.0;
    if (len > o.surface_max_gap || sine < sin_min) continue;
    const bool continues = (j > 0 && adjacent(j - 1) && on_line(p[j - 1], p[j], p[j + 1])) ||
                           (adjacent(j + 1) && on_line(p[j + 1], p[j + 2], p[j]));
    if (!continues) continue;
    const int m = static_cast<int>(len / step);
    for (int k = 1; k <= m; ++k) out.push_back({p[j].x + sx * k / (m + 1), p[j].y + sy * k / (m + 1)});
  }
  return out;
}

/// Keeps the first point of each voxel (scan order), so the result is deterministic.
std::vector<Point2> voxel_filter(const std::vector<Point2>& pts, double voxel) {
  std::unordered_set<std::uint64_t> seen;
  std::vector<Point2> out;
  for (const auto& p : pts) {
    const auto ix = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.x / voxel)));
    const auto iy = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::floor(p.y / voxel)));
    if (seen.insert((std::uint64_t{ix} << 32) | iy).second) out.push_back(p);
  }
  return out;
}

/// Bounding box {xmin, ymin, xmax, ymax} of points seen from `pose`, grown by `margin`.
std::array<double, 4> reach(const std::vector<Point2>& pts, const CPose2D& pose, double margin) {
  std::array<double, 4> box{1e300, 1e300, -1e300, -1e300};
  const double c = std::cos(pose.phi()), s = std::sin(pose.phi());
  for (const auto& p : pts) {
    const double x = c * p.x - s * p.y + pose.x(), y = s * p.x + c * p.y + pose.y();
    box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
    box[2] = std::max(box[2], x), box[3] = std::max(box[3], y);
  }
  box[0] -= margin, box[1] -= margin, box[2] += margin, box[3] += margin;
  return box;
}

void append_transformed(const std::vector<Point2>& pts, const CPose2D& T, std::vector<Point2>& out) {
  const double c = std::cos(T.phi()), s = std::sin(T.phi());
  for (const auto& p : pts) out.push_back({c * p.x - s * p.y + T.x(), s * p.x + c * p.y + T.y()});
}

/// Runs fn(i) for i in [0, n) on up to `threads` threads (static interleaving).
template <class F>
void parallel_for(std::size_t n, int threads, F fn) {
  const std::size_t t = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < t; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += t) fn(i);
    });
  for (auto& th : pool) th.join();
}

struct Keyframe {
  std::size_t scan = 0;
  CPose2D init;                      // initial estimate
  std::vector<Point2> map_points;    // robot frame, thinned to the grid resolution
  std::vector<Point2> match_points;  // robot frame, thinned to match_voxel
};

struct Submap {
  int first = 0, last = 0;      // keyframe range; points are in the frame of `first`
  std::vector<Point2> points;
  Point2 centre;                // mean keyframe position, submap frame
  std::shared_ptr<const std::vector<LikelihoodGrid>> pyramid;  // built on demand, see ensure_pyramids
};

struct Edge {
  int from = 0, to = 0;
  CPose2D z;                    // pose of `to` in the frame of `from`
  double sigma_xy = 0, sigma_phi = 0;
  bool loop = false, active = true;
  bool verified = false;        // a closure that has survived an optimisation
};

/// The final optimisation re-solves until every closure is consistent, within this many rounds.
constexpr int kFinalRejectionRounds = 20;

template <class F>
void timed(double& acc, F fn) {
  const auto t0 = std::chrono::steady_clock::now();
  fn();
  acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

class Refiner {
 public:
  Refiner(const RefineOptions& o, RefineStats& st) : o_(o), st_(st) {}

  std::vector<CPose2D> run(const std::vector<CPose2D>& poses,
                           const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
                           const std::vector<CPose2D>& odometry, const std::vector<double>& stamps) {
    poses_ = &poses, odometry_ = &odometry, stamps_ = &stamps, scans_ = &scans;
    if (stamps.size() >= 2) {
      std::vector<double> gaps;
      for (std::size_t i = 1; i < stamps.size(); ++i) gaps.push_back(stamps[i] - stamps[i - 1]);
      std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
      median_gap_ = gaps[gaps.size() / 2];
    }
    select_keyframes(poses, scans);
    if (kf_.empty()) return poses;
    est_.push_back(kf_[0].init);
    travel_.push_back(0.0);
    int last_opt = 0;
    bool pending = false;
    for (int k = 1; k < static_cast<int>(kf_.size()); ++k) {
      timed(st_.seconds_sequential, [&] { add_sequential(k); });
      maybe_add_submap(k);
      timed(st_.seconds_loops, [&] {
        // Search every loop_every_m of travel (at least every loop_every keyframes, for turns on the spot).
        if ((travel_[k] - last_query_travel_ >= o_.loop_every_m || k - last_query_ >= o_.loop_every)) {
          last_query_travel_ = travel_[k], last_query_ = k;
          if (search_loops(k)) pending = true;
        }
      });
      // Optimising costs O(graph size): the interval grows with the graph.
      const int interval = std::max(o_.optimize_every, static_cast<int>(o_.optimize_growth * k));
      if (pending && k - last_opt >= interval) {
        timed(st_.seconds_optimize, [&] { optimize(o_.optimizer_iterations, o_.rejection_rounds); });
        pending = false, last_opt = k;
      }
    }
    if (pending || st_.loop_closures_accepted > 0)
      timed(st_.seconds_optimize, [&] { optimize(o_.final_optimizer_iterations, kFinalRejectionRounds); });
    std::vector<CPose2D> out;
    timed(st_.seconds_non_keyframes, [&] { out = all_poses(poses, scans); });
    return out;
  }

 private:
  void select_keyframes(const std::vector<CPose2D>& poses,
                        const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans) {
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (!scans[i]) continue;
      if (!kf_.empty()) {
        const CPose2D d = poses[i] - kf_.back().init;
        if (d.norm() < o_.keyframe_distance && std::abs(d.phi()) < o_.keyframe_angle) continue;
      }
      auto pts = scan_points(*scans[i], o_);
      if (pts.size() < 10) continue;
      Keyframe f;
      f.scan = i, f.init = poses[i];
      f.map_points = voxel_filter(o_.surface_max_gap > 0 ? surface_points(*scans[i], o_, o_.grid_resolution) : pts,
                                  o_.grid_resolution);
      // Matched points stop short of the map's reach: a scan sees a little
      // further along a corridor than the keyframes before it, and points
      // beyond the map would pull the match back towards them.
      f.match_points = voxel_filter(scan_points(*scans[i], o_, o_.match_range_margin), o_.match_voxel);
      if (std::getenv("SLAM_DUMP_KF") && kf_.size() == 100) {
        FILE* fo = std::fopen("/tmp/loops/kf_dump.txt", "w");
        for (const auto& q : f.map_points) std::fprintf(fo, "M %.4f %.4f\n", q.x, q.y);
        for (const auto& q : pts) std::fprintf(fo, "P %.4f %.4f\n", q.x, q.y);
        std::fclose(fo);
      }
      kf_.push_back(std::move(f));
    }
    st_.keyframes = kf_.size();
  }


  /// Predicted motion from scan a to scan b: the odometry's where it agrees
  /// with the initial estimate's (it is locally the more precise of the two;
  /// the estimate survives odometry glitches), else the estimate's.
  CPose2D predicted_motion(std::size_t a, std::size_t b, bool* from_odometry = nullptr) const {
    const CPose2D est = (*poses_)[b] - (*poses_)[a];
    if (from_odometry) *from_odometry = false;
    if (odometry_->empty()) return est;
    const CPose2D odo = (*odometry_)[b] - (*odometry_)[a];
    const CPose2D d = (-est) + odo;
    if (d.norm() > o_.odometry_agreement_xy || std::abs(d.phi()) > o_.odometry_agreement_phi) return est;
    if (from_odometry) *from_odometry = regular_stamp(a) && regular_stamp(b);
    return odo;
  }

  /// A stamp that bunches up with its neighbours' (logger buffering) says
  /// little about when the scan was taken, nor does the odometry read at it.
  bool regular_stamp(std::size_t i) const {
    if (stamps_->empty()) return true;
    const double min_gap = o_.irregular_stamp_fraction * median_gap_;
    const auto& t = *stamps_;
    return (i == 0 || t[i] - t[i - 1] >= min_gap) && (i + 1 == t.size() || t[i + 1] - t[i] >= min_gap);
  }

  /// The pull towards a prediction, where the odometry made it (the filter's
  /// own increments are no more precise than the scan match).
  MatchPrior local_prior(const CPose2D& guess, bool from_odometry) const {
    MatchPrior p;
    p.pose = guess;
    if (from_odometry) p.translation_weight = o_.local_translation_weight, p.rotation_weight = o_.local_rotation_weight;
    return p;
  }

  void add_sequential(int k) {
    // Two predictions: the wheel odometry's and the initial estimate's. Each
    // is matched; the odometry's wins unless the estimate's fits clearly
    // better (odometry glitches), so neither a poor filter nor a slipping
    // wheel decides alone.
    struct Guess {
      CPose2D pose;
      bool from_odometry;
    };
    std::vector<Guess> guesses;
    const std::size_t a = kf_[k - 1].scan, b = kf_[k].scan;
    const CPose2D by_estimate = est_[k - 1] + ((*poses_)[b] - (*poses_)[a]);
    if (!odometry_->empty() && regular_stamp(a) && regular_stamp(b))
      guesses.push_back({est_[k - 1] + ((*odometry_)[b] - (*odometry_)[a]), true});
    if (guesses.empty() || (-guesses[0].pose + by_estimate).norm() > 0.02 ||
        std::abs((-guesses[0].pose + by_estimate).phi()) > 0.01)
      guesses.push_back({by_estimate, false});
    // Local map in the world frame (frame of keyframe k-1 would do equally).
    std::vector<Point2> pts;
    for (int j = local_map_start(k); j < k; ++j) append_transformed(kf_[j].map_points, est_[j], pts);
    // Only the part of the map the scan can reach within the window (speed).
    auto box = reach(kf_[k].match_points, guesses[0].pose, o_.local_linear_window + 1.0);
    for (const auto& g : guesses) {
      const auto bg = reach(kf_[k].match_points, g.pose, o_.local_linear_window + 1.0);
      box[0] = std::min(box[0], bg[0]), box[1] = std::min(box[1], bg[1]);
      box[2] = std::max(box[2], bg[2]), box[3] = std::max(box[3], bg[3]);
    }
    const auto pyramid = build_pyramid(LikelihoodGrid(pts, o_.grid_resolution, o_.grid_sigma, box.data()), 3);
    bool ok = false;
    CPose2D pose = guesses[0].pose;
    double best = -1;
    for (const auto& g : guesses) {
      SearchOptions so;
      so.linear_window = o_.local_linear_window, so.angular_window = o_.local_angular_window;
      so.angular_step = o_.local_angular_step;
      so.prior_linear_sigma = o_.local_prior_linear_sigma, so.prior_angular_sigma = o_.local_prior_angular_sigma;
      // Where the odometry predicts, a look-alike stretch of corridor half a
      // metre away must not win on a marginally better score.
      if (g.from_odometry) so.prior_linear_sigma = o_.local_prior_linear_sigma_odometry;
      const MatchResult coarse = correlative_search(pyramid, kf_[k].match_points, g.pose, so);
      const MatchPrior prior = local_prior(g.pose, g.from_odometry);
      const MatchResult fine = refine_match(pyramid[0], kf_[k].match_points, coarse.pose, &prior, 30);
      const bool good = fine.score >= o_.local_min_score && (fine.pose - coarse.pose).norm() < 2 * o_.grid_resolution;
      const double margin = g.from_odometry ? 0.0 : o_.estimate_score_margin;
      if (good && fine.score - margin > best) best = fine.score - margin, pose = fine.pose, ok = true;
    }
    if (!ok) pose = guesses.back().pose;  // the estimate's, when matching fails
    est_.push_back(pose);
    travel_.push_back(travel_.back() + (pose - est_[k - 1]).norm());
    Edge e;
    e.from = k - 1, e.to = k, e.z = pose - est_[k - 1];
    e.sigma_xy = ok ? o_.sequential_sigma_xy : o_.odometry_sigma_xy;
    e.sigma_phi = ok ? o_.sequential_sigma_phi : o_.odometry_sigma_phi;
    edges_.push_back(e);
    ++(ok ? st_.sequential_edges : st_.odometry_edges);
  }

  /// First keyframe of the local map for keyframe k: those within
  /// local_map_m of travel before it, at least local_map_min_keyframes and at
  /// most local_map_keyframes of them.
  int local_map_start(int k) const {
    int j = k - 1;
    while (j > 0 && k - j < o_.local_map_keyframes &&
           (k - j < o_.local_map_min_keyframes || travel_[k - 1] - travel_[j - 1] <= o_.local_map_m))
      --j;
    return std::max(0, j);
  }

  /// Submaps span submap_length of travel (at most submap_keyframes
  /// keyframes) and start every half of that, so consecutive ones overlap.
  void maybe_add_submap(int k) {
    if (open_.empty() || travel_[k] - travel_[open_.back()] >= o_.submap_length / 2) open_.push_back(k);
    while (!open_.empty()) {
      const int first = open_.front();
      if (travel_[k] - travel_[first] < o_.submap_length && k - first + 1 < o_.submap_keyframes) break;
      open_.pop_front();
      Submap s;
      s.first = first, s.last = k;
      const CPose2D inv = -est_[first];
      for (int j = first; j <= k; ++j) {
        const CPose2D p = inv + est_[j];
        append_transformed(kf_[j].map_points, p, s.points);
        s.centre.x += p.x() / (k - first + 1), s.centre.y += p.y() / (k - first + 1);
      }
      submaps_.push_back(std::move(s));
      tried_travel_.push_back(-1e300);
      attempts_.push_back(0);
      st_.submaps = submaps_.size();
    }
  }

  /// Is submap m old enough to close a loop with keyframe k?
  bool old_enough(const Submap& m, int k) const {
    return k - m.last >= o_.loop_min_gap && travel_[k] - travel_[m.last] >= o_.loop_min_gap_m;
  }

  /// Path length from keyframe k to every keyframe along the graph's edges
  /// (sequential ones weigh the distance travelled, accepted closures
  /// nothing), up to max_d: how far the estimate may have drifted between
  /// the two, whatever the drift did to their estimated positions.
  std::vector<double> graph_distance(int k, double max_d) const {
    const int n = static_cast<int>(est_.size());
    std::vector<std::vector<int>> loops(n);
    for (const auto& e : edges_)
      if (e.loop && e.active && e.verified) loops[e.from].push_back(e.to), loops[e.to].push_back(e.from);
    std::vector<double> d(n, std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
    d[k] = 0;
    q.push({0.0, k});
    while (!q.empty()) {
      const auto [dk, u] = q.top();
      q.pop();
      if (dk > d[u] || dk > max_d) continue;
      auto relax = [&](int v, double w) {
        if (dk + w < d[v]) d[v] = dk + w, q.push({d[v], v});
      };
      if (u > 0) relax(u - 1, std::abs(travel_[u] - travel_[u - 1]));
      if (u + 1 < n) relax(u + 1, std::abs(travel_[u + 1] - travel_[u]));
      for (int v : loops[u]) relax(v, 0.0);
    }
    return d;
  }

  /// Loop closures for keyframe k: each old submap it may overlap is a
  /// candidate, with a search window that grows with the path length between
  /// them along the graph (the drift allowed), not with a fixed radius around
  /// a drifted estimate. At most loop_max_candidates searches per keyframe,
  /// the least tried and nearest (in window units) first.
  bool search_loops(int k) {
    const double max_d = (o_.loop_max_window - o_.loop_window_xy) / std::max(1e-9, o_.loop_window_per_m);
    const auto dist = graph_distance(k, max_d);
    struct Candidate {
      int submap;
      double window, angular_window, priority;
      bool hypothesis = false;
      CPose2D guess;  // keyframe k in the submap's frame
    };
    std::vector<Candidate> cand;
    // A closure waiting for confirmation predicts where keyframe k sits in the
    // old map (through the sequential motion since): the old submaps there
    // are searched first, in a small window. Closures are confirmed by the
    // ones that follow, and a small window holds few look-alikes.
    for (const auto& p : candidates_) {
      if (p.active || travel_[k] - travel_[p.to] > o_.loop_confirm_m) continue;
      const CPose2D h = (est_[p.from] + p.z) + (est_[k] - est_[p.to]);
      for (int s = 0; s < static_cast<int>(submaps_.size()); ++s) {
        const Submap& m = submaps_[s];
        if (!old_enough(m, k)) continue;
        const auto c = est_[m.first] + mrpt::math::TPoint2D(m.centre.x, m.centre.y);
        const double gap = std::hypot(c.x - h.x(), c.y - h.y());
        if (gap > o_.loop_overlap_radius) continue;
        const bool dup = std::any_of(cand.begin(), cand.end(), [&](const Candidate& x) { return x.submap == s; });
        if (dup) continue;
        Candidate x;
        x.submap = s, x.hypothesis = true, x.guess = h - est_[m.first];
        x.window = o_.loop_window_xy + 0.01 * (travel_[k] - travel_[p.to]);
        x.angular_window = o_.loop_angular_window;
        x.priority = -1.0 + gap / (o_.loop_overlap_radius + 1);
        cand.push_back(x);
      }
    }
    for (int s = 0; s < static_cast<int>(submaps_.size()); ++s) {
      const Submap& m = submaps_[s];
      if (!old_enough(m, k)) continue;
      if (travel_[k] - tried_travel_[s] < o_.loop_retry_m) continue;
      if (std::any_of(cand.begin(), cand.end(), [&](const Candidate& x) { return x.submap == s; })) continue;
      double d = std::numeric_limits<double>::infinity();
      for (int j = m.first; j <= m.last; ++j) d = std::min(d, dist[j]);
      const double D = std::min(d, max_d);
      const double w = std::min(o_.loop_max_window, o_.loop_window_xy + o_.loop_window_per_m * D);
      const double aw = std::min(o_.loop_max_angular_window, o_.loop_angular_window + o_.loop_angular_window_per_m * D);
      const auto c = est_[m.first] + mrpt::math::TPoint2D(m.centre.x, m.centre.y);
      const double gap = std::hypot(c.x - est_[k].x(), c.y - est_[k].y());
      if (gap > w + o_.loop_overlap_radius) continue;
      Candidate x;
      x.submap = s, x.window = w, x.angular_window = aw, x.priority = attempts_[s] + gap / (w + o_.loop_overlap_radius);
      x.guess = est_[k] - est_[m.first];
      cand.push_back(x);
    }
    if (!debug_gt_.empty() && k % 40 == 0) {
      // Which old submaps truly overlap this keyframe, and were they candidates?
      std::vector<std::pair<double, int>> truthfit;
      for (int s = 0; s < static_cast<int>(submaps_.size()); ++s) {
        const Submap& m = submaps_[s];
        if (!old_enough(m, k)) continue;
        const CPose2D truth = debug_gt_[kf_[k].scan] - debug_gt_[kf_[m.first].scan];
        if (truth.norm() > 30) continue;
        const auto tbox = reach(kf_[k].match_points, truth, 0.5);
        const LikelihoodGrid tfine(m.points, o_.grid_resolution, o_.loop_fine_sigma, tbox.data());
        truthfit.emplace_back(refine_match(tfine, kf_[k].match_points, truth).score, s);
      }
      std::sort(truthfit.rbegin(), truthfit.rend());
      std::fprintf(stderr, "OVERLAP k %d (gt %.1f %.1f) candidates %zu:", k, debug_gt_[kf_[k].scan].x(), debug_gt_[kf_[k].scan].y(), cand.size());
      for (std::size_t i = 0; i < std::min<std::size_t>(4, truthfit.size()); ++i) {
        int rank = -1;
        std::vector<Candidate> sorted = cand;
        std::stable_sort(sorted.begin(), sorted.end(), [](const Candidate& a, const Candidate& b) { return a.priority < b.priority; });
        for (std::size_t j = 0; j < sorted.size(); ++j) if (sorted[j].submap == truthfit[i].second) rank = static_cast<int>(j);
        std::fprintf(stderr, " s%d score %.2f rank %d;", truthfit[i].second, truthfit[i].first, rank);
      }
      std::fprintf(stderr, "\n");
    }
    std::stable_sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) { return a.priority < b.priority; });
    // The budget is per metre travelled: a log with a scan every metre gets
    // as many searches per metre as one with a keyframe every 0.15 m.
    const double since = std::clamp((travel_[k] - budget_travel_) / o_.loop_every_m, 1.0, 3.0);
    budget_travel_ = travel_[k];
    const int budget = std::max(1, static_cast<int>(std::lround(o_.loop_max_candidates * since)));
    if (static_cast<int>(cand.size()) > budget) cand.resize(budget);
    if (cand.empty()) return false;
    std::vector<int> ids;
    for (const auto& c : cand) {
      ids.push_back(c.submap);
      if (!c.hypothesis) tried_travel_[c.submap] = travel_[k], ++attempts_[c.submap];
    }
    ensure_pyramids(ids);
    std::vector<MatchResult> res(cand.size());
    std::vector<int> ambiguous(cand.size(), 0);
    parallel_for(cand.size(), o_.threads, [&](std::size_t i) {
      const Submap& m = submaps_[cand[i].submap];
      SearchOptions so;
      so.linear_window = cand[i].window;
      so.angular_window = cand[i].angular_window;
      so.angular_step = o_.loop_angular_step;
      const CPose2D guess = cand[i].guess;
      // The best few distinct coarse matches, each fitted on the fine grid:
      // in a ward of look-alike rooms the coarse winner is often the wrong room.
      const auto top = correlative_search_top(*m.pyramid, kf_[k].match_points, guess, so, o_.loop_match_candidates,
                                              o_.loop_match_separation);
      std::vector<MatchResult> fits;
      for (const auto& coarse : top) {
        if (coarse.score < o_.loop_min_coarse_score) continue;
        const auto box = reach(kf_[k].match_points, coarse.pose, 0.5);
        const LikelihoodGrid fine(m.points, o_.grid_resolution, o_.loop_fine_sigma, box.data());
        MatchResult f = refine_match(fine, kf_[k].match_points, coarse.pose);
        if ((f.pose - coarse.pose).norm() > 2 * o_.loop_grid_resolution) continue;
        fits.push_back(f);
      }
      if (fits.empty()) return;
      // Rank by the fit weighted by how far it moves the estimate (small
      // drift is likelier than large); a second place that fits nearly as
      // well makes the match ambiguous.
      const double sigma = std::max(o_.loop_window_xy, cand[i].window / 2);
      auto weight = [&](const MatchResult& f) {
        const double d = (f.pose - guess).norm();
        return f.score * std::exp(-d * d / (2 * sigma * sigma));
      };
      std::size_t b = 0;
      for (std::size_t j = 1; j < fits.size(); ++j)
        if (weight(fits[j]) > weight(fits[b])) b = j;
      res[i] = fits[b];
      for (std::size_t j = 0; j < fits.size(); ++j)
        if (j != b && (fits[j].pose - fits[b].pose).norm() > o_.loop_match_separation / 2 &&
            fits[j].score >= fits[b].score - o_.loop_ambiguity_margin)
          ambiguous[i] = 1;
    });
    st_.loop_closures_tested += cand.size();
    if (debug_gt_.size()) {
      for (std::size_t i = 0; i < cand.size(); ++i) {
        const Submap& m = submaps_[cand[i].submap];
        const CPose2D truth = debug_gt_[kf_[k].scan] - debug_gt_[kf_[m.first].scan];
        const CPose2D guess = cand[i].guess;
        const CPose2D err = (-truth) + res[i].pose, gerr = (-truth) + guess;
        const auto tbox = reach(kf_[k].match_points, truth, 0.5);
        const LikelihoodGrid tfine(m.points, o_.grid_resolution, o_.loop_fine_sigma, tbox.data());
        const MatchResult tf = refine_match(tfine, kf_[k].match_points, truth);
        std::fprintf(stderr, "TRUTHFIT k %d s %d score %.3f moved %.3f\n", k, cand[i].submap, tf.score, (tf.pose - truth).norm());
        std::fprintf(stderr, "LOOP%s k %d s %d w %.1f aw %.2f guess_err %.2f %.3f score %.3f eig %.2f err %.2f %.3f amb %d\n", cand[i].hypothesis ? "H" : "", k,
                     cand[i].submap, cand[i].window, cand[i].angular_window, gerr.norm(), gerr.phi(), res[i].score,
                     res[i].eigen_ratio, err.norm(), err.phi(), ambiguous[i]);
      }
    }
    bool added = false;
    for (std::size_t i = 0; i < cand.size(); ++i) {
      // A wide window holds many look-alike places: the wider, the better the fit must be.
      const double wide = std::clamp((cand[i].window - 1.0) / 4.0, 0.0, 1.0);
      const double min_score = o_.loop_min_score + wide * (o_.loop_min_score_wide - o_.loop_min_score);
      if (res[i].score < min_score || res[i].eigen_ratio < o_.loop_min_eigen_ratio || ambiguous[i]) continue;
      // A closure found in a wide window must not contradict the old map's free
      // space at all; one confirming a pending closure in a small window (few
      // look-alikes in it) may, a little (people, doors, noise).
      const double max_conflict = wide > 0 ? o_.loop_max_conflict : o_.loop_max_conflict_confirming;
      if (max_conflict < 1 && conflict(cand[i].submap, k, res[i].pose) > max_conflict) {
        ++st_.loop_closures_conflicting;
        continue;
      }
      Edge e;
      e.from = submaps_[cand[i].submap].first, e.to = k, e.z = res[i].pose;
      e.sigma_xy = o_.loop_sigma_xy, e.sigma_phi = o_.loop_sigma_phi, e.loop = true;
      added = confirm(e) || added;
    }
    return added;
  }

  /// Free-space conflict of a closure: the submap's scans and the query's
  /// recent scans, placed by the closure, in one evidence grid; the share of
  /// beams that end where the other side's rays see free space, beyond what
  /// each side contradicts itself. A look-alike room puts a shut door where
  /// the true one was open, furniture where the other side looked through.
  double conflict(int submap, int k, const CPose2D& z) const {
    const Submap& m = submaps_[submap];
    std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> a, b;
    std::vector<CPose2D> pa, pb;
    for (int j = m.first; j <= m.last; ++j) a.push_back((*scans_)[kf_[j].scan]), pa.push_back(est_[j]);
    const CPose2D at_k = est_[m.first] + z;  // where the closure puts keyframe k, world frame of the submap's estimate
    for (int j = local_map_start(k); j <= k; ++j)
      b.push_back((*scans_)[kf_[j].scan]), pb.push_back(at_k + (est_[j] - est_[k]));
    ConsistencyOptions co;
    co.resolution = 0.05;
    co.max_range = o_.max_range;
    const double fa = score_consistency(a, pa, co).free_share, fb = score_consistency(b, pb, co).free_share;
    auto all = a;
    all.insert(all.end(), b.begin(), b.end());
    auto pall = pa;
    pall.insert(pall.end(), pb.begin(), pb.end());
    const double f = score_consistency(all, pall, co).free_share;
    if (!debug_gt_.empty()) {
      const CPose2D truth = debug_gt_[kf_[k].scan] - debug_gt_[kf_[m.first].scan];
      std::fprintf(stderr, "CONFLICT k %d s %d union %.4f a %.4f b %.4f err %.2f\n", k, submap, f, fa, fb, ((-truth) + z).norm());
    }
    return f - std::max(fa, fb);
  }

  /// A closure joins the graph once another one, from a different recent
  /// keyframe, predicts the same pose for it (through the sequential motion in
  /// between): one good-looking match alone is too often a look-alike place.
  bool confirm(const Edge& c) {
    const auto too_old = [&](const Edge& p) { return travel_[c.to] - travel_[p.to] > o_.loop_confirm_m; };
    candidates_.erase(std::remove_if(candidates_.begin(), candidates_.end(), too_old), candidates_.end());
    const CPose2D via_c = est_[c.from] + c.z;
    bool accepted = false;
    for (auto& p : candidates_) {
      if (p.to == c.to) continue;
      const CPose2D via_p = est_[p.from] + p.z + ((-est_[p.to]) + est_[c.to]);
      const CPose2D d = (-via_p) + via_c;
      if (d.norm() > o_.loop_confirm_xy || std::abs(d.phi()) > o_.loop_confirm_phi) continue;
      if (!p.active) {  // `active` marks candidates already in the graph
        p.active = true;
        edges_.push_back(p);
        debug_accept(p);
        ++st_.loop_closures_accepted;
      }
      accepted = true;
    }
    Edge e = c;
    e.active = accepted;
    if (accepted) {
      edges_.push_back(e);
      debug_accept(e);
      ++st_.loop_closures_accepted;
    }
    candidates_.push_back(e);
    return accepted;
  }

  /// Builds the missing grid pyramids of these submaps; keeps the most
  /// recently used ones only (memory), which changes speed, not results.
  void ensure_pyramids(const std::vector<int>& ids) {
    std::vector<int> missing;
    for (int id : ids) {
      cache_.erase(std::remove(cache_.begin(), cache_.end(), id), cache_.end());
      cache_.push_back(id);
      if (!submaps_[id].pyramid) missing.push_back(id);
    }
    parallel_for(missing.size(), o_.threads, [&](std::size_t i) {
      Submap& m = submaps_[missing[i]];
      m.pyramid = std::make_shared<const std::vector<LikelihoodGrid>>(
          build_pyramid(LikelihoodGrid(m.points, o_.loop_grid_resolution, o_.loop_grid_sigma), o_.loop_branch_depth));
    });
    while (static_cast<int>(cache_.size()) > std::max(o_.loop_cached_submaps, static_cast<int>(ids.size()))) {
      submaps_[cache_.front()].pyramid.reset();
      cache_.pop_front();
    }
  }

  static CPose2D residual(const Edge& e, const std::vector<CPose2D>& est) {
    return (-e.z) + ((-est[e.from]) + est[e.to]);
  }

  void solve(int iterations) {
    mrpt::graphs::CNetworkOfPoses2DInf g;
    for (std::size_t i = 0; i < est_.size(); ++i) g.nodes[i] = est_[i];
    g.root = 0;
    for (const auto& e : edges_) {
      if (!e.active) continue;
      mrpt::math::CMatrixDouble33 inf;
      inf.setZero();
      inf(0, 0) = inf(1, 1) = 1.0 / (e.sigma_xy * e.sigma_xy);
      inf(2, 2) = 1.0 / (e.sigma_phi * e.sigma_phi);
      g.insertEdge(e.from, e.to, mrpt::poses::CPosePDFGaussianInf(e.z, inf));
    }
    mrpt::graphslam::TResultInfoSpaLevMarq info;
    mrpt::containers::yaml params = mrpt::containers::yaml::Map();
    params["max_iterations"] = static_cast<uint64_t>(iterations);
    mrpt::graphslam::optimize_graph_spa_levmarq(g, info, nullptr, params);
    for (std::size_t i = 0; i < est_.size(); ++i) est_[i] = g.nodes.at(i);
    ++st_.optimizations;
  }

  /// Optimises, then drops the worst closures the result disagrees with and
  /// optimises again, until every active closure is consistent or after
  /// max_rounds (while mapping, later optimisations finish the job).
  void optimize(int iterations, int max_rounds) {
    solve(iterations);
    for (int round = 0; round < max_rounds; ++round) {
      // Drop the worst closure and, in the same round, every other one at
      // least half as inconsistent: a large graph can hold hundreds of bad
      // closures, and one solve per closure dominated the run time.
      double worst = 1.0;
      std::vector<std::pair<double, Edge*>> violators;
      for (auto& e : edges_) {
        if (!e.loop || !e.active) continue;
        const CPose2D r = residual(e, est_);
        const double q = std::max(r.norm() / o_.outlier_xy, std::abs(r.phi()) / o_.outlier_phi);
        if (q > 1.0) violators.emplace_back(q, &e);
        worst = std::max(worst, q);
      }
      if (violators.empty()) break;
      for (auto& [q, e] : violators) {
        if (q < 0.5 * worst) continue;
        e->active = false;
        ++st_.loop_closures_rejected;
      }
      solve(iterations);
    }
    for (auto& e : edges_)
      if (e.loop && e.active) e.verified = true;
  }

  std::vector<CPose2D> all_poses(const std::vector<CPose2D>& poses,
                                 const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans) const {
    std::vector<CPose2D> out(poses.size());
    std::vector<int> owner(poses.size(), 0);  // keyframe each scan follows
    for (std::size_t i = 0, k = 0; i < poses.size(); ++i) {
      while (k + 1 < kf_.size() && kf_[k + 1].scan <= i) ++k;
      owner[i] = static_cast<int>(k);
      out[i] = est_[k] + predicted_motion(kf_[k].scan, i);
    }
    if (!o_.refine_non_keyframes) return out;
    // Each non-keyframe scan is matched, with a small window, against the map
    // of the keyframes around its owner: recovers what odometry gets wrong in between.
    const int half = std::max(1, o_.local_map_keyframes / 2);
    const int nk = static_cast<int>(kf_.size());
    std::vector<std::vector<std::size_t>> members(kf_.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (scans[i] && kf_[owner[i]].scan != i) members[owner[i]].push_back(i);
    parallel_for(kf_.size(), o_.threads, [&](std::size_t k) {
      if (members[k].empty()) return;
      const int ki = static_cast<int>(k);
      std::vector<Point2> pts;
      for (int j = std::max(0, ki - half); j <= std::min(nk - 1, ki + half); ++j)
        append_transformed(kf_[j].map_points, est_[j], pts);
      const std::vector<LikelihoodGrid> grid{LikelihoodGrid(pts, o_.grid_resolution, o_.grid_sigma)};
      SearchOptions so;
      so.linear_window = 2 * o_.grid_resolution, so.angular_window = 3 * o_.local_angular_step;
      so.angular_step = o_.local_angular_step;
      for (std::size_t i : members[k]) {
        const auto match = voxel_filter(scan_points(*scans[i], o_, o_.match_range_margin), o_.match_voxel);
        if (match.size() < 10) continue;
        // Odometry can be wrong for single scans (stamps out of order): the
        // scan is also tried where the next keyframe, and the interpolation
        // between the two keyframes, put it; the best fit wins.
        bool odo_a = false, odo_b = false;
        std::vector<std::pair<CPose2D, bool>> guesses{{est_[ki] + predicted_motion(kf_[ki].scan, i, &odo_a), odo_a}};
        if (ki + 1 < nk) {
          guesses.emplace_back(est_[ki + 1] + predicted_motion(kf_[ki + 1].scan, i, &odo_b), odo_b);
          const double a = double(i - kf_[ki].scan) / double(kf_[ki + 1].scan - kf_[ki].scan);
          const CPose2D d = est_[ki + 1] - est_[ki];
          guesses.emplace_back(est_[ki] + CPose2D(a * d.x(), a * d.y(), a * d.phi()), false);
        }
        double best = -1;
        for (const auto& [guess, from_odometry] : guesses) {
          const MatchResult coarse = correlative_search(grid, match, guess, so);
          const MatchPrior prior = local_prior(guess, from_odometry);
          const MatchResult fine = refine_match(grid[0], match, coarse.pose, &prior);
          if (fine.score >= o_.local_min_score && (fine.pose - coarse.pose).norm() < 2 * o_.grid_resolution &&
              fine.score > best)
            out[i] = fine.pose, best = fine.score;
        }
      }
    });
    return out;
  }

  const RefineOptions& o_;
  RefineStats& st_;
  const std::vector<CPose2D>* poses_ = nullptr;     // initial estimate, one per scan
  const std::vector<CPose2D>* odometry_ = nullptr;  // one per scan, or empty
  const std::vector<double>* stamps_ = nullptr;     // s, one per scan, or empty
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>* scans_ = nullptr;
  double median_gap_ = 0;                           // between consecutive stamps
  std::vector<Keyframe> kf_;
  std::vector<CPose2D> est_;
  std::vector<double> travel_;  // path length up to each keyframe, m
  std::vector<Edge> edges_;
  std::vector<Submap> submaps_;
  std::vector<Edge> candidates_;  // recent closures that passed the match checks
  std::deque<int> cache_;  // submaps holding a pyramid, least recently used first
  std::deque<int> open_;       // first keyframes of submaps still growing
  double last_query_travel_ = -1e300;
  int last_query_ = -1000000;
  std::vector<double> tried_travel_;  // per submap: path length at its last search
  double budget_travel_ = 0;          // path length at the last loop search
 public:
  std::vector<CPose2D> debug_gt_;
  void debug_accept(const Edge& e) const {
    if (debug_gt_.empty()) return;
    const CPose2D truth = debug_gt_[kf_[e.to].scan] - debug_gt_[kf_[e.from].scan];
    const CPose2D err = (-truth) + e.z;
    std::fprintf(stderr, "ACCEPT %d -> %d err %.3f %.4f\n", e.from, e.to, err.norm(), err.phi());
  }
 private:
  std::vector<int> attempts_;  // per submap: searches so far
};

}  // namespace

std::vector<CPose2D> refine_trajectory(const std::vector<CPose2D>& poses,
                                       const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr>& scans,
                                       const RefineOptions& options, RefineStats* stats,
                                       const std::vector<CPose2D>& odometry, const std::vector<double>& stamps) {
  if (poses.size() != scans.size())
    throw std::invalid_argument("refine_trajectory: " + std::to_string(poses.size()) + " poses but " +
                                std::to_string(scans.size()) + " scans");
  if (!odometry.empty() && odometry.size() != poses.size())
    throw std::invalid_argument("refine_trajectory: " + std::to_string(poses.size()) + " poses but " +
                                std::to_string(odometry.size()) + " odometry poses");
  if (!stamps.empty() && stamps.size() != poses.size())
    throw std::invalid_argument("refine_trajectory: " + std::to_string(poses.size()) + " poses but " +
                                std::to_string(stamps.size()) + " stamps");
  const auto t0 = std::chrono::steady_clock::now();
  RefineStats st;
  st.scans = poses.size();
  Refiner r(options, st);
  if (const char* gt = std::getenv("SLAM_DEBUG_GT")) {
    FILE* f = std::fopen(gt, "r");
    char line[512];
    while (f && std::fgets(line, sizeof line, f)) {
      if (line[0] == '#') continue;
      double t, x, y, z, qx, qy, qz, qw;
      if (std::sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &t, &x, &y, &z, &qx, &qy, &qz, &qw) == 8)
        r.debug_gt_.emplace_back(x, y, 2 * std::atan2(qz, qw));
    }
    if (f) std::fclose(f);
  }
  auto out = r.run(poses, scans, odometry, stamps);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return out;
}

}  // namespace slam::pose_graph
