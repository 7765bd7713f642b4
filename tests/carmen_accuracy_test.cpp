// Real-data regression check: slam_app with the shipped config/carmen.ini on
// the ACES log of the Kuemmerle et al. 2009 benchmark (skipped when the data
// folder is absent). The bounds sit about 10 % above what the shipped
// settings measure (0.0365 m / 0.344 deg, seed 1; see the README), so a
// change that loses accuracy on real data fails here, not in a benchmark
// nobody ran.
#include <gtest/gtest.h>

#include <filesystem>

#include "slam/eval/trajectory_eval.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;

TEST(CarmenAccuracy, AcesWithTheShippedConfig) {
  const std::string data = slam::test::data_dir();
  const std::string bench = data + "/kuemmerle2009-slam-benchmark";
  const std::string log = bench + "/derived/aces.from-bag.clf.gz", rel = bench + "/aces.relations";
  if (data.empty() || !fs::exists(log) || !fs::exists(rel)) GTEST_SKIP() << "benchmark data absent (" << log << ")";
  const std::string out = slam::test::temp_dir("carmen_accuracy");
  const std::string cmd = std::string(SLAM_BINARY_DIR) + "/apps/slam_app/slam_app --ini " + SLAM_SOURCE_DIR +
                          "/config/carmen.ini --set input.path=" + log + " --out " + out + " --quiet";
  std::string text;
  ASSERT_EQ(slam::test::run(cmd, &text), 0) << text;
  const auto r = slam::eval::evaluate_relations(slam::eval::read_planar_tum(out + "/trajectory.tum"),
                                                slam::eval::read_relations(rel));
  EXPECT_EQ(r.unmatched, 0u);
  EXPECT_EQ(r.evaluated, 1279u);
  EXPECT_LT(r.trans.mean, 0.040) << "relation metric, m";
  EXPECT_LT(r.rot_deg.mean, 0.38) << "relation metric, deg";
}

}  // namespace
