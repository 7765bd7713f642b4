// make_relations and the slam_relations command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

using namespace slam;

namespace {

// Two laps of a 20 x 20 m square at 0.5 m/s, a pose every 0.2 s (0.1 m);
// from lap 2 on, `second_lap_shift` is added to x (a map that does not close).
eval::Trajectory2D two_laps(double second_lap_shift = 0) {
  eval::Trajectory2D out;
  double t = 5000;
  for (int lap = 0; lap < 2; ++lap)
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 200; ++k) {
        const double s = 0.1 * k;
        double x = 0, y = 0;
        switch (side) {
          case 0: x = s; break;
          case 1: x = 20; y = s; break;
          case 2: x = 20 - s; y = 20; break;
          default: y = 20 - s;
        }
        out.push_back({t, mrpt::poses::CPose2D(x + (lap ? second_lap_shift : 0), y, side * M_PI / 2)});
        t += 0.2;
      }
  return out;
}

std::vector<io::TumPose> to_tum(const eval::Trajectory2D& t) {
  std::vector<io::TumPose> out;
  for (const auto& p : t) out.push_back({p.t, mrpt::poses::CPose3D(p.pose)});
  return out;
}

}  // namespace

TEST(MakeRelations, ShortPairsFollowThePathAndRevisitsJoinTheLaps) {
  const auto truth = two_laps();
  const auto rel = eval::make_relations(truth);
  // 160 m of path, one short relation per metre (the last metre has no partner).
  EXPECT_NEAR(static_cast<double>(rel.short_term.size()), 159.0, 1.0);
  for (const auto& r : rel.short_term) {
    EXPECT_LE(r.t2 - r.t1, 60.0);
    EXPECT_NEAR(r.t2 - r.t1, 2.0, 1e-6) << "1 m at 0.5 m/s";
  }
  // Every start of lap 1 (one per 2 m) sees its place again 160 s later; the
  // only other revisits join the two ends of a lap at the start corner.
  std::size_t next_lap = 0;
  for (const auto& r : rel.revisits) {
    if (std::abs(r.t2 - r.t1 - 160.0) < 1e-6) {
      ++next_lap;
      EXPECT_LT(std::hypot(r.delta.x(), r.delta.y()), 1e-9) << "the same pose, one lap later";
    } else {
      const auto a = eval::find_nearest(truth, r.t1, 1e-6), b = eval::find_nearest(truth, r.t2, 1e-6);
      ASSERT_GE(a, 0);
      ASSERT_GE(b, 0);
      EXPECT_LT(truth[a].pose.norm(), 1.5) << r.t1 << " " << r.t2;
      EXPECT_LT(truth[b].pose.norm(), 1.5) << r.t1 << " " << r.t2;
    }
  }
  EXPECT_NEAR(static_cast<double>(next_lap), 40.0, 1.0);
  EXPECT_LE(rel.revisits.size(), next_lap + 4);
  // Deterministic, and independent of the input order.
  auto shuffled = truth;
  std::reverse(shuffled.begin(), shuffled.end());
  const auto again = eval::make_relations(shuffled);
  ASSERT_EQ(again.revisits.size(), rel.revisits.size());
  EXPECT_EQ(again.revisits[7].t2, rel.revisits[7].t2);
}

TEST(MakeRelations, OptionsBoundWhatCountsAsARevisit) {
  const auto truth = two_laps();
  eval::RelationOptions o;
  o.revisit_min_gap_s = 400;  // longer than the run: nothing qualifies
  EXPECT_TRUE(eval::make_relations(truth, o).revisits.empty());
  o = {};
  o.short_max_s = 1.0;  // 1 m takes 2 s
  EXPECT_TRUE(eval::make_relations(truth, o).short_term.empty());
}

TEST(SlamRelationsCli, TheMetricSeesAMapThatDoesNotClose) {
  const auto dir = test::temp_dir("slam_relations");
  io::write_tum(dir + "/gt.tum", to_tum(two_laps()));
  io::write_tum(dir + "/est.tum", to_tum(two_laps(0.4)));
  std::string out;
  ASSERT_EQ(test::run(std::string(SLAM_RELATIONS_EXE) + " --ground-truth " + dir + "/gt.tum --short " + dir +
                          "/short.relations --revisits " + dir + "/revisit.relations 2>&1", &out), 0) << out;
  EXPECT_NE(out.find("revisit (every 2 m"), std::string::npos) << out;
  const std::string eval = std::string(SLAM_EVAL_EXE) + " --estimate " + dir + "/est.tum --relations ";
  ASSERT_EQ(test::run(eval + dir + "/revisit.relations --json " + dir + "/r.json", &out), 0) << out;
  EXPECT_NE(out.find("0 unmatched"), std::string::npos) << out;
  EXPECT_NE(out.find("largest translation errors"), std::string::npos) << out;
  std::ifstream j(dir + "/r.json");
  const auto revisit = slam::io::Json::parse(j);
  EXPECT_NEAR(revisit["relations"]["translation_m"]["median"].get<double>(), 0.4, 1e-6)
      << "every revisit sees the 0.4 m shift: " << revisit;
  ASSERT_EQ(test::run(eval + dir + "/short.relations --json " + dir + "/s.json", &out), 0) << out;
  std::ifstream k(dir + "/s.json");
  const auto short_term = slam::io::Json::parse(k);
  EXPECT_LT(short_term["relations"]["translation_m"]["median"].get<double>(), 1e-6)
      << "short pairs barely notice it: " << short_term;
  // Bad command lines and inputs.
  EXPECT_EQ(test::run(std::string(SLAM_RELATIONS_EXE) + " --ground-truth " + dir + "/gt.tum 2>&1", &out), 2);
  EXPECT_EQ(test::run(std::string(SLAM_RELATIONS_EXE) + " --ground-truth " + dir + "/none.tum --short x 2>&1", &out), 1);
  EXPECT_NE(out.find("none.tum"), std::string::npos) << out;
  EXPECT_EQ(test::run(std::string(SLAM_RELATIONS_EXE) + " --ground-truth " + dir + "/gt.tum --revisits " + dir +
                          "/x --revisit-min-gap-s 1000 2>&1", &out), 1);
  EXPECT_NE(out.find("no revisit (every"), std::string::npos) << out;
}
