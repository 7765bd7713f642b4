#include "option_table.hpp"

#include <gtest/gtest.h>
#include <mrpt/config/CConfigFileMemory.h>

#include "app_config.hpp"

using slam::app::AppConfig;

namespace {

mrpt::config::CConfigFileMemory ini(const std::string& text) {
  mrpt::config::CConfigFileMemory c;
  c.setContent(text);
  return c;
}

std::string load_error(const std::string& text) {
  AppConfig c;
  try {
    c.table().load(ini(text), "x.ini", "/base", {});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OptionTable, ReadsValuesAndResolvesPaths) {
  AppConfig c;
  c.table().load(ini("[input]\npath = data/set\ndataset = 21\nuse_lidar = false\n[odometry]\nimu_cutoff_hz = 5.5\n"),
                 "x.ini", "/base", {});
  EXPECT_EQ(c.input.path, "/base/data/set");
  EXPECT_EQ(c.input.dataset, 21);
  EXPECT_FALSE(c.input.use_lidar);
  EXPECT_DOUBLE_EQ(c.odometry.imu_cutoff_hz, 5.5);
  EXPECT_DOUBLE_EQ(c.odometry.meters_per_tick, 0.0022);  // default kept
}

TEST(OptionTable, ErrorsNameTheKey) {
  EXPECT_NE(load_error("[input]\npath = a\nbogus = 1\n").find("x.ini: [input] bogus: unknown key"), std::string::npos);
  EXPECT_NE(load_error("[input]\ndataset = 3\n").find("[input] path: required key is missing"), std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\ndataset = three\n").find("[input] dataset: expected a number"),
            std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\nformat = xml\n").find("not one of: ece276a"), std::string::npos);
  EXPECT_NE(load_error("[input]\npath = a\nuse_imu = maybe\n").find("expected true or false"), std::string::npos);
  EXPECT_NE(load_error("[nosuch]\nkey = 1\n[input]\npath = a\n").find("[nosuch] key: unknown key"), std::string::npos);
  EXPECT_EQ(load_error("[input]\npath = a\n"), "");
}

TEST(OptionTable, HelpListsEveryKey) {
  AppConfig c;
  auto t = c.table();
  std::ostringstream out;
  t.print_help(out);
  for (const auto& e : t.entries()) EXPECT_NE(out.str().find("  " + e.key + " = "), std::string::npos) << e.key;
}
