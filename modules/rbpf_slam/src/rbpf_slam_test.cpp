#include "slam/rbpf_slam/rbpf_slam.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <random>

#include "slam/parallel/parallel.hpp"
#include "synthetic_world.hpp"

namespace slam::rbpf_slam {
namespace {

using mrpt::poses::CPose2D;

struct Run {
  std::vector<CPose2D> truth, odometry, estimate;
  FilterStats stats;
};

// Feeds a path through the filter with odometry = corrupt(truth).
template <typename Corrupt>
Run run_filter(const RbpfOptions& o, const odometry::MotionNoise& noise, const std::vector<CPose2D>& truth,
               Corrupt corrupt) {
  const auto world = test::synthetic_room();
  RbpfSlam slam(o, noise);
  Run r;
  r.truth = truth;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    r.odometry.push_back(corrupt(k, truth[k], r.odometry));
    slam.process({0.1 * static_cast<double>(k), r.odometry.back(), test::synthetic_scan(world, truth[k])});
  }
  for (const auto& p : slam.best_trajectory()) r.estimate.push_back(p.pose);
  r.stats = slam.stats();
  return r;
}

double rmse(const std::vector<CPose2D>& a, const std::vector<CPose2D>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += std::pow(a[i].x() - b[i].x(), 2) + std::pow(a[i].y() - b[i].y(), 2);
  return std::sqrt(s / static_cast<double>(a.size()));
}

RbpfOptions small_options() {
  RbpfOptions o;
  o.particles = 10;
  return o;
}

// Odometry with per-step noise and a heading bias: dead reckoning drifts by decimetres over the loop.
auto drifting_odometry(unsigned seed) {
  return [rng = std::mt19937_64(seed), prev_truth = CPose2D()](std::size_t k, const CPose2D& truth,
                                                               const std::vector<CPose2D>& odo) mutable {
    if (k == 0) {
      prev_truth = truth;
      return truth;
    }
    const CPose2D step = truth - prev_truth;
    prev_truth = truth;
    std::normal_distribution<double> n(0.0, 1.0);
    const double d = std::hypot(step.x(), step.y());
    const CPose2D noisy(step.x() * 1.02 + 0.01 * d * n(rng), step.y() + 0.01 * d * n(rng),
                        step.phi() * 1.01 + 0.02 * d + 0.005 * d * n(rng));
    return odo.back() + noisy;
  };
}

TEST(RbpfSlam, RecoversAKnownOdometryOffset) {
  // A straight leg; from scan 40 on, odometry carries a jump of (6 cm, -4 cm, 0.03 rad).
  // Over seeds 1..10 the end error is 2-4.6 cm (the filter takes back about half
  // of the 7.2 cm jump in the remaining 80 scans), so several seeds are checked
  // rather than one lucky one.
  auto truth = test::loop_path();
  truth.resize(120);
  const CPose2D offset(0.06, -0.04, 0.03);
  odometry::MotionNoise noise;
  noise.xy_per_m = noise.theta_per_m = 0.3;  // a noise model that admits such a slip
  double sum = 0;
  const int seeds = 4;
  for (int seed = 1; seed <= seeds; ++seed) {
    RbpfOptions o = small_options();
    o.seed = static_cast<unsigned long long>(seed);
    const auto r = run_filter(o, noise, truth, [&](std::size_t k, const CPose2D& t, const auto&) {
      return k >= 40 ? t + offset : t;
    });
    const CPose2D end_error = r.estimate.back() - r.truth.back();
    const CPose2D odo_error = r.odometry.back() - r.truth.back();
    const double odo = std::hypot(odo_error.x(), odo_error.y()), e = std::hypot(end_error.x(), end_error.y());
    EXPECT_GT(odo, 0.07);
    EXPECT_LT(e, 0.7 * odo) << "seed " << seed << " " << end_error;
    EXPECT_LT(std::abs(end_error.phi()), 0.01) << "seed " << seed << " " << end_error;
    sum += e / odo;
  }
  EXPECT_LT(sum / seeds, 0.6);
}

TEST(RbpfSlam, SampledProposalOnHitMeansTakesBackAnOdometryJump) {
  // The jump of RecoversAKnownOdometryOffset, where the Laplace proposal on blurred cells ends
  // 2-4.6 cm off: matched on the scan alone against the cells' mean hit points, the filter
  // takes back most of the 7.2 cm.
  auto truth = test::loop_path();
  truth.resize(120);
  const CPose2D offset(0.06, -0.04, 0.03);
  odometry::MotionNoise noise;
  noise.xy_per_m = noise.theta_per_m = 0.3;
  double sum = 0;
  const int seeds = 3;
  for (int seed = 1; seed <= seeds; ++seed) {
    RbpfOptions o = small_options();
    o.seed = static_cast<unsigned long long>(seed);
    o.proposal = "sampled";
    o.map.hit_means = true;
    const auto r = run_filter(o, noise, truth, [&](std::size_t k, const CPose2D& t, const auto&) {
      return k >= 40 ? t + offset : t;
    });
    const CPose2D end_error = r.estimate.back() - r.truth.back();
    const double e = std::hypot(end_error.x(), end_error.y());
    EXPECT_LT(e, 0.04) << "seed " << seed << " " << end_error;
    EXPECT_LT(std::abs(end_error.phi()), 0.012) << "seed " << seed << " " << end_error;
    EXPECT_EQ(r.stats.failed_matches, 0u);
    sum += e;
  }
  EXPECT_LT(sum / seeds, 0.025);
}

TEST(RbpfSlam, SampledProposalSmallLoopBeatsDeadReckoningTenfold) {
  auto truth = test::loop_path();
  RbpfOptions o = small_options();
  o.particles = 20;
  o.proposal = "sampled";
  o.temperature = 100;
  const auto r = run_filter(o, odometry::MotionNoise{}, truth, drifting_odometry(7));
  const double dr = rmse(r.odometry, r.truth), slam = rmse(r.estimate, r.truth);
  EXPECT_GT(dr, 0.2);
  EXPECT_LT(slam * 10, dr) << "slam " << slam << " m, dead reckoning " << dr << " m";
  EXPECT_LT(slam, 0.05);
}

TEST(RbpfSlam, HitMeansSmallLoopBeatsDeadReckoningTenfold) {
  // The Laplace proposal on the cells' mean hit points, weights at temperature 30 (the best Intel
  // figure of issue #11's runs; off by default): dead reckoning drifts 1 m RMS here.
  auto truth = test::loop_path();
  RbpfOptions o = small_options();
  o.particles = 20;
  o.map.hit_means = true;
  o.temperature = 30;
  const auto r = run_filter(o, odometry::MotionNoise{}, truth, drifting_odometry(7));

  const double dr = rmse(r.odometry, r.truth), slam = rmse(r.estimate, r.truth);
  EXPECT_GT(dr, 0.2);
  EXPECT_LT(slam * 10, dr) << "slam " << slam << " m, dead reckoning " << dr << " m";
  // 8 cm here against 3.6 cm on blurred cells: in this small synthetic room the mean hit points
  // help less than on real logs, which is why the simulator's configs keep blurred cells.
  EXPECT_LT(slam, 0.1);
}

TEST(RbpfSlam, DistinctAncestorsCountTheSurvivingHistories) {
  auto truth = test::loop_path();
  truth.resize(100);
  const auto world = test::synthetic_room();
  for (double threshold : {0.0, 2.0}) {  // never / at every update
    RbpfOptions o = small_options();
    o.resample_threshold = threshold;
    RbpfSlam slam(o, odometry::MotionNoise{});
    for (std::size_t k = 0; k < truth.size(); ++k)
      slam.process({0.1 * k, truth[k], test::synthetic_scan(world, truth[k])});
    ASSERT_GT(slam.stats().updates, 20u);
    const auto a = slam.distinct_ancestors({1, 10, 100000});
    EXPECT_EQ(a[2], 1u) << "beyond the first update all share the root";
    if (threshold == 0.0) {
      EXPECT_EQ(a[0], 10u);
      EXPECT_EQ(a[1], 10u);
      EXPECT_TRUE(slam.stats().resample_scans.empty());
    } else {
      EXPECT_LT(a[1], 10u) << "resampling at every update merges histories";
      EXPECT_LE(a[1], a[0]);
    }
  }
}

TEST(RbpfSlam, SmallLoopBeatsDeadReckoningTenfold) {
  auto truth = test::loop_path();
  RbpfOptions o = small_options();
  o.particles = 20;
  const auto r = run_filter(o, odometry::MotionNoise{}, truth, drifting_odometry(7));
  const double dr = rmse(r.odometry, r.truth), slam = rmse(r.estimate, r.truth);
  if (std::getenv("RBPF_DEBUG"))
    for (std::size_t i = 0; i < r.truth.size(); i += 20) std::cerr << i << " " << (r.estimate[i] - r.truth[i]) << " odo " << (r.odometry[i] - r.truth[i]) << "\n";
  EXPECT_GT(dr, 0.2);
  EXPECT_LT(slam * 10, dr) << "slam " << slam << " m, dead reckoning " << dr << " m";
  EXPECT_LT(slam, 0.05);
  EXPECT_EQ(r.stats.ess.size() + 1, r.stats.updates);
}

TEST(RbpfSlam, SameSeedSameTrajectoryAnyThreadCount) {
  auto truth = test::loop_path();
  truth.resize(200);
  std::vector<std::vector<CPose2D>> runs;
  for (int threads : {1, 2, 4, 2}) {
    RbpfOptions o = small_options();
    o.resample_threshold = 0.9;  // exercise resampling too
    parallel::Arena(threads).run(
        [&] { runs.push_back(run_filter(o, odometry::MotionNoise{}, truth, drifting_odometry(3)).estimate); });
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[k][i].x(), runs[0][i].x());  // bit-identical, not just close
      EXPECT_EQ(runs[k][i].y(), runs[0][i].y());
      EXPECT_EQ(runs[k][i].phi(), runs[0][i].phi());
    }
  }
  RbpfOptions other = small_options();
  other.seed = 99;
  const auto different = run_filter(other, odometry::MotionNoise{}, truth, drifting_odometry(3)).estimate;
  bool any_difference = false;
  for (std::size_t i = 0; i < different.size(); ++i) any_difference |= different[i].x() != runs[0][i].x();
  EXPECT_TRUE(any_difference);
}

// Feeds the loop path until the filter has made `updates` updates; returns the filter.
std::unique_ptr<RbpfSlam> run_updates(const RbpfOptions& o, std::size_t updates) {
  const auto world = test::synthetic_room();
  const auto truth = test::loop_path();
  auto slam = std::make_unique<RbpfSlam>(o, odometry::MotionNoise{});
  for (std::size_t k = 0; k < truth.size() && slam->stats().updates < updates; ++k)
    slam->process({0.1 * static_cast<double>(k), truth[k], test::synthetic_scan(world, truth[k])});
  return slam;
}

TEST(RbpfSlam, WeightBeamsCountsAScanAsThatManyBeams) {
  // weight_beams = K: an update's log-likelihood weighs K / n (n the end points matched), i.e. as
  // temperature n / K. Update 2 (the first after the start) leaves all weights equal (one map, one
  // pose); update 3's differ, so after it the two filters' weights must agree.
  RbpfOptions a = small_options();
  a.resample_threshold = 0;  // no resampling: the weights never feed back into the proposals
  a.weight_beams = 7;
  const auto two = run_updates(a, 2), three = run_updates(a, 3);
  ASSERT_EQ(three->stats().updates, 3u);
  const double n = static_cast<double>(three->stats().match_points - two->stats().match_points);
  ASSERT_GT(n, 50);
  RbpfOptions b = a;
  b.weight_beams = 0;
  b.temperature = n / a.weight_beams;
  const auto by_temperature = run_updates(b, 3);
  RbpfOptions c = b;
  c.temperature = 10;
  const auto by_default = run_updates(c, 3);
  const auto wa = three->particles(), wb = by_temperature->particles(), wc = by_default->particles();
  double spread = 0, off_default = 0;
  for (std::size_t i = 0; i < wa.size(); ++i) {
    EXPECT_NEAR(wa.m_particles[i].log_w, wb.m_particles[i].log_w, 1e-9 * (1 + std::abs(wb.m_particles[i].log_w)));
    spread = std::max(spread, std::abs(wa.m_particles[i].log_w));
    off_default = std::max(off_default, std::abs(wa.m_particles[i].log_w - wc.m_particles[i].log_w));
  }
  EXPECT_GT(spread, 1e-6);       // the weights do differ
  EXPECT_GT(off_default, 1e-6);  // and the key changed them
}

TEST(RbpfSlam, PriorJitterSpreadsCopiesOfOneParentAlongACorridor) {
  // A 40 m corridor 2 m wide: scans pin y and heading but not x. Without resampling, the
  // particles' spread along x is the proposal's random walk; prior_jitter = 2 widens each
  // step's draw from sigma to about sqrt(1 + 2^2) sigma.
  const std::vector<test::Segment> corridor = {{-5, 0, 40, 0}, {-5, 2, 40, 2}};
  auto spread_x = [&](double jitter) {
    RbpfOptions o = small_options();
    o.particles = 30;
    o.resample_threshold = 0;
    o.prior_jitter = jitter;
    RbpfSlam slam(o, odometry::MotionNoise{});
    for (int k = 0; k <= 300; ++k) {
      const CPose2D pose(0.03 * k, 1.0, 0.0);
      slam.process({0.1 * k, pose, test::synthetic_scan(corridor, pose, 541, 4.71238898, 0.3, 8.0)});
    }
    double m = 0, s = 0;
    const auto poses = slam.particle_poses();
    for (const auto& p : poses) m += p.x() / static_cast<double>(poses.size());
    for (const auto& p : poses) s += (p.x() - m) * (p.x() - m) / static_cast<double>(poses.size());
    return std::sqrt(s);
  };
  const double plain = spread_x(0), jittered = spread_x(2);
  EXPECT_GT(plain, 0);
  EXPECT_GT(jittered, 1.5 * plain) << "plain " << plain << " m, jittered " << jittered << " m";
}

TEST(RbpfSlam, JitterAndBeamWeightsSameSeedSameTrajectoryAnyThreadCount) {
  // The jitter draws come from each particle's own stream, so they too are the same for any thread count.
  auto truth = test::loop_path();
  truth.resize(200);
  std::vector<std::vector<CPose2D>> runs;
  for (int threads : {1, 2, 3}) {
    RbpfOptions o = small_options();
    o.resample_threshold = 0.9;
    o.prior_jitter = 1;
    o.weight_beams = 8;
    parallel::Arena(threads).run(
        [&] { runs.push_back(run_filter(o, odometry::MotionNoise{}, truth, drifting_odometry(3)).estimate); });
  }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    for (std::size_t i = 0; i < runs[0].size(); ++i) {
      EXPECT_EQ(runs[k][i].x(), runs[0][i].x());
      EXPECT_EQ(runs[k][i].y(), runs[0][i].y());
      EXPECT_EQ(runs[k][i].phi(), runs[0][i].phi());
    }
  }
}

TEST(RbpfSlam, UpdatesOnlyAfterEnoughMotionButReportsEveryStamp) {
  auto truth = test::loop_path(0.02);
  truth.resize(101);  // 2 m straight
  RbpfOptions o = small_options();
  o.update_distance = 0.2;
  o.update_angle = 10;
  const auto r = run_filter(o, odometry::MotionNoise{}, truth, [](std::size_t, const CPose2D& t, const auto&) { return t; });
  EXPECT_EQ(r.estimate.size(), truth.size());
  EXPECT_NEAR(static_cast<double>(r.stats.updates), 11.0, 1.0);
}

TEST(RbpfSlam, SingleMapModeRunsAndExposesParticles) {
  auto truth = test::loop_path();
  truth.resize(150);
  RbpfOptions o = small_options();
  o.single_map = true;
  const auto world = test::synthetic_room();
  RbpfSlam slam(o, odometry::MotionNoise{});
  for (std::size_t k = 0; k < truth.size(); ++k) slam.process({0.1 * k, truth[k], test::synthetic_scan(world, truth[k])});
  const auto pdf = slam.particles();
  EXPECT_EQ(pdf.size(), 10u);
  EXPECT_NEAR(pdf.getMeanVal().x(), truth.back().x(), 0.05);
  EXPECT_GT(slam.best_map().allocated_tiles(), 10u);
}

TEST(RbpfSlam, ParticlesShareMostMapTiles) {
  auto truth = test::loop_path();
  truth.resize(80);
  const auto world = test::synthetic_room();
  RbpfSlam slam(small_options(), odometry::MotionNoise{});
  for (std::size_t k = 0; k < truth.size(); ++k) slam.process({0.1 * k, truth[k], test::synthetic_scan(world, truth[k])});
  const std::size_t one = slam.best_map().allocated_tiles() * sizeof(GridMap::Tile);
  const std::size_t all = slam.map_memory_bytes();
  EXPECT_GT(all, one);  // the particles' maps differ somewhat...
  EXPECT_LT(all, 5 * one);  // ...but 10 particles cost far less than 10 maps: copy-on-write tiles
}

TEST(RbpfSlam, StartFromASavedMapContinuesItInItsFrame) {
  const auto world = test::synthetic_room();
  const auto path = test::loop_path();
  const std::size_t half = path.size() / 2;
  // Map the first half with exact odometry: its frame is the world's.
  RbpfSlam first(small_options(), odometry::MotionNoise{});
  for (std::size_t k = 0; k < half; ++k) first.process({0.1 * k, path[k], test::synthetic_scan(world, path[k])});
  const GridMap saved = first.best_map();
  // The second half's odometry starts at zero: a new log in its own frame.
  RbpfSlam second(small_options(), odometry::MotionNoise{});
  second.start_from(saved, path[half]);
  const CPose2D origin = path[half];
  for (std::size_t k = half; k < path.size(); ++k)
    second.process({0.1 * k, (-origin) + path[k], test::synthetic_scan(world, path[k])});
  const auto est = second.best_trajectory();
  ASSERT_EQ(est.size(), path.size() - half);
  double worst = 0;
  for (std::size_t k = 0; k < est.size(); ++k) worst = std::max(worst, est[k].pose.distanceTo(path[half + k]));
  EXPECT_LT(worst, 0.1) << "the new trajectory lies in the saved map's frame";
  // The saved map's cells are still there; the new log only adds to them.
  int cx0, cy0, cx1, cy1;
  ASSERT_TRUE(saved.bounds(cx0, cy0, cx1, cy1));
  std::size_t kept = 0, occupied = 0;
  for (int y = cy0; y < cy1; ++y)
    for (int x = cx0; x < cx1; ++x)
      if (saved.at(x, y) > 100) {
        ++occupied;
        kept += second.best_map().at(x, y) > 100;
      }
  EXPECT_GT(occupied, 100u);
  EXPECT_GT(static_cast<double>(kept), 0.95 * static_cast<double>(occupied));
  EXPECT_THROW(second.start_from(saved, origin), std::logic_error);
  RbpfSlam coarse(small_options(), odometry::MotionNoise{});
  EXPECT_THROW(coarse.start_from(GridMap(0.1), origin), std::invalid_argument);
}

TEST(RbpfSlam, RejectsBadOptionsAndInput) {
  RbpfOptions o;
  o.particles = 0;
  EXPECT_THROW(RbpfSlam(o, odometry::MotionNoise{}), std::invalid_argument);
  o = RbpfOptions{};
  o.resampling = "bogus";
  EXPECT_THROW(RbpfSlam(o, odometry::MotionNoise{}), std::invalid_argument);
  o = RbpfOptions{};
  o.weight_beams = -1;
  EXPECT_THROW(RbpfSlam(o, odometry::MotionNoise{}), std::invalid_argument);
  o = RbpfOptions{};
  o.prior_jitter = -1;
  EXPECT_THROW(RbpfSlam(o, odometry::MotionNoise{}), std::invalid_argument);
  RbpfSlam slam(RbpfOptions{}, odometry::MotionNoise{});
  EXPECT_THROW(slam.process({0, CPose2D(), nullptr}), std::invalid_argument);
  const auto scan = test::synthetic_scan(test::synthetic_room(), CPose2D(5, 2, 0));
  EXPECT_THROW(slam.process({0, CPose2D(std::nan(""), 0, 0), scan}), std::invalid_argument);
}

TEST(RbpfSlam, AnImplausibleJumpIsAnErrorRaisedInAWorkerAndCaughtHere) {
  // One glitch of the odometry (4 000 km) would have every particle's map
  // allocate a table for the span; the map refuses, on a worker thread, and
  // the error reaches the caller instead of ending the program.
  const auto world = test::synthetic_room();
  RbpfSlam slam(small_options(), odometry::MotionNoise{});
  slam.process({0.0, CPose2D(5, 2, 0), test::synthetic_scan(world, CPose2D(5, 2, 0))});
  try {
    parallel::Arena(2).run(
        [&] { slam.process({0.1, CPose2D(4e6, 2, 0), test::synthetic_scan(world, CPose2D(5, 2, 0))}); });
    FAIL() << "no error";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("implausibly far"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slam::rbpf_slam
