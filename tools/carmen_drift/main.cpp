// carmen_drift: replaces the odometry of a CARMEN log whose poses are a
// reference (the Radish "corrected" logs) by the reference's increments
// corrupted with a seeded drift model, and writes the log plus the reference
// trajectory (TUM) for slam_eval.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "drift.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"

namespace {

constexpr const char* kUsage =
    "usage: carmen_drift --in LOG --out OUT.clf[.gz] --reference REF.tum [--json SUMMARY.json]\n"
    "                    [--seed 1] [--scale 0.02] [--rotation-scale -0.03] [--heading-bias-deg 0.3]\n"
    "                    [--noise-xy 0.02] [--noise-theta-deg 0.3] [--restamp auto|never|always]\n"
    "                    [--period 1.0] [--fov-deg 180] [--quiet]\n"
    "  --in              CARMEN log (plain or .gz) whose FLASER poses are the reference\n"
    "  --out             the log with drifted odometry: FLASER poses and one ODOM line per scan\n"
    "  --reference       the reference body pose at each scan stamp (TUM)\n"
    "  --scale           translation booked (1 + scale) times the reference's\n"
    "  --rotation-scale  turns booked (1 + rotation-scale) times the reference's\n"
    "  --heading-bias-deg  systematic heading drift per metre travelled\n"
    "  --noise-xy        m per sqrt(m) travelled (each axis); --noise-theta-deg: deg per sqrt(m)\n"
    "  --restamp         auto: keep increasing stamps, repair a few bad ones, synthesize a broken clock\n"
    "                    (first + i * period); always: synthesize; never: keep\n"
    "  --fov-deg         field of view of the FLASER beams (CARMEN: front 180 deg)\n";

struct UsageError {
  std::string what;
};

double number(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d)) throw UsageError{opt + ": '" + v + "' is not a number"};
  return d;
}

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out, reference, json, restamp_mode = "auto";
  slam::drift::DriftModel model;
  double period = 1.0, fov_deg = 180;
  bool quiet = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (a == "--quiet") {
        quiet = true;
        continue;
      }
      if (i + 1 >= argc) throw UsageError{a.rfind("--", 0) == 0 ? a + ": missing value" : "unknown argument '" + a + "'"};
      const std::string v = argv[++i];
      if (a == "--in") in = v;
      else if (a == "--out") out = v;
      else if (a == "--reference") reference = v;
      else if (a == "--json") json = v;
      else if (a == "--seed") {
        const double s = number(a, v);
        if (s < 0 || s != std::floor(s)) throw UsageError{"--seed must be a non-negative integer"};
        model.seed = static_cast<std::uint64_t>(s);
      } else if (a == "--scale") model.scale = number(a, v);
      else if (a == "--rotation-scale") model.rotation_scale = number(a, v);
      else if (a == "--heading-bias-deg") model.heading_bias = number(a, v) * M_PI / 180;
      else if (a == "--noise-xy") model.noise_xy = number(a, v);
      else if (a == "--noise-theta-deg") model.noise_theta = number(a, v) * M_PI / 180;
      else if (a == "--period") period = number(a, v);
      else if (a == "--fov-deg") fov_deg = number(a, v);
      else if (a == "--restamp") restamp_mode = v;
      else throw UsageError{"unknown option '" + a + "'"};
    }
    if (in.empty() || out.empty() || reference.empty()) throw UsageError{"--in, --out and --reference are required"};
    if (model.noise_xy < 0 || model.noise_theta < 0) throw UsageError{"noise levels must not be negative"};
    if (!(model.scale > -0.5 && model.scale < 0.5)) throw UsageError{"--scale must be in (-0.5, 0.5)"};
    if (!(model.rotation_scale > -0.5 && model.rotation_scale < 0.5)) throw UsageError{"--rotation-scale must be in (-0.5, 0.5)"};
    if (!(period > 0)) throw UsageError{"--period must be positive"};
    if (!(fov_deg > 0 && fov_deg <= 360)) throw UsageError{"--fov-deg must be in (0, 360]"};
    if (restamp_mode != "auto" && restamp_mode != "never" && restamp_mode != "always")
      throw UsageError{"--restamp must be auto, never or always"};
  } catch (const UsageError& e) {
    std::cerr << "carmen_drift: " << e.what << "\n" << kUsage;
    return 2;
  }

  try {
    slam::io::CarmenOptions ro;
    ro.path = in;
    ro.fov_deg = fov_deg;
    slam::io::SensorLog log = slam::io::load_carmen(ro);
    if (!quiet)
      for (const auto& w : log.warnings) std::cerr << "carmen_drift: note: " << w << "\n";
    // The log's poses are the reference; the laser sits at them (offset 0).
    const auto& ref = log.scan_odometry;
    std::vector<double> stamps;
    for (const auto& s : log.scans) stamps.push_back(slam::io::to_seconds(s->timestamp));
    const auto mode = restamp_mode == "auto" ? slam::drift::Restamp::Auto
                      : restamp_mode == "never" ? slam::drift::Restamp::Never : slam::drift::Restamp::Always;
    const auto st = slam::drift::restamp(stamps, mode, period);
    const auto odo = slam::drift::drift_odometry(ref, model);
    const auto sum = slam::drift::summarize(ref, odo);

    slam::io::SensorLog outlog;
    outlog.source = in;
    std::vector<slam::io::TumPose> tum;
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      auto scan = log.scans[i];
      scan->timestamp = slam::io::from_seconds(st.stamps[i]);
      outlog.scans.push_back(scan);
      outlog.scan_odometry.push_back(odo[i]);
      auto m = mrpt::obs::CObservationOdometry::Create();
      m->timestamp = scan->timestamp;
      m->odometry = odo[i];
      m->hasVelocities = true;
      if (i > 0) {
        const double dt = st.stamps[i] - st.stamps[i - 1];
        const auto d = odo[i] - odo[i - 1];
        if (dt > 0) m->velocityLocal = mrpt::math::TTwist2D(d.x() / dt, 0, d.phi() / dt);
      }
      outlog.odometry.push_back(m);
      tum.push_back({st.stamps[i], mrpt::poses::CPose3D(ref[i])});
    }
    slam::io::CarmenWriteOptions wo;
    wo.hostname = "carmen_drift";
    wo.header = {"carmen_drift: " + in + " with its reference poses replaced by drifted odometry (FLASER poses, one ODOM per scan)",
                 "drift: seed " + std::to_string(model.seed) + ", scale " + fmt(model.scale, 4) + ", rotation_scale " +
                     fmt(model.rotation_scale, 4) + ", heading_bias " + fmt(model.heading_bias * 180 / M_PI, 4) +
                     " deg/m, noise_xy " + fmt(model.noise_xy, 4) + " m/sqrt(m), noise_theta " +
                     fmt(model.noise_theta * 180 / M_PI, 4) + " deg/sqrt(m)",
                 "stamps: " + st.how + (st.how == "synthesized" ? " (" + fmt(period) + " s apart; the log's clock is unusable)" : ""),
                 "reference: " + reference};
    slam::io::write_carmen(out, outlog, wo);
    slam::io::write_tum(reference, tum, "reference poses of " + in + " (the log's corrected FLASER poses)");
    const double duration = st.stamps.empty() ? 0 : st.stamps.back() - st.stamps.front();
    if (!json.empty()) {
      std::string j = "{\n";
      j += "  \"input\": \"" + in + "\",\n  \"output\": \"" + out + "\",\n  \"reference\": \"" + reference + "\",\n";
      j += "  \"scans\": " + std::to_string(log.scans.size()) + ",\n  \"stamps\": \"" + st.how + "\",\n";
      j += "  \"duration_s\": " + fmt(duration, 6) + ",\n  \"path_length_m\": " + fmt(sum.path_length, 3) + ",\n";
      j += "  \"dead_reckoning_final_error_m\": " + fmt(sum.final_error, 3) + ",\n";
      j += "  \"dead_reckoning_max_error_m\": " + fmt(sum.max_error, 3) + ",\n";
      j += "  \"dead_reckoning_final_heading_error_deg\": " + fmt(sum.final_heading_error * 180 / M_PI, 3) + ",\n";
      j += "  \"seed\": " + std::to_string(model.seed) + "\n}\n";
      slam::io::write_text_file(json, j);
    }
    if (!quiet)
      std::cerr << "carmen_drift: " << in << ": " << log.scans.size() << " scans, " << fmt(sum.path_length, 1)
                << " m, stamps " << st.how << "; dead reckoning ends " << fmt(sum.final_error, 2) << " m off (max "
                << fmt(sum.max_error, 2) << " m, heading " << fmt(sum.final_heading_error * 180 / M_PI, 1)
                << " deg) -> " << out << ", " << reference << "\n";
    return 0;
  } catch (const slam::io::InputError& e) {
    std::cerr << "carmen_drift: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "carmen_drift: error: " << e.what() << "\n";
    return 1;
  }
}
