#include "slam/io/format_detect.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "slam/io/error.hpp"
#include "test_support.hpp"

namespace slam::io {
namespace {

TEST(FormatDetect, ByNameFolderAndContent) {
  const std::string dir = test::temp_dir("detect");
  std::filesystem::create_directories(dir + "/course");
  test::write_file(dir + "/course/Encoders21.npz", "");
  std::filesystem::create_directories(dir + "/bag2");
  test::write_file(dir + "/bag2/metadata.yaml", "");
  for (const char* f : {"a.clf", "b.log.gz", "c.bag", "d.db3", "e.rawlog"}) test::write_file(dir + "/" + f, "x");
  test::write_file(dir + "/noext", "# a log\nFLASER 2 1.0 1.0 0 0 0 0 0 0 1.0 h 1.0\n");
  test::write_file(dir + "/bag1", "#ROSBAG V2.0\n");
  EXPECT_EQ(detect_format(dir + "/course"), "ece276a");
  EXPECT_EQ(detect_format(dir + "/bag2"), "rosbag");
  EXPECT_EQ(detect_format(dir + "/bag2/metadata.yaml"), "rosbag");
  EXPECT_EQ(detect_format(dir + "/a.clf"), "carmen");
  EXPECT_EQ(detect_format(dir + "/b.log.gz"), "carmen");
  EXPECT_EQ(detect_format(dir + "/c.bag"), "rosbag");
  EXPECT_EQ(detect_format(dir + "/d.db3"), "rosbag");
  EXPECT_EQ(detect_format(dir + "/e.rawlog"), "rawlog");
  EXPECT_EQ(detect_format(dir + "/noext"), "carmen");
  EXPECT_EQ(detect_format(dir + "/bag1"), "rosbag");
  EXPECT_EQ(detect_ece276a_dataset(dir + "/course", 20), 21);
  EXPECT_EQ(detect_ece276a_dataset(dir + "/course", 21), 21);
  test::write_file(dir + "/mystery", "hello\n");
  EXPECT_THROW(detect_format(dir + "/mystery"), InputError);
  EXPECT_THROW(detect_format(dir + "/missing"), InputError);
  std::filesystem::create_directories(dir + "/emptydir");
  EXPECT_THROW(detect_format(dir + "/emptydir"), InputError);
}

}  // namespace
}  // namespace slam::io
