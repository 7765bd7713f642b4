#include "slam/pose_graph/refine.hpp"

#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>
#include <mrpt/math/wrap2pi.h>
#include <mrpt/poses/CPose3D.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <stdexcept>
#include <thread>
#include <unordered_set>

#include "likelihood_grid.hpp"
#include "scan_matcher.hpp"

namespace slam::pose_graph {
namespace {

using mrpt::poses::CPose2D;

/// Valid beams as points in the robot frame (laser mount applied).
std::vector<Point2> scan_points(const mrpt::obs::CObservation2DRangeScan& scan, const RefineOptions& o) {
  std::vector<Point2> out;
  const CPose2D mount(scan.sensorPose.x(), scan.sensorPose.y(), scan.sensorPose.yaw());
  const double max_r = std::min(o.max_range, static_cast<double>(scan.maxRange) - 1e-3);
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
    poses_ = &poses, odometry_ = &odometry, stamps_ = &stamps;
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
        if (k % std::max(1, o_.loop_every) == 0 && search_loops(k)) pending = true;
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
      f.map_points = voxel_filter(pts, o_.grid_resolution);
      f.match_points = voxel_filter(pts, o_.match_voxel);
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
    for (int j = std::max(0, k - o_.local_map_keyframes); j < k; ++j) append_transformed(kf_[j].map_points, est_[j], pts);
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
      const MatchResult fine = refine_match(pyramid[0], kf_[k].match_points, coarse.pose, &prior);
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

  void maybe_add_submap(int k) {
    const int size = std::max(2, o_.submap_keyframes), stride = std::max(1, size / 2);
    const int first = k + 1 - size;
    if (first < 0 || first % stride != 0) return;
    Submap s;
    s.first = first, s.last = k;
    const CPose2D inv = -est_[first];
    for (int j = first; j <= k; ++j) {
      const CPose2D p = inv + est_[j];
      append_transformed(kf_[j].map_points, p, s.points);
      s.centre.x += p.x() / (k - first + 1), s.centre.y += p.y() / (k - first + 1);
    }
    submaps_.push_back(std::move(s));
    st_.submaps = submaps_.size();
  }

  /// Tries the nearest old submaps for keyframe k; adds accepted closures.
  bool search_loops(int k) {
    std::vector<std::pair<double, int>> near;
    for (int s = 0; s < static_cast<int>(submaps_.size()); ++s) {
      const Submap& m = submaps_[s];
      if (m.last > k - o_.loop_min_gap) continue;
      const auto c = est_[m.first] + mrpt::math::TPoint2D(m.centre.x, m.centre.y);
      const double d = std::hypot(c.x - est_[k].x(), c.y - est_[k].y());
      if (d < o_.loop_search_radius) near.emplace_back(d, s);
    }
    std::sort(near.begin(), near.end());
    if (static_cast<int>(near.size()) > o_.loop_max_candidates) near.resize(std::max(0, o_.loop_max_candidates));
    if (near.empty()) return false;
    std::vector<int> ids;
    for (const auto& n : near) ids.push_back(n.second);
    ensure_pyramids(ids);
    std::vector<MatchResult> res(near.size());
    parallel_for(near.size(), o_.threads, [&](std::size_t i) {
      const Submap& m = submaps_[near[i].second];
      SearchOptions so;
      // The estimate cannot have drifted more than the path since the anchor allows.
      so.linear_window = std::min(o_.loop_linear_window,
                                  o_.loop_gate_xy + o_.loop_gate_per_m * (travel_[k] - travel_[m.first]));
      so.angular_window = o_.loop_angular_window;
      so.angular_step = o_.loop_angular_step;
      const CPose2D guess = est_[k] - est_[m.first];
      const MatchResult coarse = correlative_search(*m.pyramid, kf_[k].match_points, guess, so);
      res[i] = refine_match((*m.pyramid)[0], kf_[k].match_points, coarse.pose);
      if ((res[i].pose - coarse.pose).norm() > 2 * o_.grid_resolution) res[i].score = 0;
    });
    st_.loop_closures_tested += near.size();
    bool added = false;
    for (std::size_t i = 0; i < near.size(); ++i) {
      if (res[i].score < o_.loop_min_score || res[i].eigen_ratio < o_.loop_min_eigen_ratio) continue;
      Edge e;
      e.from = submaps_[near[i].second].first, e.to = k, e.z = res[i].pose;
      e.sigma_xy = o_.loop_sigma_xy, e.sigma_phi = o_.loop_sigma_phi, e.loop = true;
      added = confirm(e) || added;
    }
    return added;
  }

  /// A closure joins the graph once another one, from a different recent
  /// keyframe, predicts the same pose for it (through the sequential motion in
  /// between): one good-looking match alone is too often a look-alike place.
  bool confirm(const Edge& c) {
    const auto too_old = [&](const Edge& p) { return c.to - p.to > o_.loop_confirm_keyframes; };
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
        ++st_.loop_closures_accepted;
      }
      accepted = true;
    }
    Edge e = c;
    e.active = accepted;
    if (accepted) {
      edges_.push_back(e);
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
          build_pyramid(LikelihoodGrid(m.points, o_.grid_resolution, o_.grid_sigma), o_.loop_branch_depth));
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
        const auto match = voxel_filter(scan_points(*scans[i], o_), o_.match_voxel);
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
  double median_gap_ = 0;                           // between consecutive stamps
  std::vector<Keyframe> kf_;
  std::vector<CPose2D> est_;
  std::vector<double> travel_;  // path length up to each keyframe, m
  std::vector<Edge> edges_;
  std::vector<Submap> submaps_;
  std::vector<Edge> candidates_;  // recent closures that passed the match checks
  std::deque<int> cache_;  // submaps holding a pyramid, least recently used first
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
  auto out = r.run(poses, scans, odometry, stamps);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return out;
}

}  // namespace slam::pose_graph
