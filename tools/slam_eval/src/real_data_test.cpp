// Real-data checks on the Kuemmerle et al. 2009 benchmark logs (skipped when
// the data folder is absent): the relation stamps are the FLASER stamps of the
// derived CARMEN logs, so every relation must match, and raw odometry must
// score clearly worse than a SLAM result while staying finite.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <queue>
#include <sstream>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using mrpt::poses::CPose2D;
using slam::eval::Trajectory2D;

std::string bench_dir() {
  const std::string d = slam::test::data_dir();
  return d.empty() ? d : d + "/kuemmerle2009-slam-benchmark";
}

// The raw odometry pose of every scan at its stamp, in file order (in the
// derived logs the FLASER pose fields are raw odometry).
Trajectory2D read_flaser_odometry(const std::string& path) {
  slam::io::CarmenOptions o;
  o.path = path;
  const auto log = slam::io::load_carmen(o);
  Trajectory2D out;
  for (std::size_t i = 0; i < log.scans.size(); ++i)
    out.push_back({slam::io::to_seconds(log.scans[i]->timestamp), log.scan_odometry[i]});
  return out;
}

// Builds poses for the relation stamps by composing the relations along a
// breadth-first spanning tree of the relation graph (each connected component
// rooted at the identity). Returns the trajectory and marks the tree edges.
Trajectory2D compose_relations(const std::vector<slam::eval::Relation>& rels, std::vector<bool>* tree_edge) {
  std::map<double, std::vector<std::size_t>> edges;  // stamp -> relation indices
  for (std::size_t k = 0; k < rels.size(); ++k) {
    edges[rels[k].t1].push_back(k);
    edges[rels[k].t2].push_back(k);
  }
  std::map<double, CPose2D> pose;
  tree_edge->assign(rels.size(), false);
  for (const auto& [root, unused] : edges) {
    if (pose.count(root)) continue;
    pose[root] = CPose2D();
    std::queue<double> q;
    q.push(root);
    while (!q.empty()) {
      const double t = q.front();
      q.pop();
      for (std::size_t k : edges[t]) {
        const auto& r = rels[k];
        if (r.t1 == t && !pose.count(r.t2)) {
          pose[r.t2] = pose[t] + r.delta;  // x(t2) = x(t1) (+) d
          (*tree_edge)[k] = true;
          q.push(r.t2);
        } else if (r.t2 == t && !pose.count(r.t1)) {
          pose[r.t1] = pose[t] + (CPose2D() - r.delta);  // x(t1) = x(t2) (+) d^-1
          (*tree_edge)[k] = true;
          q.push(r.t1);
        }
      }
    }
  }
  Trajectory2D out;
  for (const auto& [t, p] : pose) out.push_back({t, p});
  return out;
}

class Benchmark : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    const std::string dir = bench_dir();
    rel_path_ = dir + "/" + GetParam() + ".relations";
    log_path_ = dir + "/derived/" + GetParam() + ".from-bag.clf.gz";
    if (dir.empty() || !fs::exists(rel_path_) || !fs::exists(log_path_))
      GTEST_SKIP() << "benchmark data absent (" << rel_path_ << ", " << log_path_ << ")";
  }
  std::string rel_path_, log_path_;
};

TEST_P(Benchmark, RawOdometryMatchesEveryRelationAndDrifts) {
  const Trajectory2D odom = read_flaser_odometry(log_path_);
  ASSERT_GT(odom.size(), 1000u) << log_path_;
  const auto rels = slam::eval::read_relations(rel_path_);
  const auto r = slam::eval::evaluate_relations(odom, rels);
  EXPECT_EQ(r.total, rels.size());
  EXPECT_EQ(r.unmatched, 0u) << "relation stamps are FLASER stamps (SOURCE.md)";
  EXPECT_EQ(r.evaluated, rels.size());
  std::printf("[ figures  ] %s raw odometry: %zu relations, trans %.4f +- %.4f m, rot %.4f +- %.4f deg, "
              "trans^2 %.4f +- %.4f m^2, rot^2 %.3f +- %.3f deg^2\n",
              GetParam(), r.evaluated, r.trans.mean, r.trans.std, r.rot_deg.mean, r.rot_deg.std, r.trans_sq.mean,
              r.trans_sq.std, r.rot_sq_deg.mean, r.rot_sq_deg.std);
  RecordProperty("trans_mean_m", std::to_string(r.trans.mean));
  RecordProperty("rot_mean_deg", std::to_string(r.rot_deg.mean));
  ASSERT_TRUE(std::isfinite(r.trans.mean) && std::isfinite(r.rot_deg.mean));
  // Published SLAM results on these logs are ~0.02-0.07 m; drifting odometry is far worse.
  EXPECT_GT(r.trans.mean, 0.2);
  EXPECT_GT(r.rot_deg.mean, 2.0);
  EXPECT_LT(r.trans.max, 100.0);  // the buildings are < 100 m across
  EXPECT_LE(r.rot_deg.max, 180.0);
}

TEST_P(Benchmark, TrajectoryComposedFromRelationsReproducesThem) {
  const auto rels = slam::eval::read_relations(rel_path_);
  std::vector<bool> tree;
  const Trajectory2D est = compose_relations(rels, &tree);
  const auto r = slam::eval::evaluate_relations(est, rels, 0.0);  // stamps are the relations' own
  ASSERT_EQ(r.evaluated, rels.size());
  std::vector<double> loop_t;
  for (const auto& e : r.errors) {
    if (tree[e.index]) {
      // Spanning-tree relations are reproduced exactly only with the right
      // composition order (x(t1)^-1 (+) x(t2), d_ref^-1 (+) d).
      EXPECT_LT(e.trans, 1e-9) << "relation on line " << rels[e.index].line;
      EXPECT_LT(e.rot_deg, 1e-9) << "relation on line " << rels[e.index].line;
    } else {
      loop_t.push_back(e.trans);
    }
  }
  // The remaining relations close loops: the reference relations are (nearly)
  // consistent, so their residual is small -- far below the odometry's error.
  ASSERT_FALSE(loop_t.empty());
  const auto s = slam::eval::compute_stats(loop_t);
  std::printf("[ figures  ] %s relations composed along a spanning tree: %zu loop-closing relations, "
              "residual %.4f +- %.4f m (max %.4f)\n",
              GetParam(), s.n, s.mean, s.std, s.max);
  const auto odom = slam::eval::evaluate_relations(read_flaser_odometry(log_path_), rels);
  EXPECT_LT(s.mean, 0.5 * odom.trans.mean);
}

INSTANTIATE_TEST_SUITE_P(Kuemmerle2009, Benchmark, ::testing::Values("intel", "aces", "fr079"));

TEST(BenchmarkCli, IntelOdometryThroughTheCommandLine) {
  const std::string dir = bench_dir();
  const std::string rel = dir + "/intel.relations", log = dir + "/derived/intel.from-bag.clf.gz";
  if (dir.empty() || !fs::exists(rel) || !fs::exists(log)) GTEST_SKIP() << "benchmark data absent";
  const Trajectory2D odom = read_flaser_odometry(log);
  std::vector<slam::io::TumPose> tum;
  for (const auto& p : odom) tum.push_back({p.t, mrpt::poses::CPose3D(p.pose)});
  const std::string tmp = slam::test::temp_dir("slam_eval_intel");
  slam::io::write_tum(tmp + "/odom.tum", tum);
  std::string out;
  ASSERT_EQ(slam::test::run(std::string(SLAM_EVAL_EXE) + " --estimate " + tmp + "/odom.tum --relations " + rel +
                                " --json " + tmp + "/out.json",
                            &out),
            0)
      << out;
  const auto lib = slam::eval::evaluate_relations(odom, slam::eval::read_relations(rel));
  EXPECT_NE(out.find(std::to_string(lib.total) + " total, " + std::to_string(lib.total) + " evaluated, 0 unmatched"),
            std::string::npos)
      << out;
  char mean[64];
  std::snprintf(mean, sizeof mean, "%.4f +- %.4f m", lib.trans.mean, lib.trans.std);
  EXPECT_NE(out.find(mean), std::string::npos) << out;  // TUM round trip keeps the figures
}

}  // namespace
