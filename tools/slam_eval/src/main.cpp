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
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "slam/config/command_line.hpp"
#include "slam/eval/report.hpp"
#include "slam/io/error.hpp"

namespace {

/// "X,Y,YAW" -> pose; empty when the text is not three numbers.
std::optional<mrpt::poses::CPose2D> parse_frame(const std::string& v) {
  std::vector<double> f;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = v.find(',', start);
    std::string part = v.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!slam::config::number()(part).empty()) return std::nullopt;
    f.push_back(std::stod(part));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (f.size() != 3) return std::nullopt;
  return mrpt::poses::CPose2D(f[0], f[1], f[2]);
}

struct Arguments {
  std::string estimate, relations, ground_truth, json, frame_text;
  double tolerance = 1e-3;
  mrpt::poses::CPose2D frame;
  slam::eval::RpeOptions rpe;
};

void add_options(CLI::App& cli, Arguments& a) {
  cli.add_option("--estimate", a.estimate, "Estimated trajectory, TUM format (only x, y and yaw are used)")->required();
  cli.add_option("--relations", a.relations, "Kuemmerle et al. 2009 relations file (t1 t2 x y z roll pitch yaw)");
  cli.add_option("--ground-truth", a.ground_truth, "Dense ground truth, TUM format: ATE (SE(2)-aligned and not) and RPE");
  cli.add_option("--tolerance", a.tolerance, "Stamp matching tolerance, s")
      ->check(slam::config::number())
      ->capture_default_str();
  cli.add_option("--frame", a.frame_text,
                 "X,Y,YAW: evaluate the frame mounted there on the estimate's body (e.g. the laser's)");
  cli.add_option("--rpe-delta-m", a.rpe.delta_m, "RPE pairs (i, j): j the first pose >= this far along")
      ->check(slam::config::positive_number())
      ->capture_default_str();
  cli.add_option("--rpe-delta-s", a.rpe.delta_s, "... or, if given, the first pose >= this much later, s")
      ->check(slam::config::positive_number());
  cli.add_option("--json", a.json, "Also write the figures as JSON (atomically)");
  cli.footer("Exit status: 0 success; 1 bad input (the message names file and line) or nothing could be evaluated;\n"
             "2 bad command line.");
}

/// The checks CLI11 cannot express; empty when the arguments are fine.
std::string check(Arguments& a) {
  if (!a.frame_text.empty()) {
    const auto f = parse_frame(a.frame_text);
    if (!f) return "--frame: '" + a.frame_text + "' is not X,Y,YAW";
    a.frame = *f;
  }
  if (a.tolerance < 0) return "--tolerance must be >= 0";
  if (a.relations.empty() && a.ground_truth.empty()) return "give --relations and/or --ground-truth";
  return {};
}

/// Fills the report's figures; returns what could not be evaluated (empty: all).
std::string evaluate(const Arguments& a, slam::eval::Report& report) {
  report.estimate_path = a.estimate;
  report.tolerance = a.tolerance;
  report.frame = a.frame;
  const slam::eval::Trajectory2D est = slam::eval::in_frame(slam::eval::read_planar_tum(a.estimate), a.frame);
  report.estimate_poses = est.size();
  if (est.empty()) slam::io::fail(a.estimate, "no poses in the estimate");
  std::string problem;
  if (!a.relations.empty()) {
    report.relation_list = slam::eval::read_relations(a.relations);
    if (report.relation_list.empty()) slam::io::fail(a.relations, "no relations in the file");
    report.has_relations = true;
    report.relations_path = a.relations;
    report.relations = slam::eval::evaluate_relations(est, report.relation_list, a.tolerance);
    if (report.relations.evaluated == 0)
      problem += "no relation of " + a.relations + " matched an estimate stamp within " +
                 std::to_string(a.tolerance) + " s (wrong file pair, or stamps in other units?)\n";
  }
  if (!a.ground_truth.empty()) {
    const auto gt = slam::eval::read_planar_tum(a.ground_truth);
    if (gt.empty()) slam::io::fail(a.ground_truth, "no poses in the ground truth");
    report.has_ground_truth = true;
    report.ground_truth_path = a.ground_truth;
    report.ate = slam::eval::evaluate_ate(est, gt, a.tolerance);
    report.rpe = slam::eval::evaluate_rpe(est, gt, a.tolerance, a.rpe);
    if (report.ate.associated == 0)
      problem += "no estimate pose has a ground-truth pose within " + std::to_string(a.tolerance) + " s\n";
  }
  return problem;
}

void print_unmatched(const slam::eval::Report& report) {
  if (!report.has_relations || report.relations.unmatched == 0) return;
  std::cout << "  unmatched relations (first up to 5, file line: t1 t2):";
  for (std::size_t k = 0; k < report.relations.unmatched_index.size() && k < 5; ++k) {
    const auto& r = report.relation_list[report.relations.unmatched_index[k]];
    char buf[96];
    std::snprintf(buf, sizeof buf, " %zu: %.6f %.6f;", r.line, r.t1, r.t2);
    std::cout << buf;
  }
  std::cout << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  CLI::App cli{"slam_eval: accuracy of an estimated 2-D trajectory (Kuemmerle relations, ATE, RPE).", "slam_eval"};
  add_options(cli, args);
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (const auto problem = check(args); !problem.empty()) return slam::config::command_line_error(cli, problem);
  try {
    slam::eval::Report report;
    const std::string problem = evaluate(args, report);
    std::cout << slam::eval::format_summary(report);
    print_unmatched(report);
    if (!args.json.empty()) {
      slam::io::write_json_file(args.json, slam::eval::to_json(report));
      std::cout << "\nwrote " << args.json << "\n";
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
