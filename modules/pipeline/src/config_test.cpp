#include "slam/pipeline/config.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

using slam::pipeline::Config;
using slam::pipeline::option_table;
using slam::config::IniFile;

namespace {

std::string load_error(const std::string& text) {
  Config c;
  IniFile ini("x.ini", text);
  try {
    option_table(c).load(ini, "/base", {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PipelineConfig, ReadsValuesAndResolvesPaths) {
  Config c;
  IniFile ini("x.ini",
              "[input]\npath = data/set\ndataset = 21\nuse_lidar = false\n[odometry]\nimu_cutoff_hz = 5.5\n"
              "[texture]\nransac_band = 0.2\noctomap_resolution = 0.1\n[slam]\nseed = 7\nmatch_beam_spacing = 0.2\n"
              "[refine]\nloop_every = 5\n[run]\nthreads = 3\n");
  option_table(c).load(ini, "/base", {});
  EXPECT_EQ(c.input.path, "/base/data/set");
  EXPECT_EQ(c.input.dataset, 21);
  EXPECT_FALSE(c.input.use_lidar);
  EXPECT_DOUBLE_EQ(c.odometry.imu_cutoff_hz, 5.5);
  EXPECT_DOUBLE_EQ(c.odometry.meters_per_tick, 0.0022);  // default kept
  // Keys bind straight to the modules' own option structs (no mirror structs).
  EXPECT_DOUBLE_EQ(c.texture.builder.floor.band, 0.2);
  EXPECT_DOUBLE_EQ(c.texture.builder.octomap.resolution, 0.1);
  EXPECT_EQ(c.slam.filter.seed, 7u);
  EXPECT_DOUBLE_EQ(c.slam.filter.match.beam_min_spacing, 0.2);
  EXPECT_EQ(c.refine.graph.loop_every, 5);
  EXPECT_EQ(c.run.threads, 3);
}

TEST(PipelineConfig, ErrorsNameTheKey) {
  EXPECT_NE(load_error("[input]\npath = a\nbogus = 1\n").find("x.ini: [input] bogus: unknown key"), std::string::npos);
  EXPECT_NE(load_error("[input]\ndataset = 3\n").find("[input] path: required key is missing"), std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\ndataset = three\n").find("[input] dataset: expected an integer"),
            std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\nformat = xml\n").find("not one of: ece276a"), std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\nuse_imu = maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(load_error("[nosuch]\nkey = 1\n[input]\npath = a\n").find("unknown section [nosuch]"), std::string::npos);
  EXPECT_NE(load_error("[slam]\nthreads = 2\n[input]\npath = a\n").find("[slam] threads: unknown key"),
            std::string::npos)
      << "one thread count for the run: [run] threads";
  EXPECT_EQ(load_error("[input]\npath = a\n"), "");
}

TEST(PipelineConfig, EveryKeyOnceAndInTheHelp) {
  Config c;
  const auto t = option_table(c);
  std::ostringstream out;
  t.print_help(out);
  std::set<std::string> seen;
  for (const auto& e : t.entries()) {
    EXPECT_TRUE(seen.insert(e.section + "." + e.key).second) << e.section << "." << e.key << " declared twice";
    EXPECT_NE(out.str().find("  " + e.key + " = "), std::string::npos) << e.key;
    EXPECT_FALSE(e.help.empty()) << e.key;
  }
}
