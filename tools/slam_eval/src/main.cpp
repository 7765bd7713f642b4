// slam_eval: accuracy of an estimated 2-D trajectory.
//
// Usage:
//   slam_eval --estimate EST.tum (--relations FILE | --ground-truth GT.tum)
//             [--tolerance 0.001] [--rpe-delta-m 1.0 | --rpe-delta-s SECONDS]
//             [--json OUT.json]
//
//   --estimate      estimated trajectory, TUM format (t x y z qx qy qz qw);
//                   only x, y and yaw are used.
//   --relations     Kuemmerle et al. 2009 relations file, lines
//                   `timestamp1 timestamp2 x y z roll pitch yaw` (relative pose
//                   from t1 to t2, radians; '#' lines skipped). Each relation's
//                   stamps are matched to the nearest estimate stamp within
//                   --tolerance; relations that do not match are counted as
//                   "unmatched" (not evaluated, never silently dropped).
//                   Error eps = d_ref^-1 (+) (x(t1)^-1 (+) x(t2)).
//   --ground-truth  dense ground truth, TUM format: absolute trajectory error
//                   (after a closed-form SE(2) alignment, and unaligned) and
//                   relative pose error. --relations and --ground-truth may
//                   both be given; at least one is required.
//   --tolerance     stamp matching tolerance in seconds (default 0.001).
//   --frame X,Y,YAW evaluate the frame mounted at (X m, Y m, YAW rad) on the
//                   estimate's body instead of the body (each pose (+) mount):
//                   for references given in a sensor's frame, e.g. the laser's.
//   --rpe-delta-m   RPE pairs are (i, j) with j the first pose whose travelled
//                   ground-truth distance from i is >= this (default 1.0 m);
//   --rpe-delta-s   ... or, if given, whose stamp is >= t_i + this.
//   --json          also write the figures as JSON (atomically).
//
// JSON keys (a "stats" object is {n, mean, std, rmse, median, min, max};
// std is the population standard deviation; figures are null when n == 0):
//   estimate, estimate_poses, tolerance_s, frame: {x, y, yaw},
//   relations: {file, total, evaluated, unmatched, translation_m, rotation_deg,
//               translation_sq_m2, rotation_sq_deg2 (stats each),
//               worst: [{line, t1, t2, translation_m, rotation_deg}] (up to 5, largest first)}
//   ate:       {ground_truth, associated, unassociated,
//               alignment: {x, y, yaw_deg}, aligned_m, unaligned_m,
//               aligned_rot_deg, unaligned_rot_deg}              (stats each)
//   rpe:       {delta, delta_unit ("m"|"s"), pairs, translation_m, rotation_deg}
//
// Exit status: 0 success; 1 bad input (message names file and line) or
// nothing could be evaluated (no relation matched / no pose associated);
// 2 bad command line.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace {

constexpr const char* kUsage =
    "usage: slam_eval --estimate EST.tum (--relations FILE | --ground-truth GT.tum)\n"
    "                 [--tolerance 0.001] [--frame X,Y,YAW] [--rpe-delta-m 1.0 | --rpe-delta-s SECONDS]\n"
    "                 [--json OUT.json]\n";

struct UsageError {
  std::string what;
};

double parse_number(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d))
    throw UsageError{opt + ": '" + v + "' is not a number"};
  return d;
}

/// "X,Y,YAW" -> pose.
mrpt::poses::CPose2D parse_frame(const std::string& opt, const std::string& v) {
  std::vector<double> f;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = v.find(',', start);
    f.push_back(parse_number(opt, v.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (f.size() != 3) throw UsageError{opt + ": '" + v + "' is not X,Y,YAW"};
  return mrpt::poses::CPose2D(f[0], f[1], f[2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string estimate, relations, ground_truth, json;
  double tolerance = 1e-3;
  mrpt::poses::CPose2D frame;
  slam::eval::RpeOptions rpe;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw UsageError{a == "--estimate" || a == "--relations" || a == "--ground-truth" ||
                                                  a == "--tolerance" || a == "--rpe-delta-m" ||
                                                  a == "--rpe-delta-s" || a == "--json" || a == "--frame"
                                              ? a + ": missing value"
                                              : "unknown option '" + a + "'"};
      const std::string v = argv[++i];
      if (a == "--estimate") estimate = v;
      else if (a == "--relations") relations = v;
      else if (a == "--ground-truth") ground_truth = v;
      else if (a == "--json") json = v;
      else if (a == "--frame") frame = parse_frame(a, v);
      else if (a == "--tolerance") {
        tolerance = parse_number(a, v);
        if (tolerance < 0) throw UsageError{"--tolerance must be >= 0"};
      } else if (a == "--rpe-delta-m") {
        rpe.delta_m = parse_number(a, v);
        if (rpe.delta_m <= 0) throw UsageError{"--rpe-delta-m must be > 0"};
      } else if (a == "--rpe-delta-s") {
        rpe.delta_s = parse_number(a, v);
        if (rpe.delta_s <= 0) throw UsageError{"--rpe-delta-s must be > 0"};
      } else {
        throw UsageError{"unknown option '" + a + "'"};
      }
    }
    if (estimate.empty()) throw UsageError{"--estimate is required"};
    if (relations.empty() && ground_truth.empty()) throw UsageError{"give --relations and/or --ground-truth"};
  } catch (const UsageError& e) {
    std::cerr << "slam_eval: " << e.what << "\n" << kUsage;
    return 2;
  }

  try {
    slam::eval::Report report;
    report.estimate_path = estimate;
    report.tolerance = tolerance;
    report.frame = frame;
    const slam::eval::Trajectory2D est = slam::eval::in_frame(slam::eval::read_planar_tum(estimate), frame);
    report.estimate_poses = est.size();
    if (est.empty()) slam::io::fail(estimate, "no poses in the estimate");
    std::string problem;
    std::vector<slam::eval::Relation> rel;
    if (!relations.empty()) {
      rel = slam::eval::read_relations(relations);
      if (rel.empty()) slam::io::fail(relations, "no relations in the file");
      report.has_relations = true;
      report.relations_path = relations;
      report.relations = slam::eval::evaluate_relations(est, rel, tolerance);
      report.relation_list = rel;
      if (report.relations.evaluated == 0)
        problem += "no relation of " + relations + " matched an estimate stamp within " +
                   std::to_string(tolerance) + " s (wrong file pair, or stamps in other units?)\n";
    }
    if (!ground_truth.empty()) {
      const auto gt = slam::eval::read_planar_tum(ground_truth);
      if (gt.empty()) slam::io::fail(ground_truth, "no poses in the ground truth");
      report.has_ground_truth = true;
      report.ground_truth_path = ground_truth;
      report.ate = slam::eval::evaluate_ate(est, gt, tolerance);
      report.rpe = slam::eval::evaluate_rpe(est, gt, tolerance, rpe);
      if (report.ate.associated == 0)
        problem += "no estimate pose has a ground-truth pose within " + std::to_string(tolerance) + " s\n";
    }
    std::cout << slam::eval::format_summary(report);
    if (report.has_relations && report.relations.unmatched > 0) {
      std::cout << "  unmatched relations (first up to 5, file line: t1 t2):";
      for (std::size_t k = 0; k < report.relations.unmatched_index.size() && k < 5; ++k) {
        const auto& r = rel[report.relations.unmatched_index[k]];
        char buf[96];
        std::snprintf(buf, sizeof buf, " %zu: %.6f %.6f;", r.line, r.t1, r.t2);
        std::cout << buf;
      }
      std::cout << "\n";
    }
    if (!json.empty()) {
      slam::io::write_text_file(json, slam::eval::to_json(report));
      std::cout << "\nwrote " << json << "\n";
    }
    if (!problem.empty()) {
      std::cerr << "slam_eval: " << problem;
      return 1;
    }
    return 0;
  } catch (const slam::io::InputError& e) {
    std::cerr << "slam_eval: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "slam_eval: error: " << e.what() << "\n";
    return 1;
  }
}
