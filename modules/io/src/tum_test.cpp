#include "slam/io/tum.hpp"

#include <gtest/gtest.h>

#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;

TEST(Tum, RoundTripsAndRejectsBadRows) {
  const auto dir = test::temp_dir("tum");
  std::vector<io::TumPose> poses = {{1298445274.541885, mrpt::poses::CPose3D(1, 2, 0, 0.5, 0, 0)},
                                    {1298445274.6, mrpt::poses::CPose3D(-1, 0.25, 0.1, -3.0, 0.1, 0.2)}};
  io::write_tum(dir + "/a.tum", poses, "test");
  const auto back = io::read_tum(dir + "/a.tum");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back[0].t, poses[0].t, 1e-6);
  EXPECT_NEAR(back[0].pose.yaw(), 0.5, 1e-8);
  EXPECT_NEAR(back[1].pose.roll(), 0.2, 1e-8);
  EXPECT_NEAR(back[1].pose.y(), 0.25, 1e-6);
  test::write_file(dir + "/bad.tum", "# c\n1 2 3 4 0 0 0 1\n1 2 3\n");
  try {
    io::read_tum(dir + "/bad.tum");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum: line 3"), std::string::npos) << e.what();
  }
  test::write_file(dir + "/q.tum", "1 2 3 4 0 0 0 2\n");
  EXPECT_THROW(io::read_tum(dir + "/q.tum"), io::InputError);
  EXPECT_THROW(io::read_tum(dir + "/none.tum"), io::InputError);
}
