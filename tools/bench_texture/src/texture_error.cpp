// texture_error: colour error of a texture map (slam_app's texture.yaml + RGBA
// texture.png) against the simulator's true floor colour
// (ground_truth/floor_texture.yaml + .png), over the cells the texture covers.
//
// usage: texture_error TEXTURE.yaml TRUTH.yaml [--max-shift M] [--region X0 Y0 X1 Y1]
//                      [--frame X Y YAW | --estimate EST.tum --ground-truth GT.tum]
//
//   --frame X Y YAW  pose of the texture's frame in the truth's frame (default 0 0 0,
//                    right for a texture made with ground-truth poses)
//   --estimate/--ground-truth  the trajectory the texture was made with and the true
//                    one (TUM). Then the texture is scored twice:
//                    "placed": in the frame the run defines (the estimate's first
//                    pose put on the true pose at that stamp), as a user would overlay it;
//                    "aligned": moved by the SE(2) transform that best aligns the
//                    estimate with the truth, the same transform as slam_eval's ATE,
//                    so a small rotation of the whole map does not count as colour error.
//   --max-shift M    also find the best-aligning shift within +-M metres (default 0.15)
//   --error-image PNG  per-cell error of the last placement scored (aligned if given), as a
//                    heat map in the texture's grid: black 0, white >= 64; grey where not compared
//   --floor OCC.yaml the true occupancy map (ground_truth/occupancy.yaml): compare only cells on
//                    its free floor; "off_floor" counts painted cells elsewhere (walls, beyond walls)
//   --region ...     compare only cells whose centre lies in this rectangle (truth frame)
//                    and report the fraction of its cells the texture covers
//
// Prints one JSON object: {"placed": SCORE, "aligned": SCORE (with --estimate),
// "frame": [x, y, yaw], "alignment": [x, y, yaw], "ate_m": {aligned_mean, aligned_max,
// unaligned_mean}}; SCORE = {cells, cells_compared, mae_rgb, mae, best_shift_m,
// best_shift_cells, mae_at_best_shift[, coverage]}. Exit 1 on bad input, 2 on a bad command line.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "slam/config/command_line.hpp"
#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/json_file.hpp"
#include "texture_score.hpp"

namespace {

void write_error_image(const std::string& path, const cv::Mat& err) {
  cv::Mat u8(err.rows, err.cols, CV_8U), out;
  for (int r = 0; r < err.rows; ++r)
    for (int c = 0; c < err.cols; ++c) {
      const float e = err.at<float>(r, c);
      u8.at<std::uint8_t>(r, c) = std::isnan(e) ? 0 : static_cast<std::uint8_t>(std::min(255.0f, 4.0f * e));
    }
  cv::applyColorMap(u8, out, cv::COLORMAP_INFERNO);
  for (int r = 0; r < err.rows; ++r)
    for (int c = 0; c < err.cols; ++c)
      if (std::isnan(err.at<float>(r, c))) out.at<cv::Vec3b>(r, c) = cv::Vec3b(200, 200, 200);
  if (!cv::imwrite(path, out)) throw std::runtime_error(path + ": cannot write");
}

using slam::io::Json;

Json to_json(const slam::bench::Score& s, double resolution) {
  Json o = {{"cells", s.cells},
            {"cells_compared", s.compared},
            {"mae_rgb", {s.mae_rgb[0], s.mae_rgb[1], s.mae_rgb[2]}},
            {"mae", s.mae},
            {"best_shift_m", {s.best_shift_x, s.best_shift_y}},
            {"best_shift_cells", std::hypot(s.best_shift_x, s.best_shift_y) / resolution},
            {"mae_at_best_shift", s.mae_at_best_shift}};
  if (s.coverage >= 0) o["coverage"] = s.coverage;
  o["off_floor"] = s.off_floor;
  return o;
}

Json pose_json(const mrpt::poses::CPose2D& p) { return {p.x(), p.y(), p.phi()}; }

/// The scores of the texture at `texture_path` against the truth, placed by
/// `frame`, or (with an estimate) by the run's frame and by the ATE alignment.
Json score(const std::string& texture_path, const std::string& truth_map_path, const std::string& floor_path,
           const std::string& estimate_path, const std::string& truth_path, mrpt::poses::CPose2D frame,
           slam::bench::ScoreOptions options, cv::Mat& err) {
  const auto tex = slam::bench::read_map_image(texture_path);
  const auto truth = slam::bench::read_map_image(truth_map_path);
  slam::bench::MapImage floor;
  if (!floor_path.empty()) {
    floor = slam::bench::read_map_image(floor_path);
    options.floor = &floor;
  }
  Json out;
  if (estimate_path.empty()) {
    out["placed"] = to_json(slam::bench::score_texture(tex, truth, frame, options, &err), tex.resolution);
    out["frame"] = pose_json(frame);
    return out;
  }
  const auto est = slam::eval::sort_by_stamp(slam::eval::read_planar_tum(estimate_path));
  const auto gt = slam::eval::sort_by_stamp(slam::eval::read_planar_tum(truth_path));
  const auto ate = slam::eval::evaluate_ate(est, gt, 1e-3);
  if (ate.associated == 0) throw std::runtime_error(estimate_path + ": no pose matches a ground-truth stamp");
  // The run's own frame: the estimate's first associated pose sits on the true pose at that stamp.
  const auto a = slam::eval::associate(est, gt, 1e-3);
  const auto& e0 = a.estimate.front().pose;
  const double c = std::cos(e0.phi()), sn = std::sin(e0.phi());
  const mrpt::poses::CPose2D e0_inverse(-c * e0.x() - sn * e0.y(), sn * e0.x() - c * e0.y(), -e0.phi());
  frame = a.ground_truth.front().pose + e0_inverse;
  out["placed"] = to_json(slam::bench::score_texture(tex, truth, frame, options), tex.resolution);
  out["aligned"] = to_json(slam::bench::score_texture(tex, truth, ate.alignment, options, &err), tex.resolution);
  out["frame"] = pose_json(frame);
  out["alignment"] = pose_json(ate.alignment);
  out["ate_m"] = {{"aligned_mean", ate.aligned.mean},
                  {"aligned_rmse", ate.aligned.rmse},
                  {"aligned_max", ate.aligned.max},
                  {"unaligned_mean", ate.unaligned.mean},
                  {"aligned_rot_deg_mean", ate.aligned_rot_deg.mean}};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  slam::bench::ScoreOptions options;
  mrpt::poses::CPose2D frame;
  std::string estimate_path, truth_path, error_image_path, floor_path;
  std::vector<double> region, frame_xyyaw;
  CLI::App cli{"texture_error: colour error of a texture map against the simulator's true floor colour; prints one "
               "JSON object (see the source's head comment).",
               "texture_error"};
  const auto& number = slam::config::number();
  cli.add_option("textures", pos, "TEXTURE.yaml TRUTH.yaml")->required()->expected(2);
  cli.add_option("--max-shift", options.max_shift, "Also find the best-aligning shift within +-M metres")
      ->check(number)
      ->capture_default_str();
  cli.add_option("--region", region, "X0 Y0 X1 Y1: compare only cells whose centre lies here (truth frame)")
      ->expected(4)
      ->check(number);
  auto* frame_option = cli.add_option("--frame", frame_xyyaw, "X Y YAW: pose of the texture's frame in the truth's frame")
                           ->expected(3)
                           ->check(number);
  auto* estimate = cli.add_option("--estimate", estimate_path, "The trajectory the texture was made with (TUM)");
  auto* truth = cli.add_option("--ground-truth", truth_path, "The true trajectory (TUM)");
  estimate->needs(truth)->excludes(frame_option);
  truth->needs(estimate);
  cli.add_option("--error-image", error_image_path, "Per-cell error of the last placement scored, as a heat map");
  cli.add_option("--floor", floor_path, "The true occupancy map: compare only cells on its free floor");
  cli.footer("Exit 1 on bad input, 2 on a bad command line.");
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (!region.empty()) {
    options.region = true;
    options.x0 = region[0], options.y0 = region[1], options.x1 = region[2], options.y1 = region[3];
  }
  if (!frame_xyyaw.empty()) frame = mrpt::poses::CPose2D(frame_xyyaw[0], frame_xyyaw[1], frame_xyyaw[2]);
  try {
    cv::Mat err;
    const Json out = score(pos[0], pos[1], floor_path, estimate_path, truth_path, frame, options, err);
    if (!error_image_path.empty()) write_error_image(error_image_path, err);
    std::fputs(slam::io::json_text(out).c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "texture_error: %s\n", e.what());
    return 1;
  }
  return 0;
}
