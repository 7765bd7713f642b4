#include "slam/pipeline/pipeline.hpp"

#include <sys/resource.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "initial_map.hpp"
#include "localize_stage.hpp"
#include "map_outputs.hpp"
#include "refine_stage.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"
#include "slam/io/format_detect.hpp"
#include "slam/io/output_folder.hpp"
#include "slam/io/tum.hpp"
#include "slam/pipeline/recording.hpp"
#include "slam_stage.hpp"
#include "texture_stage.hpp"
#include "trajectory_output.hpp"

namespace slam::pipeline {
namespace {

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

/// The estimate through the stages, and what they report.
struct Run {
  std::vector<odometry::TimedPose> estimate;
  Json stages, slam, refine, texture, localization;
  bool have_map = false;
  io::GeoRef map_geo;
  std::vector<std::uint8_t> map_cells;  ///< map.pgm's pixels (the texture paints only free cells)
};

void warn(const Config& c, Recording& rec, const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) {
    if (!c.quiet) std::cerr << "warning: " << w << "\n";
    rec.log.warnings.push_back(w);
  }
}

/// Localization on a saved map ([localize] map) instead of SLAM.
void localize_on_map(const Config& c, Recording& rec, const RunContext& ctx, Run& run) {
  if (rec.log.scans.empty()) io::fail(rec.log.source, "no laser scans to localize");
  auto loc = run_localize_stage(c.localize, c.motion_noise, c.slam.filter.map.resolution, rec.log,
                                rec.dead_reckoning, ctx);
  run.estimate = std::move(loc.trajectory);
  run.stages["localize_s"] = loc.seconds;
  warn(c, rec, loc.warnings);
  run.localization = std::move(loc.summary);
  run.have_map = true, run.map_geo = loc.map_geo;
}

/// The filter over the scans, then the pose graph and the map rebuilt on it.
void estimate_trajectory(const Config& c, Recording& rec, const RunContext& ctx, Run& run) {
  const auto& log = rec.log;
  run.estimate = rec.dead_reckoning;  // replaced by the stages that run
  const bool with_lidar = c.input.use_lidar && !log.scans.empty();
  if (!c.localize.map.empty()) return localize_on_map(c, rec, ctx, run);
  // [slam] initial_map: the filter continues a saved map, from where the log starts in it.
  std::optional<InitialMap> initial;
  if (c.slam.enabled && with_lidar && !c.slam.initial_map.empty()) {
    std::vector<std::string> ws;
    initial = load_initial_map(c.slam.initial_map, c.slam.initial_pose, c.slam.filter.map, c.localize, c.motion_noise,
                               log, rec.dead_reckoning, ws);
    warn(c, rec, ws);
    run.stages["initial_map_s"] = initial->seconds;
    if (!c.quiet)
      std::cerr << "continuing " << c.slam.initial_map << " from " << initial->pose << " (" << initial->found_by
                << ")\n";
  }
  if (c.slam.enabled && with_lidar) {
    auto slam = run_slam_stage(c.slam, c.motion_noise, log, rec.dead_reckoning, ctx, initial ? &*initial : nullptr);
    run.estimate = std::move(slam.trajectory);
    // Stopped early, the estimate covers the scans processed: so does the odometry beside it.
    if (ctx.stopped() && rec.dead_reckoning.size() > run.estimate.size()) rec.dead_reckoning.resize(run.estimate.size());
    run.stages["slam_s"] = slam.seconds;
    run.slam = std::move(slam.summary);
    run.have_map = true, run.map_geo = slam.map_geo, run.map_cells = std::move(slam.map_cells);
  } else if (c.slam.enabled) {
    warn(c, rec, {std::string(c.input.use_lidar ? "the log has no lidar scans" : "[input] use_lidar = false") +
                  ": no SLAM, the estimate is dead reckoning; not written: map.png, map.pgm, map.yaml, "
                  "map.gridmap, trajectory_online.tum" + (c.slam.snapshot_every > 0 ? ", snapshots/" : "")});
  }
  const bool one_pose_per_scan = run.estimate.size() == log.scans.size() && rec.dead_reckoning.size() == log.scans.size();
  const bool run_slam = c.slam.enabled && with_lidar;
  if (c.refine.enabled && !(run_slam && !ctx.stopped() && one_pose_per_scan)) {
    const char* why = !run_slam        ? "no SLAM stage"
                      : ctx.stopped() ? "interrupted"
                                      : "the odometry does not cover every scan";
    warn(c, rec, {std::string("[refine] enabled but not run (") + why +
                  "); not written: trajectory_filter.tum; the estimate is the " +
                  (run_slam ? "filter's" : "dead reckoning")});
  }
  if (!run_slam || !c.refine.enabled || ctx.stopped() || !one_pose_per_scan) return;
  io::write_tum(ctx.dir + "/trajectory_filter.tum", to_tum(run.estimate), "the filter's best particle, before refinement");
  auto refined = run_refine_stage(c.refine, c.slam.filter, log, run.estimate, rec.dead_reckoning, ctx,
                                  initial ? &initial->map : nullptr);
  run.estimate = std::move(refined.trajectory);
  run.stages["refine_s"] = refined.seconds;
  run.stages["refined_map_s"] = refined.map_seconds;
  run.refine = std::move(refined.summary);
  run.have_map = true, run.map_geo = refined.map_geo, run.map_cells = std::move(refined.map_cells);
}

Json summary(const Config& c, const Recording& rec, const Run& run, bool interrupted, double total_s) {
  const auto& log = rec.log;
  const auto& end = run.estimate.back().pose;
  Json j;
  j["input"] = {{"format", c.input.format}, {"path", c.input.path}, {"dataset", c.input.dataset}};
  j["counts"] = {{"encoder_samples", log.encoders.size()}, {"imu_samples", log.imu.size()},
                 {"scans", log.scans.size()},             {"odometry_samples", log.odometry.size()},
                 {"rgbd_frames", log.rgbd.size()},        {"poses_written", run.estimate.size()},
                 {"imu_fallback_steps", rec.imu_fallback}};
  j["interrupted"] = interrupted;
  j["path_length_m"] = rec.path_length;
  j["final_pose"] = {end.x(), end.y(), end.phi()};
  j["warnings"] = log.warnings;
  j["stages"] = run.stages;
  if (!run.texture.is_null()) j["texture"] = run.texture;
  if (!run.slam.is_null()) j["slam"] = run.slam;
  if (!run.refine.is_null()) j["refine"] = run.refine;
  if (!run.localization.is_null()) j["localization"] = run.localization;
  j["total_s"] = total_s;
  j["peak_rss_mib"] = peak_rss_mib();
  return j;
}

}  // namespace

void Pipeline::run(const std::atomic<bool>* stop) {
  // The output folder is checked before any work; the run writes into its
  // staging folder, which replaces the previous outputs as a set at the end.
  io::OutputFolder output(config_.output.dir);
  try {
    run_into(output, stop);
  } catch (const io::InputError& e) {
    // Name the output file where it was going, not where it was staged.
    std::string m = e.what();
    const std::string& staged = output.staging();
    for (std::size_t p; (p = m.find(staged)) != std::string::npos;) m.replace(p, staged.size(), output.dir());
    throw io::InputError(m);
  }
}

void Pipeline::run_into(io::OutputFolder& output, const std::atomic<bool>* stop) {
  Config c = config_;
  if (c.input.format == "auto") {
    c.input.format = io::detect_format(c.input.path);
    if (c.input.format == "ece276a") c.input.dataset = io::detect_ece276a_dataset(c.input.path, c.input.dataset);
  }
  const bool localize = !c.localize.map.empty();
  if (localize && !c.slam.initial_map.empty())
    throw std::runtime_error("[localize] map and [slam] initial_map exclude each other: localize on a map, or continue it");
  if ((localize || !c.slam.initial_map.empty()) && !c.input.use_lidar)
    throw std::runtime_error(std::string(localize ? "[localize] map" : "[slam] initial_map") +
                             " needs the lidar ([input] use_lidar = true)");
  const auto t_start = Clock::now();
  const RunContext ctx{output.staging(), c.quiet, stop};
  Recording rec = load_recording(c, stop);
  if (output.stale_removed() > 0)
    rec.log.warnings.push_back(c.output.dir + ": removed " + std::to_string(output.stale_removed()) +
                               " temporary files or folders that a killed run left behind");
  Run run;
  run.stages["load_s"] = rec.load_seconds;
  run.stages["odometry_s"] = rec.odometry_seconds;
  // Warnings go to stderr as they arise (warn), and all of them into summary.json.
  if (!c.quiet)
    for (const auto& w : rec.log.warnings) std::cerr << "warning: " << w << "\n";
  estimate_trajectory(c, rec, ctx, run);

  auto t0 = Clock::now();
  const std::string dir = ctx.dir + "/";
  io::write_tum(dir + "trajectory.tum", to_tum(run.estimate), "final estimate, one row per lidar (else encoder) stamp");
  io::write_tum(dir + "dead_reckoning.tum", to_tum(rec.dead_reckoning), "dead reckoning from encoders + IMU");
  write_path_image(dir + "path.png", rec.dead_reckoning, run.estimate);
  run.stages["outputs_s"] = seconds_since(t0);

  // The texture needs the final trajectory; on the occupancy map's grid when there is one.
  if (rec.camera) {
    auto texture = run_texture_stage(c.texture, rec.log, run.estimate, run.have_map ? &run.map_geo : nullptr,
                                     run.have_map ? &run.map_cells : nullptr, ctx);
    run.stages["texture_s"] = texture.seconds;
    run.texture = std::move(texture.summary);
    warn(c, rec, texture.warnings);
  }
  const bool interrupted = ctx.stopped();
  io::write_text_file(dir + "summary.json", summary(c, rec, run, interrupted, seconds_since(t_start)).dump() + "\n");
  output.commit();
  if (!c.quiet)
    std::cerr << "wrote " << run.estimate.size() << " poses to " << c.output.dir << "/trajectory.tum; final pose "
              << run.estimate.back().pose << "; path " << rec.path_length << " m\n";
}

}  // namespace slam::pipeline
