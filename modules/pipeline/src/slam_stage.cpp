#include "slam_stage.hpp"

#include <filesystem>
#include <iostream>
#include <limits>

#include "map_outputs.hpp"
#include "progress.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"
#include "slam/rbpf/rbpf_slam.hpp"
#include "trajectory_output.hpp"

namespace slam::pipeline {
namespace {

Json filter_summary(const rbpf::RbpfSlam& slam, std::size_t out_of_order, const io::GeoRef& g) {
  const auto& st = slam.stats();
  Json j;
  j["particles"] = slam.particle_count();
  j["single_map"] = slam.options().single_map;
  j["scans_processed"] = st.scans;
  j["scans_out_of_stamp_order"] = out_of_order;
  j["updates"] = st.updates;
  j["resample_count"] = st.resample_scans.size();
  j["match_points_per_update"] = st.updates > 1 ? double(st.match_points) / double(st.updates - 1) : 0.0;
  j["refine_evaluations_per_match"] = st.matches ? double(st.refine_evaluations) / double(st.matches) : 0.0;
  j["resample_scans"] = st.resample_scans;
  j["ess"] = st.ess;
  j["stage_seconds"] = {{"predict", st.seconds.predict},
                        {"match", st.seconds.match},
                        {"weight", st.seconds.weight},
                        {"resample", st.seconds.resample},
                        {"map_update", st.seconds.map_update}};
  j["map"] = {{"resolution", g.resolution},
              {"width", g.width},
              {"height", g.height},
              {"origin_x", g.origin_x},
              {"origin_y", g.origin_y},
              {"tiles", slam.best_map().allocated_tiles()},
              {"all_particles_mib", double(slam.map_memory_bytes()) / (1024.0 * 1024.0)}};
  return j;
}

}  // namespace

SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const RunContext& run) {
  const auto t_start = Clock::now();
  rbpf::RbpfSlam slam(o.filter, noise);
  const std::string dir = run.dir + "/";
  std::filesystem::create_directories(dir);
  const std::size_t n = std::min(log.scans.size(), odometry_at_scans.size());
  Progress progress("slam", n, !run.quiet);
  std::size_t out_of_order = 0;
  std::vector<odometry::TimedPose> dead_reckoning;
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n && !run.stopped(); ++i) {
    // File order, even where stamps run backwards (counted for the summary).
    const double t = odometry_at_scans[i].t;
    out_of_order += t < last_t;
    last_t = t;
    try {
      slam.process({t, odometry_at_scans[i].pose, log.scans[i]});
    } catch (const std::exception& e) {
      io::fail(log.source, "scan " + std::to_string(i) + " (t = " + std::to_string(t) + " s): " + e.what());
    }
    dead_reckoning.push_back(odometry_at_scans[i]);
    if (o.snapshot_every > 0 && i % static_cast<std::size_t>(o.snapshot_every) == 0)
      write_snapshot(dir, i, slam, dead_reckoning);
    progress.update(i + 1);
    if (o.after_scan) o.after_scan(slam.stats().scans);
  }
  progress.finish();
  SlamStageResult result;
  result.trajectory = slam.best_trajectory();
  if (result.trajectory.empty()) io::fail(log.source, "no scans were processed by the SLAM stage");
  result.map_geo = write_map_outputs(dir, slam.best_map(), dead_reckoning, result.trajectory);
  io::write_tum(dir + "trajectory_online.tum", to_tum(slam.online_trajectory()),
                "online SLAM estimate (" + o.filter.online_estimate + " particle as known at each stamp)");
  result.summary = filter_summary(slam, out_of_order, result.map_geo);
  result.seconds = seconds_since(t_start);
  result.summary["seconds"] = result.seconds;
  const auto& st = slam.stats();
  if (!run.quiet)
    std::cerr << "slam: " << st.scans << " scans, " << st.updates << " updates, " << st.resample_scans.size()
              << " resamplings, " << result.seconds << " s\n";
  return result;
}

}  // namespace slam::pipeline
