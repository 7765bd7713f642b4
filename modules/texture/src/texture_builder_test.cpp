#include "slam/texture/texture_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "slam/io/error.hpp"
#include "slam/io/png_decoder.hpp"
#include "slam/parallel/parallel.hpp"
#include "synthetic_floor.hpp"
#include "test_support.hpp"

namespace slam::texture {
namespace {

io::GeoRef area() {
  io::GeoRef g;
  g.resolution = 0.05;
  g.origin_x = -2.0;
  g.origin_y = -3.0;
  g.width = 140;   // x to 5 m
  g.height = 120;  // y to 3 m
  return g;
}

// The frames the builder reads: the fast decoder gives exactly the pixels written.
TEST(FrameDecoding, RenderedFrameDecodesExactly) {
  const kinect::KinectModel k;
  const auto f = test::render_floor(k, mrpt::poses::CPose3D(1.0, 2.0, 0.0, 0.7, 0.0, 0.0), test::tile_colour);
  const auto dir = slam::test::temp_dir("texture_frames");
  const auto dp = dir + "/frame_d.png", cp = dir + "/frame_c.png";
  io::write_depth_png(dp, f.disparity);
  io::write_color_png(cp, f.rgb);
  io::DepthImage16 d;
  io::ColorImage c;
  ASSERT_TRUE(io::fast_read_depth_png(dp, d));
  ASSERT_TRUE(io::fast_read_color_png(cp, c));
  EXPECT_EQ(d.pixels, f.disparity.pixels);
  EXPECT_EQ(c.rgb, f.rgb.rgb);
  std::filesystem::remove_all(dir);
}

// Frames along a short path, written as PNGs like a recorded run.
std::vector<FrameJob> write_run(const std::string& dir, int n) {
  const kinect::KinectModel k;
  std::vector<FrameJob> jobs;
  for (int f = 0; f < n; ++f) {
    FrameJob j;
    j.t = f * 0.1;
    j.body_in_world = mrpt::poses::CPose3D(-0.5 + 0.3 * f, 0.2 * std::sin(f), 0, 0.3 * std::sin(0.7 * f), 0, 0);
    const auto img = test::render_floor(k, j.body_in_world, test::tile_colour);
    j.disparity_path = dir + "/d" + std::to_string(f) + ".png";
    j.rgb_path = dir + "/c" + std::to_string(f) + ".png";
    io::write_depth_png(j.disparity_path, img.disparity);
    io::write_color_png(j.rgb_path, img.rgb);
    jobs.push_back(j);
  }
  return jobs;
}

TEST(TextureBuilder, ReproducesTheSyntheticFloor) {
  const auto dir = slam::test::temp_dir("texture");
  const auto jobs = write_run(dir, 6);
  TextureBuilder b(area(), TextureOptions{});
  std::size_t last = 0;
  b.add_frames(jobs, [&](std::size_t done) { last = done; });
  EXPECT_EQ(last, jobs.size());
  EXPECT_EQ(b.stats().frames, jobs.size());
  EXPECT_EQ(b.stats().frames_without_floor, 0u);

  std::vector<std::uint8_t> alpha;
  const auto img = b.map().image(&alpha);
  const auto& g = b.map().geo();
  std::size_t interior = 0, exact = 0, seen = 0;
  double abs_err = 0;
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col) {
      const std::size_t c = static_cast<std::size_t>(row) * g.width + col;
      if (!alpha[c]) continue;
      ++seen;
      const double x = g.origin_x + (col + 0.5) * g.resolution;
      const double y = g.origin_y + (g.height - row - 0.5) * g.resolution;
      const auto truth = test::tile_colour(x, y);
      for (int k = 0; k < 3; ++k) abs_err += std::abs(img.rgb[3 * c + k] - truth[k]) / 3.0;
      // Cells a cell away from any tile edge hold one colour only.
      const double ex = std::abs(std::remainder(x, 0.4)), ey = std::abs(std::remainder(y, 0.4));
      if (std::min(ex, ey) < 1.5 * g.resolution) continue;
      ++interior;
      exact += std::abs(img.rgb[3 * c] - truth[0]) <= 2 && std::abs(img.rgb[3 * c + 1] - truth[1]) <= 2 &&
               std::abs(img.rgb[3 * c + 2] - truth[2]) <= 2;
    }
  EXPECT_EQ(seen, b.map().observed_cells());
  EXPECT_GT(seen, 2000u);
  EXPECT_GT(exact, interior * 98 / 100);
  EXPECT_LT(abs_err / seen, 12.0);

  // The written map: RGBA PNG (unseen cells transparent) + yaml.
  b.map().write(dir + "/texture.png", dir + "/texture.yaml");
  const auto back = io::read_color_png(dir + "/texture.png");
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(TextureBuilder, SameResultWithOneOrThreeThreads) {
  const auto dir = slam::test::temp_dir("texture");
  const auto jobs = write_run(dir, 8);
  TextureBuilder one(area(), TextureOptions{}), three(area(), TextureOptions{});
  parallel::Arena(1).run([&] { one.add_frames(jobs); });
  parallel::Arena(3).run([&] { three.add_frames(jobs); });
  std::vector<std::uint8_t> a1, a2;
  EXPECT_EQ(one.map().image(&a1).rgb, three.map().image(&a2).rgb);
  EXPECT_EQ(a1, a2);
  EXPECT_EQ(one.stats().floor_points, three.stats().floor_points);
  EXPECT_EQ(three.stats().frames, jobs.size());
}

TEST(TextureBuilder, PaintMaskKeepsSamplesOutOfMaskedCells) {
  const auto dir = slam::test::temp_dir("texture");
  const auto jobs = write_run(dir, 4);
  const auto g = area();
  TextureBuilder all(g, TextureOptions{});
  all.add_frames(jobs);
  // Mask out every cell with x > 1 m.
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(g.width) * g.height, 1);
  for (int row = 0; row < g.height; ++row)
    for (int col = 0; col < g.width; ++col)
      if (g.origin_x + (col + 0.5) * g.resolution > 1.0) mask[static_cast<std::size_t>(row) * g.width + col] = 0;
  TextureBuilder masked(g, TextureOptions{});
  masked.set_paint_mask(mask);
  masked.add_frames(jobs);
  std::size_t inside = 0;
  for (std::size_t c = 0; c < mask.size(); ++c) {
    if (!mask[c]) {
      EXPECT_FALSE(masked.map().observed(static_cast<long>(c)));
    }
    inside += mask[c] && all.map().observed(static_cast<long>(c));
  }
  EXPECT_GT(inside, 300u);
  EXPECT_EQ(masked.map().observed_cells(), inside);
  EXPECT_GT(masked.stats().masked_samples, 0u);
  EXPECT_EQ(masked.stats().floor_points + masked.stats().masked_samples, all.stats().floor_points);
  EXPECT_THROW(masked.set_paint_mask(std::vector<std::uint8_t>(5, 1)), std::invalid_argument);
}

TEST(TextureBuilder, MissingImageNamesTheFile) {
  const auto dir = slam::test::temp_dir("texture");
  auto jobs = write_run(dir, 3);
  jobs[1].rgb_path = dir + "/nope.png";
  TextureBuilder b(area(), TextureOptions{});
  try {
    parallel::Arena(2).run([&] { b.add_frames(jobs); });  // thrown on a worker, caught here
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slam::texture
