#include "slam/pipeline/pipeline.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "map_check.hpp"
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
  Json stages, slam, refine, texture, localization, consistency;
  bool have_map = false;
  io::GeoRef map_geo;
  std::vector<std::uint8_t> map_cells;  ///< map.pgm's pixels (the texture paints only free cells)
  bool suspect = false;
  std::vector<std::string> verdicts;  // the map check's warnings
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

/// Largest residuals of the final graph's closures on `trajectory`, worst
/// first: where the map disagrees with the places the refinement matched.
Json closure_residuals(const std::vector<pose_graph::Closure>& closures,
                       const std::vector<odometry::TimedPose>& trajectory, std::size_t n) {
  std::vector<std::pair<double, const pose_graph::Closure*>> r;
  for (const auto& cl : closures)
    r.emplace_back(((-cl.z) + ((-trajectory[cl.from].pose) + trajectory[cl.to].pose)).norm(), &cl);
  std::stable_sort(r.begin(), r.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  Json out = Json::array();
  for (std::size_t i = 0; i < r.size() && i < n; ++i)
    out.push_back({{"from_scan", r[i].second->from}, {"to_scan", r[i].second->to}, {"m", r[i].first},
                   {"t", trajectory[r[i].second->to].t}});
  return out;
}

/// [slam] initial_map: the filter continues a saved map, from where the log starts in it.
std::optional<InitialMap> continue_initial_map(const Config& c, Recording& rec, bool with_lidar, Run& run) {
  std::optional<InitialMap> initial;
  if (c.slam.enabled && with_lidar && !c.slam.initial_map.empty()) {
    std::vector<std::string> ws;
    initial = load_initial_map(c.slam.initial_map, c.slam.initial_pose, c.slam.filter.map, c.localize, c.motion_noise,
                               rec.log, rec.dead_reckoning, ws);
    warn(c, rec, ws);
    run.stages["initial_map_s"] = initial->seconds;
    if (!c.quiet)
      std::cerr << "continuing " << c.slam.initial_map << " from " << initial->pose << " (" << initial->found_by
                << ")\n";
  }
  return initial;
}

/// The particle filter's trajectory and map, or a warning saying why there is none.
void run_filter(const Config& c, Recording& rec, const RunContext& ctx, bool with_lidar, const InitialMap* initial,
                Run& run) {
  if (c.slam.enabled && with_lidar) {
    auto slam = run_slam_stage(c.slam, c.motion_noise, rec.log, rec.dead_reckoning, ctx, initial);
    run.estimate = std::move(slam.trajectory);
    // Stopped early, the estimate covers the scans processed: so does the odometry beside it.
    if (ctx.stopped() && rec.dead_reckoning.size() > run.estimate.size()) rec.dead_reckoning.resize(run.estimate.size());
    run.stages["slam_s"] = slam.seconds;
    run.stages["peak_after_slam_mib"] = peak_rss_mib();
    run.slam = std::move(slam.summary);
    run.have_map = true, run.map_geo = slam.map_geo, run.map_cells = std::move(slam.map_cells);
  } else if (c.slam.enabled) {
    warn(c, rec, {std::string(c.input.use_lidar ? "the log has no lidar scans" : "[input] use_lidar = false") +
                  ": no SLAM, the estimate is dead reckoning; not written: map.png, map.pgm, map.yaml, "
                  "map.gridmap, trajectory_online.tum" + (c.slam.snapshot_every > 0 ? ", snapshots/" : "")});
  }
}

/// The pose-graph refinement of the filter's trajectory and the map check's view of it.
struct Refinement {
  bool ran = false;
  bool kept = false;
  double filter_off = 0;  // share of the refinement's closures the filter's trajectory misses by more than 1 m
  RefineStageResult result;
  MapScore score;
};

/// Refines the filter's trajectory; with the check, decides whether the
/// refinement is kept, and rebuilds the map on it when it is.
void refine_filter_trajectory(const Config& c, Recording& rec, const RunContext& ctx, const rbpf_slam::GridMap* initial,
                              bool check, const MapScore& filter_score, Refinement& refined, Run& run) {
  const auto& log = rec.log;
  bool filter_unclosed = false;
  io::write_tum(ctx.dir + "/trajectory_filter.tum", to_tum(run.estimate), "the filter's best particle, before refinement");
  refined.result = run_refine_stage(c.refine, log, run.estimate, rec.dead_reckoning);
  run.stages["refine_s"] = refined.result.seconds;
  run.stages["peak_after_refine_mib"] = peak_rss_mib();
  run.refine = std::move(refined.result.summary);
  if (check) {
    refined.score = score_map(c.check, log, refined.result.trajectory);
    refined.filter_off = closures_missed(refined.result.closures, run.estimate);
    run.refine["largest_closure_residuals"] = closure_residuals(refined.result.closures, refined.result.trajectory, 5);
    run.refine["filter_closure_residuals"] = closure_residuals(refined.result.closures, run.estimate, 5);
    run.refine["filter_closures_off_by_1m_share"] = refined.filter_off;
    filter_unclosed = refined.filter_off > c.check.unclosed_share;
  }
  refined.kept = !check || keep_refined(c.check, filter_score, refined.score, refined.filter_off);
  if (check) {
    if (refined.kept && refined.score.suspect(c.check) && filter_unclosed &&
        !keep_refined(c.check, filter_score, refined.score))
      run.verdicts.push_back(
          "refine: the refined map contradicts its own scans more than the filter's, but the filter's trajectory misses " +
          std::to_string(std::lround(100 * refined.filter_off)) +
          " % of the refinement's closures by more than 1 m (its loops are not closed): kept the refinement; both "
          "count as suspect");
  }
  if (refined.kept) {
    const auto t_map = Clock::now();
    run.map_geo = rebuild_map(c.slam.filter, log, refined.result.trajectory, rec.dead_reckoning, ctx, initial,
                              &run.map_cells);
    run.stages["refined_map_s"] = seconds_since(t_map);
    run.have_map = true;
  }
}

/// The map check's verdict: the trajectory kept, whether the map is suspect, and why.
void judge_map(const Config& c, const RunContext& ctx, const MapScore& filter_score, Refinement& refined, Run& run) {
  if (refined.ran && !refined.kept) {
    // A refinement that contradicts its own scans more than the filter's map
    // did (a wrong closure) is not returned as the result.
    io::write_tum(ctx.dir + "/trajectory_refined.tum", to_tum(refined.result.trajectory),
                  "the rejected refinement (its map is less consistent than the filter's)");
    char b[200];
    std::snprintf(b, sizeof b, "%.1f %% excess against the filter's %.1f %%; the filter's trajectory misses %.0f %% of the refinement's closures by more than 1 m",
                  100 * refined.score.report.excess(), 100 * filter_score.report.excess(), 100 * refined.filter_off);
    run.verdicts.push_back("refine: the refined map contradicts its own scans more than the filter's (" + std::string(b) +
                           "); kept the filter's trajectory and map (the refinement is in trajectory_refined.tum), which may not "
                           "close its loops: the map counts as suspect");
  }
  const MapScore& final_score = refined.kept ? refined.score : filter_score;
  if (refined.kept) run.estimate = std::move(refined.result.trajectory);
  run.stages["check_s"] = filter_score.seconds + refined.score.seconds;
  // A rejected refinement leaves the map suspect too: the filter's map may
  // show no contradiction only because its revisits land where the first
  // visit saw nothing (drift too large to close).
  run.suspect = final_score.suspect(c.check) || (refined.ran && !refined.kept);
  if (final_score.suspect(c.check))
    run.verdicts.push_back("map: suspect, it contradicts its own scans: " + describe(c.check, final_score, run.estimate) +
                           ". Loops may be closed wrongly or not at all; check map.png near those scans");
  if (run.suspect && !c.check.strict) run.verdicts.back() += " (--strict makes this exit code 3)";
  run.consistency = {{"kept", refined.kept ? "refined" : "filter"},
                     {"suspect", run.suspect},
                     {"max_excess", c.check.max_excess},
                     {"final", to_json(c.check, final_score, run.estimate)}};
  if (refined.ran) {
    run.consistency["filter"] = to_json(c.check, filter_score, run.estimate);
    run.consistency["refined"] = to_json(c.check, refined.score, run.estimate);
  }
}

/// The filter over the scans, then the pose graph and the map rebuilt on it;
/// the map check scores the filter's map and the refined one, and keeps the
/// refinement only when it does not make the map contradict itself more.
void estimate_trajectory(const Config& c, Recording& rec, const RunContext& ctx, Run& run) {
  const auto& log = rec.log;
  run.estimate = rec.dead_reckoning;  // replaced by the stages that run
  const bool with_lidar = c.input.use_lidar && !log.scans.empty();
  if (!c.localize.map.empty()) return localize_on_map(c, rec, ctx, run);
  const std::optional<InitialMap> initial = continue_initial_map(c, rec, with_lidar, run);
  run_filter(c, rec, ctx, with_lidar, initial ? &*initial : nullptr, run);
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
  const bool check = c.check.enabled && c.slam.enabled && with_lidar && !ctx.stopped() && one_pose_per_scan;
  if (!check && (!c.slam.enabled || !c.refine.enabled || !with_lidar || ctx.stopped() || !one_pose_per_scan)) return;
  MapScore filter_score;
  if (check) filter_score = score_map(c.check, log, run.estimate);
  Refinement refined;
  refined.ran = c.slam.enabled && c.refine.enabled && with_lidar && !ctx.stopped() && one_pose_per_scan;
  if (refined.ran)
    refine_filter_trajectory(c, rec, ctx, initial ? &initial->map : nullptr, check, filter_score, refined, run);
  if (!check) {
    run.estimate = std::move(refined.result.trajectory);
    return;
  }
  judge_map(c, ctx, filter_score, refined, run);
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
  if (!run.consistency.is_null()) j["consistency"] = run.consistency;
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
  suspect_ = run.suspect;
  for (const auto& v : run.verdicts) {
    std::cerr << "warning: " << v << "\n";  // even with --quiet: the result is in question
    rec.log.warnings.push_back(v);
  }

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
