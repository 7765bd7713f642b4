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

#include "slam/eval/trajectory_eval.hpp"
#include "texture_score.hpp"

namespace {

constexpr const char* kUsage =
    "usage: texture_error TEXTURE.yaml TRUTH.yaml [--max-shift M] [--region X0 Y0 X1 Y1]\n"
    "                     [--frame X Y YAW | --estimate EST.tum --ground-truth GT.tum] [--error-image PNG]\n"
    "                     [--floor OCC.yaml]\n";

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

using Json = nlohmann::ordered_json;  // the project's one JSON writer; NaN is written as null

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

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  slam::bench::ScoreOptions options;
  mrpt::poses::CPose2D frame;
  std::string estimate_path, truth_path, error_image_path, floor_path;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> double {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return std::stod(argv[++i]);
      };
      auto next_str = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--max-shift") {
        options.max_shift = next();
      } else if (a == "--region") {
        options.region = true;
        options.x0 = next(), options.y0 = next(), options.x1 = next(), options.y1 = next();
      } else if (a == "--frame") {
        const double x = next(), y = next(), yaw = next();
        frame = mrpt::poses::CPose2D(x, y, yaw);
      } else if (a == "--estimate") {
        estimate_path = next_str();
      } else if (a == "--floor") {
        floor_path = next_str();
      } else if (a == "--error-image") {
        error_image_path = next_str();
      } else if (a == "--ground-truth") {
        truth_path = next_str();
      } else if (!a.empty() && a[0] == '-') {
        throw std::invalid_argument("unknown option " + a);
      } else {
        pos.push_back(a);
      }
    }
    if (pos.size() != 2) throw std::invalid_argument("expected TEXTURE.yaml and TRUTH.yaml");
    if (estimate_path.empty() != truth_path.empty())
      throw std::invalid_argument("--estimate and --ground-truth go together");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "texture_error: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    const auto tex = slam::bench::read_map_image(pos[0]);
    const auto truth = slam::bench::read_map_image(pos[1]);
    slam::bench::MapImage floor;
    if (!floor_path.empty()) {
      floor = slam::bench::read_map_image(floor_path);
      options.floor = &floor;
    }
    Json out;
    cv::Mat err;
    if (!estimate_path.empty()) {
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
    } else {
      out["placed"] = to_json(slam::bench::score_texture(tex, truth, frame, options, &err), tex.resolution);
      out["frame"] = pose_json(frame);
    }
    if (!error_image_path.empty()) write_error_image(error_image_path, err);
    std::printf("%s\n", out.dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "texture_error: %s\n", e.what());
    return 1;
  }
  return 0;
}
