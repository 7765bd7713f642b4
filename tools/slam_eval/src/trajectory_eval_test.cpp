#include "slam/eval/report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>

#include "slam/io/error.hpp"

namespace {

using mrpt::poses::CPose2D;
using slam::eval::Relation;
using slam::eval::Trajectory2D;

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

Relation rel(double t1, double t2, double x, double y, double yaw) {
  Relation r;
  r.t1 = t1;
  r.t2 = t2;
  r.delta = CPose2D(x, y, yaw);
  return r;
}

// A curvy reference trajectory, one pose per 0.1 s.
Trajectory2D curvy(int n) {
  Trajectory2D t;
  CPose2D p(0.5, -1.0, 0.3);
  for (int i = 0; i < n; ++i) {
    t.push_back({100.0 + 0.1 * i, p});
    p = p + CPose2D(0.2, 0.0, 0.1 * std::sin(0.05 * i));
  }
  return t;
}

TEST(Relations, IdentityEstimateAgainstKnownRelations) {
  // Estimate never moves: eps = d_ref^-1, so the errors are the sizes of the relations.
  const Trajectory2D est = {{1, CPose2D()}, {2, CPose2D()}, {3, CPose2D()}};
  const std::vector<Relation> rels = {rel(1, 2, 1, 0, 0), rel(2, 3, 0, 2, deg(90))};
  const auto r = slam::eval::evaluate_relations(est, rels);
  ASSERT_EQ(r.evaluated, 2u);
  EXPECT_EQ(r.unmatched, 0u);
  EXPECT_NEAR(r.errors[0].trans, 1.0, 1e-12);
  EXPECT_NEAR(r.errors[0].rot_deg, 0.0, 1e-12);
  EXPECT_NEAR(r.errors[1].trans, 2.0, 1e-12);
  EXPECT_NEAR(r.errors[1].rot_deg, 90.0, 1e-12);
  EXPECT_NEAR(r.trans.mean, 1.5, 1e-12);
  EXPECT_NEAR(r.trans.std, 0.5, 1e-12);  // population std
  EXPECT_NEAR(r.rot_deg.mean, 45.0, 1e-12);
  EXPECT_NEAR(r.rot_deg.std, 45.0, 1e-12);
  EXPECT_NEAR(r.trans_sq.mean, 2.5, 1e-12);      // (1 + 4) / 2
  EXPECT_NEAR(r.trans_sq.std, 1.5, 1e-12);
  EXPECT_NEAR(r.rot_sq_deg.mean, 4050.0, 1e-9);  // (0 + 8100) / 2
}

TEST(Relations, DeltaIsExpressedInTheFrameOfTheFirstPose) {
  // x1 faces +y: moving +1 in world y is +1 forward in the robot frame.
  const Trajectory2D est = {{1, CPose2D(1, 2, deg(90))}, {2, CPose2D(1, 3, deg(90))}};
  auto r = slam::eval::evaluate_relations(est, {rel(1, 2, 1, 0, 0)});
  ASSERT_EQ(r.evaluated, 1u);
  EXPECT_NEAR(r.errors[0].trans, 0.0, 1e-12);  // world-frame differencing would give sqrt(2)
  EXPECT_NEAR(r.errors[0].rot_deg, 0.0, 1e-12);

  // eps = d_ref^-1 (+) d: with d_ref = (1,0,90deg), d = (1,0,0) the translation
  // error is 0 (d (+) d_ref^-1 would give sqrt(2)); the rotation error 90 deg.
  const Trajectory2D est2 = {{1, CPose2D()}, {2, CPose2D(1, 0, 0)}};
  r = slam::eval::evaluate_relations(est2, {rel(1, 2, 1, 0, deg(90))});
  ASSERT_EQ(r.evaluated, 1u);
  EXPECT_NEAR(r.errors[0].trans, 0.0, 1e-12);
  EXPECT_NEAR(r.errors[0].rot_deg, 90.0, 1e-12);
}

TEST(Relations, ConstantRotationErrorPerStep) {
  // Each step of the estimate turns alpha more than the reference (1 m forward).
  const double alpha = deg(7);
  Trajectory2D est;
  CPose2D p(3, 4, deg(30));
  std::vector<Relation> rels;
  for (int i = 0; i < 6; ++i) {
    est.push_back({10.0 + i, p});
    p = p + CPose2D(1, 0, 0) + CPose2D(0, 0, alpha);
    if (i < 5) rels.push_back(rel(10.0 + i, 11.0 + i, 1, 0, 0));
  }
  rels.push_back(rel(10, 12, 2, 0, 0));  // spans two steps
  const auto r = slam::eval::evaluate_relations(est, rels);
  ASSERT_EQ(r.evaluated, 6u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(r.errors[k].trans, 0.0, 1e-12);
    EXPECT_NEAR(r.errors[k].rot_deg, 7.0, 1e-9);
  }
  // d = (1,0,a)(1,0,a) = (1+cos a, sin a, 2a); eps = (cos a - 1, sin a, 2a): |t| = 2 sin(a/2).
  EXPECT_NEAR(r.errors[5].trans, 2 * std::sin(alpha / 2), 1e-12);
  EXPECT_NEAR(r.errors[5].rot_deg, 14.0, 1e-9);
}

TEST(Relations, RotationErrorIsWrapped) {
  const Trajectory2D est = {{1, CPose2D()}, {2, CPose2D(0, 0, deg(100))}};
  const auto r = slam::eval::evaluate_relations(est, {rel(1, 2, 0, 0, deg(-100))});
  ASSERT_EQ(r.evaluated, 1u);
  EXPECT_NEAR(r.errors[0].rot_deg, 160.0, 1e-9);  // 200 deg wraps to -160
}

TEST(Relations, UnmatchedStampsAreCountedNotDropped) {
  const Trajectory2D est = {{3, CPose2D()}, {1, CPose2D()}, {2, CPose2D()}};  // log order, not sorted
  const std::vector<Relation> rels = {rel(1, 2, 0, 0, 0), rel(2, 4, 0, 0, 0), rel(1.0005, 3, 0, 0, 0),
                                      rel(0.9, 1, 0, 0, 0)};
  auto r = slam::eval::evaluate_relations(est, rels, 1e-3);
  EXPECT_EQ(r.total, 4u);
  EXPECT_EQ(r.evaluated, 2u);
  EXPECT_EQ(r.unmatched, 2u);
  EXPECT_EQ(r.unmatched_index, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(r.trans.n, 2u);
  r = slam::eval::evaluate_relations(est, rels, 1e-4);  // 0.5 ms off no longer matches
  EXPECT_EQ(r.evaluated, 1u);
  EXPECT_EQ(r.unmatched_index, (std::vector<std::size_t>{1, 2, 3}));
  // Nothing matched: counts are right and the statistics are NaN, not zero.
  r = slam::eval::evaluate_relations(est, {rel(7, 8, 0, 0, 0)});
  EXPECT_EQ(r.unmatched, 1u);
  EXPECT_EQ(r.evaluated, 0u);
  EXPECT_TRUE(std::isnan(r.trans.mean));
}

TEST(Relations, NearestStampWins) {
  const Trajectory2D t = slam::eval::sort_by_stamp({{1.0, CPose2D()}, {1.0015, CPose2D()}});
  EXPECT_EQ(slam::eval::find_nearest(t, 1.0009, 1e-3), 1);
  EXPECT_EQ(slam::eval::find_nearest(t, 1.0006, 1e-3), 0);
  EXPECT_EQ(slam::eval::find_nearest(t, 1.00075, 1e-3), 0);  // tie goes to the earlier stamp
  EXPECT_EQ(slam::eval::find_nearest(t, 0.9985, 1e-3), -1);
  EXPECT_EQ(slam::eval::find_nearest(t, 1.0, 0.0), 0);  // exact match with zero tolerance
  EXPECT_EQ(slam::eval::find_nearest({}, 1.0, 1.0), -1);
}

TEST(Relations, ParsesFileWithHeaderAndBlankLines) {
  std::istringstream in(
      "# timestamp1 timestamp2 x y z roll pitch yaw\n"
      "\n"
      "976052905.167303 976052911.885496 -0.056990 -0.128430 0.000000 0.000000 0.000000 -1.682210\n"
      "  1 2 3 4 0 0 0 0.5\r\n");
  const auto r = slam::eval::parse_relations(in, "x.relations");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_DOUBLE_EQ(r[0].t1, 976052905.167303);
  EXPECT_DOUBLE_EQ(r[0].t2, 976052911.885496);
  EXPECT_DOUBLE_EQ(r[0].delta.x(), -0.05699);
  EXPECT_DOUBLE_EQ(r[0].delta.y(), -0.12843);
  EXPECT_DOUBLE_EQ(r[0].delta.phi(), -1.68221);
  EXPECT_EQ(r[0].line, 3u);
  EXPECT_EQ(r[1].line, 4u);
  EXPECT_DOUBLE_EQ(r[1].delta.phi(), 0.5);
}

std::string parse_error(const std::string& text) {
  std::istringstream in(text);
  try {
    slam::eval::parse_relations(in, "bad.relations");
  } catch (const slam::io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Relations, MalformedLinesNameFileAndLine) {
  const std::string ok = "1 2 0 0 0 0 0 0\n";
  EXPECT_EQ(parse_error(ok + "# c\n1 2 0 0 0 0 0\n"),
            "bad.relations: line 3: expected 8 fields 'timestamp1 timestamp2 x y z roll pitch yaw', got 7");
  EXPECT_EQ(parse_error(ok + "1 2 0 0 0 0 0 0 9\n"),
            "bad.relations: line 2: expected 8 fields 'timestamp1 timestamp2 x y z roll pitch yaw', got 9");
  EXPECT_EQ(parse_error("1 2 0.1x 0 0 0 0 0\n"), "bad.relations: line 1: field 3 (x) '0.1x' is not a number");
  EXPECT_EQ(parse_error(ok + ok + "1 2 0 0 0 0 0 nan\n"), "bad.relations: line 3: field 8 (yaw) is not finite");
  EXPECT_EQ(parse_error("1 2 0 0 0 0 0 1e999\n"), "bad.relations: line 1: field 8 (yaw) '1e999' is not a number");
  EXPECT_EQ(parse_error(ok), "");
  EXPECT_THROW(slam::eval::read_relations("/nonexistent/x.relations"), slam::io::InputError);
}

TEST(Stats, MedianStdRmse) {
  auto s = slam::eval::compute_stats({3, 1, 2});
  EXPECT_EQ(s.n, 3u);
  EXPECT_DOUBLE_EQ(s.median, 2);
  EXPECT_DOUBLE_EQ(s.mean, 2);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(14.0 / 3.0));
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 3);
  s = slam::eval::compute_stats({4, 1, 2, 10});
  EXPECT_DOUBLE_EQ(s.median, 3);
}

TEST(Ate, AlignmentRecoversRigidTransform) {
  const Trajectory2D gt = curvy(200);
  const CPose2D T(3.0, -2.0, deg(40));
  Trajectory2D est;
  for (const auto& p : gt) est.push_back({p.t, T + p.pose});
  const auto a = slam::eval::evaluate_ate(est, gt);
  EXPECT_EQ(a.associated, 200u);
  EXPECT_EQ(a.unassociated, 0u);
  const CPose2D Tinv = CPose2D() - T;
  EXPECT_NEAR(a.alignment.x(), Tinv.x(), 1e-9);
  EXPECT_NEAR(a.alignment.y(), Tinv.y(), 1e-9);
  EXPECT_NEAR(a.alignment.phi(), Tinv.phi(), 1e-12);
  EXPECT_LT(a.aligned.max, 1e-9);
  EXPECT_LT(a.aligned_rot_deg.max, 1e-9);
  EXPECT_NEAR(a.unaligned_rot_deg.max, 40.0, 1e-9);
  // The first pose moved from (0.5,-1) to T (+) (0.5,-1): a hand-checkable unaligned error.
  const CPose2D moved = T + gt[0].pose;
  const double e0 = std::hypot(moved.x() - 0.5, moved.y() + 1.0);
  EXPECT_GE(a.unaligned.max, e0);
  EXPECT_GT(a.unaligned.rmse, 1.0);
}

TEST(Ate, KnownOffsetsAndAssociationTolerance) {
  // Ground truth on a line; estimate stamps 0.5 ms late and y off by +-0.1 in a
  // pattern symmetric about the centre with zero sum, so the best alignment is
  // the identity and both ATEs are 0.1 exactly.
  const double dy[8] = {0.1, -0.1, -0.1, 0.1, 0.1, -0.1, -0.1, 0.1};
  Trajectory2D gt, est;
  for (int i = 0; i < 8; ++i) {
    gt.push_back({1.0 + i, CPose2D(i, 0, 0)});
    est.push_back({1.0005 + i, CPose2D(i, dy[i], 0)});
  }
  est.push_back({50.0, CPose2D()});  // no ground truth near it
  auto a = slam::eval::evaluate_ate(est, gt, 1e-3);
  EXPECT_EQ(a.estimate_poses, 9u);
  EXPECT_EQ(a.associated, 8u);
  EXPECT_EQ(a.unassociated, 1u);
  EXPECT_NEAR(a.alignment.x(), 0.0, 1e-12);
  EXPECT_NEAR(a.alignment.y(), 0.0, 1e-12);
  EXPECT_NEAR(a.alignment.phi(), 0.0, 1e-12);
  EXPECT_NEAR(a.unaligned.rmse, 0.1, 1e-12);
  EXPECT_NEAR(a.unaligned.median, 0.1, 1e-12);
  EXPECT_NEAR(a.aligned.rmse, 0.1, 1e-12);
  EXPECT_NEAR(a.aligned.max, 0.1, 1e-12);
  // Shifting the whole estimate is undone by the alignment, not by the unaligned figure.
  for (auto& p : est) p.pose = CPose2D(p.pose.x() + 2.0, p.pose.y(), 0);
  a = slam::eval::evaluate_ate(est, gt, 1e-3);
  EXPECT_NEAR(a.alignment.x(), -2.0, 1e-12);
  EXPECT_NEAR(a.aligned.rmse, 0.1, 1e-12);
  EXPECT_NEAR(a.unaligned.mean, std::hypot(2.0, 0.1), 1e-12);
  a = slam::eval::evaluate_ate(est, gt, 1e-4);
  EXPECT_EQ(a.associated, 0u);
  EXPECT_EQ(a.unassociated, 9u);
  EXPECT_TRUE(std::isnan(a.aligned.rmse));
}

TEST(Rpe, ScaleDriftPerMetre) {
  // Ground truth 0.25 m steps (exact in binary, so 4 steps are exactly 1 m);
  // the estimate over-measures each step by 10%.
  Trajectory2D gt, est;
  for (int i = 0; i < 41; ++i) {
    gt.push_back({i * 0.1, CPose2D(0.25 * i, 0, 0)});
    est.push_back({i * 0.1, CPose2D(0.275 * i, 0, 0)});
  }
  const auto r = slam::eval::evaluate_rpe(est, gt, 1e-3, {});
  EXPECT_EQ(r.unit, "m");
  EXPECT_EQ(r.pairs, 37u);  // i = 0..36, j = i + 4
  EXPECT_NEAR(r.trans.rmse, 0.1, 1e-12);
  EXPECT_NEAR(r.trans.max, 0.1, 1e-12);
  EXPECT_NEAR(r.rot_deg.rmse, 0.0, 1e-12);
}

TEST(Rpe, HeadingDriftByDistanceAndByTime) {
  // Estimate turns alpha per 0.25 m step more than the straight ground truth.
  const double alpha = deg(0.5);
  Trajectory2D gt, est;
  CPose2D p;
  for (int i = 0; i < 41; ++i) {
    gt.push_back({i * 0.1, CPose2D(0.25 * i, 0, 0)});
    est.push_back({i * 0.1, p});
    p = p + CPose2D(0.25, 0, alpha);
  }
  // Over 4 steps: rotation error 4 alpha, translation error |sum_k 0.25 (cos k a, sin k a) - (1, 0)|.
  double sx = 0, sy = 0;
  for (int k = 0; k < 4; ++k) {
    sx += 0.25 * std::cos(k * alpha);
    sy += 0.25 * std::sin(k * alpha);
  }
  const double expect_t = std::hypot(sx - 1.0, sy);
  auto r = slam::eval::evaluate_rpe(est, gt, 1e-3, {});
  EXPECT_EQ(r.pairs, 37u);
  EXPECT_NEAR(r.rot_deg.rmse, 2.0, 1e-9);
  EXPECT_NEAR(r.rot_deg.max, 2.0, 1e-9);
  EXPECT_NEAR(r.trans.rmse, expect_t, 1e-12);
  // The same by time: 0.4 s = 4 steps (stamps are i * 0.1, so allow for rounding).
  slam::eval::RpeOptions o;
  o.delta_s = 0.4 - 1e-9;
  r = slam::eval::evaluate_rpe(est, gt, 1e-3, o);
  EXPECT_EQ(r.unit, "s");
  EXPECT_EQ(r.pairs, 37u);
  EXPECT_NEAR(r.rot_deg.rmse, 2.0, 1e-9);
  // Delta longer than the trajectory: no pairs, NaN figures.
  o.delta_s = 100;
  r = slam::eval::evaluate_rpe(est, gt, 1e-3, o);
  EXPECT_EQ(r.pairs, 0u);
  EXPECT_TRUE(std::isnan(r.trans.rmse));
}

TEST(Report, JsonHasEveryKeyAndNullForEmptyStats) {
  slam::eval::Report rep;
  rep.estimate_path = "a \"b\".tum";
  rep.has_relations = true;
  rep.relations_path = "r.relations";
  rep.relations = slam::eval::evaluate_relations({{1, CPose2D()}}, {rel(1, 5, 0, 0, 0)});
  rep.has_ground_truth = true;
  rep.ground_truth_path = "gt.tum";
  rep.ate = slam::eval::evaluate_ate(curvy(20), curvy(20));
  rep.rpe = slam::eval::evaluate_rpe(curvy(20), curvy(20));
  const auto j = slam::io::Json::parse(slam::io::json_text(slam::eval::to_json(rep)));
  EXPECT_EQ(j["estimate"], "a \"b\".tum");
  EXPECT_TRUE(j["tolerance_s"].is_number());
  EXPECT_EQ(j["relations"]["total"], 1);
  EXPECT_TRUE(j["relations"]["total"].is_number_integer());
  EXPECT_EQ(j["relations"]["evaluated"], 0);
  EXPECT_EQ(j["relations"]["unmatched"], 1);
  EXPECT_EQ(j["relations"]["translation_m"]["n"], 0);
  EXPECT_TRUE(j["relations"]["translation_m"]["mean"].is_null()) << j;
  for (const char* key : {"rotation_deg", "translation_sq_m2", "rotation_sq_deg2", "worst"})
    EXPECT_TRUE(j["relations"].contains(key)) << key;
  for (const char* key : {"alignment", "aligned_m", "unaligned_m", "aligned_rot_deg", "unaligned_rot_deg"})
    EXPECT_TRUE(j["ate"].contains(key)) << key;
  EXPECT_TRUE(j["ate"]["alignment"].contains("yaw_deg"));
  EXPECT_EQ(j["rpe"]["delta_unit"], "m");
  EXPECT_TRUE(j["rpe"]["pairs"].is_number_integer());
  const std::string s = slam::eval::format_summary(rep);
  EXPECT_NE(s.find("0 evaluated, 1 unmatched"), std::string::npos) << s;
}

}  // namespace
