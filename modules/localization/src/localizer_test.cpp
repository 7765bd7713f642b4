#include "slam/localization/localizer.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace slam::localization {
namespace {

using mrpt::poses::CPose2D;

// A 20 x 10 m free rectangle.
class Rectangle : public FreeSpace {
 public:
  CPose2D sample(std::mt19937_64& rng) const override {
    std::uniform_real_distribution<double> x(0, 20), y(0, 10), t(-M_PI, M_PI);
    return {x(rng), y(rng), t(rng)};
  }
};

// A scan that fits the map only near the true pose (and, for a symmetric
// world, near its image under a half turn about the rectangle's centre).
class NearTruth : public ScanModel {
 public:
  NearTruth(const CPose2D& truth, bool symmetric) : truth_(truth), symmetric_(symmetric) {}
  void score(const std::vector<CPose2D>& poses, std::vector<Score>& out) const override {
    out.resize(poses.size());
    const CPose2D image(20 - truth_.x(), 10 - truth_.y(), truth_.phi() + M_PI);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      double v = fit(poses[i], truth_);
      if (symmetric_) v = std::max(v, fit(poses[i], image));
      out[i] = {30 * std::log(0.95 * v + 0.05), v};
    }
  }

 private:
  static double fit(const CPose2D& p, const CPose2D& t) {
    const double dxy = std::hypot(p.x() - t.x(), p.y() - t.y());
    const double dth = std::remainder(p.phi() - t.phi(), 2 * M_PI);
    return std::exp(-dxy * dxy / (2 * 0.3 * 0.3) - dth * dth / (2 * 0.15 * 0.15));
  }
  CPose2D truth_;
  bool symmetric_;
};

struct Drive {
  std::vector<double> errors;  // estimate vs truth after each scan
  CPose2D last_truth;
};

// Drives a 2 m-radius circle at 5 cm per scan; the odometry is exact, but
// a kidnapping at scan `kidnap_at` moves the robot without it seeing.
Drive drive(Localizer& loc, int scans, bool symmetric, int kidnap_at = -1) {
  Drive run;
  CPose2D truth(3, 3, 0), odometry(0, 0, 0);
  const CPose2D step(0.05, 0, 0.025);
  for (int k = 0; k < scans; ++k) {
    if (k > 0) {
      truth = truth + step;
      odometry = odometry + step;
    }
    if (k == kidnap_at) truth = CPose2D(truth.x() + 8, truth.y() + 3, truth.phi() + 1.0);
    if (loc.due(odometry)) loc.update(k * 0.1, odometry, NearTruth(truth, symmetric));
    else loc.follow(k * 0.1, odometry);
    run.errors.push_back(loc.estimate().pose.distanceTo(truth));
  }
  run.last_truth = truth;
  return run;
}

LocalizerOptions options() {
  LocalizerOptions o;
  o.global_particles = 20000;
  return o;
}

TEST(Localizer, GlobalLocalizationConvergesAndShrinksTheCloud) {
  Rectangle space;
  Localizer loc(options(), odometry::MotionNoise{}, space);
  loc.start_global();
  const Drive run = drive(loc, 240, false);
  ASSERT_FALSE(loc.events().empty());
  EXPECT_TRUE(loc.events().front().converged);
  EXPECT_LT(loc.events().front().distance, 5.0);
  EXPECT_TRUE(loc.converged());
  EXPECT_LT(run.errors.back(), 0.1);
  EXPECT_FALSE(loc.estimate().ambiguous);
  // KLD-sampling: from 20 000 particles down to near the floor once converged.
  EXPECT_EQ(loc.history().front().particles, 20000u);
  EXPECT_LE(loc.particles().size(), 2000u);
  EXPECT_GE(loc.particles().size(), 500u);
}

TEST(Localizer, TrackingFromAGivenPoseStaysConverged) {
  Rectangle space;
  Localizer loc(options(), odometry::MotionNoise{}, space);
  loc.start_at(CPose2D(3.2, 2.9, 0.05), 0.3, 0.1);
  const Drive run = drive(loc, 200, false);
  ASSERT_EQ(loc.events().size(), 1u);
  EXPECT_LT(loc.events().front().distance, 0.5);
  double worst = 0;
  for (std::size_t k = 20; k < run.errors.size(); ++k) worst = std::max(worst, run.errors[k]);
  EXPECT_LT(worst, 0.15);
}

TEST(Localizer, ASymmetricWorldStaysAmbiguous) {
  Rectangle space;
  Localizer loc(options(), odometry::MotionNoise{}, space);
  loc.start_global();
  drive(loc, 400, true);
  EXPECT_FALSE(loc.converged());
  EXPECT_TRUE(loc.events().empty());
  EXPECT_TRUE(loc.estimate().ambiguous);
  // The main cloud may drop one look-alike place by chance; a rival keeps following it.
  EXPECT_GE(loc.estimate().rivals, 1u);
  // The two places are the half-turn images of each other.
  const CPose2D& a = loc.estimate().pose;
  const CPose2D& b = loc.estimate().second;
  EXPECT_NEAR(a.x() + b.x(), 20, 0.3);
  EXPECT_NEAR(a.y() + b.y(), 10, 0.3);
}

TEST(Localizer, RecoversFromAKidnapping) {
  Rectangle space;
  // The scan fits nowhere near after this jump: the search starts once coasting ends.
  LocalizerOptions o = options();
  o.recovery.coast_distance = 1.0;
  Localizer loc(o, odometry::MotionNoise{}, space);
  loc.start_at(CPose2D(3, 3, 0), 0.1, 0.05);
  const Drive run = drive(loc, 600, false, 200);
  // Converged, lost after the kidnapping, converged again.
  ASSERT_GE(loc.events().size(), 3u);
  EXPECT_TRUE(loc.events()[0].converged);
  EXPECT_FALSE(loc.events()[1].converged);
  EXPECT_TRUE(loc.events()[2].converged);
  EXPECT_LT(loc.events()[2].distance - 200 * 0.05, 5.0);
  EXPECT_TRUE(loc.converged());
  EXPECT_LT(run.errors.back(), 0.1);
  std::size_t injected = 0;
  for (const auto& r : loc.history()) injected += r.injected;
  EXPECT_GT(injected, 0u);
}

TEST(Localizer, WithoutRecoveryAKidnappedFilterStaysLost) {
  Rectangle space;
  LocalizerOptions o = options();
  o.recovery.enabled = false;
  Localizer loc(o, odometry::MotionNoise{}, space);
  loc.start_at(CPose2D(3, 3, 0), 0.1, 0.05);
  const Drive run = drive(loc, 600, false, 200);
  EXPECT_GT(run.errors.back(), 1.0);
}

// A scan the map explains nowhere (people in front of the laser, a stretch
// the map got wrong), whose weak likelihood favours poses further +x.
class Blind : public ScanModel {
 public:
  void score(const std::vector<CPose2D>& poses, std::vector<Score>& out) const override {
    out.resize(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) out[i] = {3 * poses[i].x(), 0.05};
  }
};

TEST(Localizer, ScansThatFitNowhereOnlyMoveTheParticlesForAWhile) {
  Rectangle space;
  LocalizerOptions o = options();
  o.recovery.coast_distance = 1.0;
  Localizer loc(o, odometry::MotionNoise{}, space);
  loc.start_at(CPose2D(3, 3, 0), 0.1, 0.05);
  drive(loc, 100, false);
  ASSERT_TRUE(loc.converged());
  const CPose2D before = loc.estimate().pose;
  // 0.8 m (< coast_distance, 1 m here) of blind scans, straight ahead: the estimate
  // follows the odometry, the filter stays converged and injects nothing.
  CPose2D odometry(0, 0, 0);  // the drive's last odometry pose
  for (int k = 1; k < 100; ++k) odometry = odometry + CPose2D(0.05, 0, 0.025);
  const std::size_t first = loc.history().size();
  for (int k = 0; k < 4; ++k) {
    odometry = odometry + CPose2D(0.2, 0, 0);
    loc.update(100 + k, odometry, Blind());
  }
  EXPECT_TRUE(loc.converged());
  for (std::size_t k = first; k < loc.history().size(); ++k) {
    EXPECT_TRUE(loc.history()[k].coasting) << k;
    EXPECT_EQ(loc.history()[k].injected, 0u) << k;
  }
  const CPose2D expected = before + CPose2D(0.8, 0, 0);
  EXPECT_LT(loc.estimate().pose.distanceTo(expected), 0.2);
  // Past coast_distance the blind scans count: the filter loses the robot.
  for (int k = 0; k < 10; ++k) {
    odometry = odometry + CPose2D(0.2, 0, 0);
    loc.update(200 + k, odometry, Blind());
  }
  EXPECT_FALSE(loc.converged());
  EXPECT_FALSE(loc.history().back().coasting);
}

TEST(Localizer, SameSeedSameResult) {
  Rectangle space;
  Localizer a(options(), odometry::MotionNoise{}, space), b(options(), odometry::MotionNoise{}, space);
  a.start_global();
  b.start_global();
  const Drive ra = drive(a, 100, false), rb = drive(b, 100, false);
  EXPECT_EQ(ra.errors, rb.errors);
  ASSERT_EQ(a.history().size(), b.history().size());
  for (std::size_t i = 0; i < a.history().size(); ++i) EXPECT_EQ(a.history()[i].particles, b.history()[i].particles);
}

TEST(Localizer, RejectsBadOptions) {
  Rectangle space;
  LocalizerOptions o = options();
  o.kld.max_particles = 10;
  EXPECT_THROW(Localizer(o, odometry::MotionNoise{}, space), std::invalid_argument);
  o = options();
  o.recovery.alpha_slow = 0.5;
  EXPECT_THROW(Localizer(o, odometry::MotionNoise{}, space), std::invalid_argument);
  Localizer loc(options(), odometry::MotionNoise{}, space);
  EXPECT_THROW(loc.update(0, CPose2D(), NearTruth(CPose2D(), false)), std::logic_error);
}

}  // namespace
}  // namespace slam::localization
