// carmen_drift: replaces the odometry of a CARMEN log whose poses are a
// reference (the Radish "corrected" logs) by the reference's increments
// corrupted with a seeded drift model, and writes the log plus the reference
// trajectory (TUM) for slam_eval.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "drift.hpp"
#include "slam/config/command_line.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/tum.hpp"

namespace {

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

struct Arguments {
  std::string in, out, reference, json, restamp_mode = "auto";
  slam::drift::DriftModel model;
  double period = 1.0, fov_deg = 180;
  bool quiet = false;
};

void add_options(CLI::App& cli, Arguments& a) {
  const auto& number = slam::config::number();
  cli.add_option("--in", a.in, "CARMEN log (plain or .gz) whose FLASER poses are the reference")->required();
  cli.add_option("--out", a.out, "The log with drifted odometry: FLASER poses and one ODOM line per scan")->required();
  cli.add_option("--reference", a.reference, "The reference body pose at each scan stamp (TUM)")->required();
  cli.add_option("--json", a.json, "Also write a summary as JSON");
  cli.add_option("--seed", a.model.seed, "Seed of the drift's noise")->check(slam::config::whole_number(0))->capture_default_str();
  cli.add_option("--scale", a.model.scale, "Translation booked (1 + scale) times the reference's, in (-0.5, 0.5)")
      ->check(number)->capture_default_str();
  cli.add_option("--rotation-scale", a.model.rotation_scale, "Turns booked (1 + rotation-scale) times the reference's, in (-0.5, 0.5)")
      ->check(number)->capture_default_str();
  // Degrees on the command line, radians in the model (converted only when given).
  cli.add_option_function<double>("--heading-bias-deg", [&a](double d) { a.model.heading_bias = d * M_PI / 180; },
                                  "Systematic heading drift per metre travelled, deg (default 0.29)")
      ->check(number);
  cli.add_option("--noise-xy", a.model.noise_xy, "m per sqrt(m) travelled (each axis)")->check(number)->capture_default_str();
  cli.add_option_function<double>("--noise-theta-deg", [&a](double d) { a.model.noise_theta = d * M_PI / 180; },
                                  "deg per sqrt(m) travelled (default 0.29)")
      ->check(number);
  cli.add_option("--restamp", a.restamp_mode,
                 "auto: keep increasing stamps, repair a few bad ones, synthesize a broken clock (first + i * period); "
                 "always: synthesize; never: keep")
      ->check(CLI::IsMember({"auto", "never", "always"}))
      ->capture_default_str();
  cli.add_option("--period", a.period, "s between synthesized stamps")->check(slam::config::positive_number())->capture_default_str();
  cli.add_option("--fov-deg", a.fov_deg, "Field of view of the FLASER beams (CARMEN: front 180 deg), in (0, 360]")
      ->check(number)->capture_default_str();
  cli.add_flag("--quiet", a.quiet, "No notes or summary on stderr");
}

/// The checks CLI11 cannot express; empty when the arguments are fine.
std::string check(const Arguments& a) {
  if (a.model.noise_xy < 0 || a.model.noise_theta < 0) return "noise levels must not be negative";
  if (!(a.model.scale > -0.5 && a.model.scale < 0.5)) return "--scale must be in (-0.5, 0.5)";
  if (!(a.model.rotation_scale > -0.5 && a.model.rotation_scale < 0.5)) return "--rotation-scale must be in (-0.5, 0.5)";
  if (!(a.fov_deg > 0 && a.fov_deg <= 360)) return "--fov-deg must be in (0, 360]";
  return {};
}

/// The log with its poses replaced: FLASER poses and one ODOM line per scan
/// (with the velocity between scans), stamped `stamps`.
slam::io::SensorLog drifted_log(const slam::io::SensorLog& log, const std::vector<mrpt::poses::CPose2D>& odo,
                                const std::vector<double>& stamps) {
  slam::io::SensorLog out;
  out.source = log.source;
  for (std::size_t i = 0; i < log.scans.size(); ++i) {
    auto scan = log.scans[i];
    scan->timestamp = slam::io::from_seconds(stamps[i]);
    out.scans.push_back(scan);
    out.scan_odometry.push_back(odo[i]);
    auto m = mrpt::obs::CObservationOdometry::Create();
    m->timestamp = scan->timestamp;
    m->odometry = odo[i];
    m->hasVelocities = true;
    if (i > 0) {
      const double dt = stamps[i] - stamps[i - 1];
      const auto d = odo[i] - odo[i - 1];
      if (dt > 0) m->velocityLocal = mrpt::math::TTwist2D(d.x() / dt, 0, d.phi() / dt);
    }
    out.odometry.push_back(m);
  }
  return out;
}

std::vector<std::string> log_header(const Arguments& a, const slam::drift::RestampResult& st) {
  const auto& m = a.model;
  return {"carmen_drift: " + a.in + " with its reference poses replaced by drifted odometry (FLASER poses, one ODOM per scan)",
          "drift: seed " + std::to_string(m.seed) + ", scale " + fmt(m.scale, 4) + ", rotation_scale " +
              fmt(m.rotation_scale, 4) + ", heading_bias " + fmt(m.heading_bias * 180 / M_PI, 4) + " deg/m, noise_xy " +
              fmt(m.noise_xy, 4) + " m/sqrt(m), noise_theta " + fmt(m.noise_theta * 180 / M_PI, 4) + " deg/sqrt(m)",
          "stamps: " + st.how + (st.how == "synthesized" ? " (" + fmt(a.period) + " s apart; the log's clock is unusable)" : ""),
          "reference: " + a.reference};
}

slam::io::Json summary_json(const Arguments& a, std::size_t scans, const slam::drift::RestampResult& st,
                            const slam::drift::DriftSummary& sum) {
  const double duration = st.stamps.empty() ? 0 : st.stamps.back() - st.stamps.front();
  return {{"input", a.in},
          {"output", a.out},
          {"reference", a.reference},
          {"scans", scans},
          {"stamps", st.how},
          {"duration_s", duration},
          {"path_length_m", sum.path_length},
          {"dead_reckoning_final_error_m", sum.final_error},
          {"dead_reckoning_max_error_m", sum.max_error},
          {"dead_reckoning_final_heading_error_deg", sum.final_heading_error * 180 / M_PI},
          {"seed", a.model.seed}};
}

void run(const Arguments& a) {
  slam::io::CarmenOptions ro;
  ro.path = a.in;
  ro.fov_deg = a.fov_deg;
  const slam::io::SensorLog log = slam::io::load_carmen(ro);
  if (!a.quiet)
    for (const auto& w : log.warnings) std::cerr << "carmen_drift: note: " << w << "\n";
  // The log's poses are the reference; the laser sits at them (offset 0).
  const auto& ref = log.scan_odometry;
  std::vector<double> stamps;
  for (const auto& s : log.scans) stamps.push_back(slam::io::to_seconds(s->timestamp));
  const auto mode = a.restamp_mode == "auto"    ? slam::drift::Restamp::Auto
                    : a.restamp_mode == "never" ? slam::drift::Restamp::Never
                                                : slam::drift::Restamp::Always;
  const auto st = slam::drift::restamp(stamps, mode, a.period);
  const auto odo = slam::drift::drift_odometry(ref, a.model);
  const auto sum = slam::drift::summarize(ref, odo);
  std::vector<slam::io::TumPose> tum;
  for (std::size_t i = 0; i < log.scans.size(); ++i) tum.push_back({st.stamps[i], mrpt::poses::CPose3D(ref[i])});
  slam::io::CarmenWriteOptions wo;
  wo.hostname = "carmen_drift";
  wo.header = log_header(a, st);
  slam::io::write_carmen(a.out, drifted_log(log, odo, st.stamps), wo);
  slam::io::write_tum(a.reference, tum, "reference poses of " + a.in + " (the log's corrected FLASER poses)");
  if (!a.json.empty()) slam::io::write_json_file(a.json, summary_json(a, log.scans.size(), st, sum));
  if (!a.quiet)
    std::cerr << "carmen_drift: " << a.in << ": " << log.scans.size() << " scans, " << fmt(sum.path_length, 1)
              << " m, stamps " << st.how << "; dead reckoning ends " << fmt(sum.final_error, 2) << " m off (max "
              << fmt(sum.max_error, 2) << " m, heading " << fmt(sum.final_heading_error * 180 / M_PI, 1)
              << " deg) -> " << a.out << ", " << a.reference << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  CLI::App cli{"carmen_drift: replaces the odometry of a CARMEN log whose poses are a reference (the Radish "
               "\"corrected\" logs) by the reference's increments corrupted with a seeded drift model, and writes "
               "the log plus the reference trajectory (TUM) for slam_eval.",
               "carmen_drift"};
  add_options(cli, args);
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (const auto problem = check(args); !problem.empty()) return slam::config::command_line_error(cli, problem);
  try {
    run(args);
    return 0;
  } catch (const slam::io::InputError& e) {
    std::cerr << "carmen_drift: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "carmen_drift: error: " << e.what() << "\n";
    return 1;
  }
}
