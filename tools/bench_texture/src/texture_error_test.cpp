// texture_error against textures with a known placement: the SE(2) alignment
// must undo a rotated map that the start-pose placement gets wrong.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "slam/io/tum.hpp"
#include "test_support.hpp"
#include "texture_score.hpp"

namespace {

using mrpt::poses::CPose2D;

// A truth floor: 0.5 m tiles of random colours with 1 cm texels, 6 x 5 m from (-1, -1).
void write_truth(const std::string& dir) {
  const int w = 600, h = 500;
  cv::Mat img(h, w, CV_8UC3);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> col(30, 230);
  std::vector<cv::Vec3b> tiles(12 * 10);
  for (auto& t : tiles) t = cv::Vec3b(col(rng), col(rng), col(rng));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) img.at<cv::Vec3b>(r, c) = tiles[((h - 1 - r) / 50) * 12 + c / 50];
  cv::imwrite(dir + "/truth.png", img);
  std::ofstream(dir + "/truth.yaml") << "image: truth.png\nresolution: 0.01\norigin: [-1.0, -1.0, 0.0]\n";
}

// The truth seen through frame T (truth = T (+) texture frame) on a 5 cm grid over 3 x 2 m.
void write_texture(const std::string& dir, const slam::bench::MapImage& truth, const CPose2D& T) {
  const int w = 60, h = 40;
  const double res = 0.05, ox = 0.0, oy = 0.0;
  cv::Mat img(h, w, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const CPose2D m(ox + (c + 0.5) * res, oy + (h - r - 0.5) * res, 0);
      const CPose2D p = T + m;
      const int tc = static_cast<int>(std::floor((p.x() - truth.origin_x) / truth.resolution));
      const int tr = truth.bgr.rows - 1 - static_cast<int>(std::floor((p.y() - truth.origin_y) / truth.resolution));
      if (tc < 0 || tr < 0 || tc >= truth.bgr.cols || tr >= truth.bgr.rows) continue;
      const auto& v = truth.bgr.at<cv::Vec3b>(tr, tc);
      img.at<cv::Vec4b>(r, c) = cv::Vec4b(v[0], v[1], v[2], 255);
    }
  cv::imwrite(dir + "/texture.png", img);
  std::ofstream(dir + "/texture.yaml") << "image: texture.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n";
}

// texture_error's output, parsed; NaN where the field is absent or null.
double field(const std::string& json, const std::string& object, const std::string& key) {
  const auto j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.contains(object) || !j[object].contains(key) || !j[object][key].is_number()) return NAN;
  return j[object][key].get<double>();
}

std::array<double, 3> array3(const std::string& json, const std::string& key) {
  std::array<double, 3> v{NAN, NAN, NAN};
  const auto j = nlohmann::json::parse(json, nullptr, false);
  if (j.is_discarded() || !j.contains(key) || !j[key].is_array() || j[key].size() != 3) return v;
  for (int i = 0; i < 3; ++i) v[i] = j[key][i].get<double>();
  return v;
}

// The truth and a texture of it seen through the frame T (written into `dir`).
const CPose2D T(0.7, 0.4, 4.0 * M_PI / 180.0);
slam::bench::MapImage write_truth_and_texture(const std::string& dir) {
  write_truth(dir);
  auto truth = slam::bench::read_map_image(dir + "/truth.yaml");
  write_texture(dir, truth, T);
  return truth;
}

}  // namespace

TEST(TextureScore, KnownFrameScoresNearZeroAndIdentityDoesNot) {
  const std::string dir = slam::test::temp_dir("texture_score");
  const auto truth = write_truth_and_texture(dir);
  const auto tex = slam::bench::read_map_image(dir + "/texture.yaml");
  const auto right = slam::bench::score_texture(tex, truth, T, {});
  const auto wrong = slam::bench::score_texture(tex, truth, CPose2D(), {});
  EXPECT_EQ(right.cells, 60u * 40u);
  EXPECT_EQ(right.compared, right.cells);
  // Only cells straddling a tile edge differ (the window is axis-aligned, the cell rotated).
  EXPECT_LT(right.mae, 6.0);
  EXPECT_GT(wrong.mae, 25.0);
  // A pure shift is found by the shift search.
  const auto shifted = slam::bench::score_texture(tex, truth, CPose2D(0.6, 0.4, 4.0 * M_PI / 180.0), {});
  EXPECT_NEAR(shifted.best_shift_x, 0.1, 1e-9);
  EXPECT_NEAR(shifted.best_shift_y, 0.0, 1e-9);
  EXPECT_NEAR(shifted.mae_at_best_shift, right.mae, 0.5);

  // A true floor map whose west half (x < 1.7 m) is free, the rest a wall: only the free
  // half is compared, the other painted cells are counted off the floor.
  cv::Mat occ(100, 120, CV_8U, cv::Scalar(0));
  occ(cv::Rect(0, 0, 54, 100)).setTo(254);  // 5 cm cells from x = -1: columns 0..53 end at 1.7 m
  cv::imwrite(dir + "/occ.png", occ);
  std::ofstream(dir + "/occ.yaml") << "image: occ.png\nresolution: 0.05\norigin: [-1.0, -1.0, 0.0]\n";
  const auto floor = slam::bench::read_map_image(dir + "/occ.yaml");
  slam::bench::ScoreOptions on_floor;
  on_floor.floor = &floor;
  const auto half = slam::bench::score_texture(tex, truth, T, on_floor);
  EXPECT_GT(half.cells, 600u);
  EXPECT_LT(half.cells, 1400u);
  EXPECT_EQ(half.cells + half.off_floor, right.cells);
  std::filesystem::remove_all(dir);
}

TEST(TextureErrorCli, AlignmentUndoesAMapRotationThePlacementMisses) {
  const std::string dir = slam::test::temp_dir("texture_error_cli");
  write_truth_and_texture(dir);
  // The true path and the estimate in the texture's frame (truth = T (+) estimate), except that
  // the estimate's first pose is 6 degrees off: placing the map by it rotates the whole map.
  std::vector<slam::io::TumPose> gt, est;
  for (int i = 0; i < 200; ++i) {
    const double t = 100.0 + 0.1 * i;
    const CPose2D e(0.2 + 0.013 * i, 0.3 + 0.5 * std::sin(0.03 * i), 0.1);
    gt.push_back({t, mrpt::poses::CPose3D(T + e)});
    const CPose2D written = i == 0 ? CPose2D(e.x(), e.y(), e.phi() + 6.0 * M_PI / 180.0) : e;
    est.push_back({t, mrpt::poses::CPose3D(written)});
  }
  slam::io::write_tum(dir + "/gt.tum", gt, "truth");
  slam::io::write_tum(dir + "/est.tum", est, "estimate");
  std::string out;
  ASSERT_EQ(slam::test::run(std::string(TEXTURE_ERROR_EXE) + " " + dir + "/texture.yaml " + dir +
                                "/truth.yaml --estimate " + dir + "/est.tum --ground-truth " + dir + "/gt.tum",
                            &out),
            0)
      << out;
  EXPECT_LT(field(out, "aligned", "mae"), 6.0) << out;
  EXPECT_GT(field(out, "placed", "mae"), 15.0) << out;
  const auto a = array3(out, "alignment");
  EXPECT_NEAR(a[0], T.x(), 0.01) << out;
  EXPECT_NEAR(a[1], T.y(), 0.01) << out;
  EXPECT_NEAR(a[2], T.phi(), 0.2 * M_PI / 180.0) << out;
  std::filesystem::remove_all(dir);
}

TEST(TextureErrorCli, BadArgumentsExitTwoAndMissingFilesOne) {
  std::string out;
  const std::string exe = TEXTURE_ERROR_EXE;
  EXPECT_EQ(slam::test::run(exe + " only_one.yaml", &out), 2) << out;
  EXPECT_EQ(slam::test::run(exe + " a.yaml b.yaml --estimate e.tum", &out), 2) << out;
  EXPECT_EQ(slam::test::run(exe + " /nonexistent/a.yaml /nonexistent/b.yaml", &out), 1) << out;
  EXPECT_NE(out.find("/nonexistent/a.yaml: cannot open"), std::string::npos) << out;
}
