#include "map_check.hpp"

#include <gtest/gtest.h>

#include "test_world.hpp"

using namespace slam;
using namespace slam::pose_graph::test;

namespace {

io::SensorLog log_of(const Scans& scans) {
  io::SensorLog log;
  for (const auto& s : scans) log.scans.push_back(std::const_pointer_cast<mrpt::obs::CObservation2DRangeScan>(s));
  return log;
}

std::vector<odometry::TimedPose> timed(const std::vector<CPose2D>& poses) {
  std::vector<odometry::TimedPose> out;
  for (std::size_t i = 0; i < poses.size(); ++i) out.push_back({100.0 + 0.1 * static_cast<double>(i), poses[i]});
  return out;
}

}  // namespace

// A refinement fed a wrong closure: the lap closes 0.4 m off, so the return
// to the start puts walls where the first pass looked through.
TEST(MapCheck, AWrongClosureIsSuspectAndTheFilterIsKept) {
  const auto truth = ring_path();
  const auto log = log_of(scans_of(ring_world(), truth));
  auto wrong = truth;
  const std::size_t from = wrong.size() - 60;
  for (std::size_t i = from; i < wrong.size(); ++i) wrong[i] = CPose2D(0, 0.4, 0) + wrong[i];
  const pipeline::MapCheckOptions o;
  const auto good = pipeline::score_map(o, log, timed(truth)), bad = pipeline::score_map(o, log, timed(wrong));
  EXPECT_FALSE(good.suspect(o)) << pipeline::describe(o, good, timed(truth));
  EXPECT_TRUE(bad.suspect(o)) << pipeline::describe(o, bad, timed(wrong));
  EXPECT_FALSE(pipeline::keep_refined(o, good, bad)) << "a refinement worse than the filter's map is not kept";
  EXPECT_TRUE(pipeline::keep_refined(o, bad, good));
  EXPECT_TRUE(pipeline::keep_refined(o, good, good)) << "a consistent refinement is kept";
  // The message names the scans where the map contradicts itself, with their stamps.
  ASSERT_FALSE(bad.report.worst.empty());
  EXPECT_GE(bad.report.worst.front().scan, from - 10);
  const std::string text = pipeline::describe(o, bad, timed(wrong));
  EXPECT_NE(text.find("least consistent scans " + std::to_string(bad.report.worst.front().scan) + " (t "),
            std::string::npos)
      << text;
  const auto json = pipeline::to_json(o, bad, timed(wrong));
  EXPECT_TRUE(json["suspect"].get<bool>()) << json.dump();
  ASSERT_FALSE(json["worst_scans"].empty()) << json.dump();
  EXPECT_EQ(json["worst_scans"][0]["scan"].get<std::size_t>(), bad.report.worst.front().scan);
  EXPECT_DOUBLE_EQ(json["worst_scans"][0]["t"].get<double>(), timed(wrong)[bad.report.worst.front().scan].t);
}

// Odometry drifting 3 % and 0.1 deg per step, never corrected: the lap does not close.
TEST(MapCheck, DriftTooLargeToCloseIsSuspect) {
  const auto truth = ring_path();
  const auto log = log_of(scans_of(ring_world(), truth));
  const pipeline::MapCheckOptions o;
  const auto drift = pipeline::score_map(o, log, timed(drifting_odometry(truth)));
  EXPECT_TRUE(drift.suspect(o)) << pipeline::describe(o, drift, timed(truth));
  EXPECT_THROW(pipeline::score_map(o, log, timed(std::vector<CPose2D>(3))), std::logic_error);
}

// The refinement's map contradicts itself more than the filter's, but the
// filter's trajectory misses most of the loops the refinement closed: its
// map only looks consistent because its revisits never overlapped.
TEST(MapCheck, AFilterThatMissesTheClosuresDoesNotWin) {
  const auto truth = ring_path();
  const auto log = log_of(scans_of(ring_world(), truth));
  const auto drift = drifting_odometry(truth);
  // Closures between the lap's start and its return, from the truth.
  std::vector<pose_graph::Closure> closures;
  for (std::size_t i = 0; i < 40; i += 5) {
    const std::size_t j = truth.size() - 60 + i;
    closures.push_back({i, j, truth[j] - truth[i]});
  }
  EXPECT_DOUBLE_EQ(pipeline::closures_missed(closures, timed(truth)), 0.0);
  const double missed = pipeline::closures_missed(closures, timed(drift));
  EXPECT_GT(missed, 0.5) << "odometry drifting 3 % misses the loop by metres";
  pipeline::MapCheckOptions o;
  pipeline::MapScore filter, refined;
  filter.report.free_share = 0.01;   // the filter's map: little contradiction ...
  refined.report.free_share = 0.08;  // ... the refinement's: more
  EXPECT_FALSE(pipeline::keep_refined(o, filter, refined, 0.0));
  EXPECT_TRUE(pipeline::keep_refined(o, filter, refined, missed));
  EXPECT_THROW(pipeline::closures_missed(closures, timed(std::vector<CPose2D>(3))), std::logic_error);
}
