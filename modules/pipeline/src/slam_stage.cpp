#include "slam_stage.hpp"

#include "initial_map.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>

#include "map_outputs.hpp"
#include "progress.hpp"
#include "slam/io/error.hpp"
#include "slam/io/tum.hpp"
#include "slam/pipeline/recording.hpp"
#include "slam/rbpf_slam/rbpf_slam.hpp"
#include "trajectory_output.hpp"

namespace slam::pipeline {
namespace {

// Summary of the effective sample size over the updates, as fractions of the particle count.
Json ess_summary(std::vector<double> ess, std::size_t particles) {
  Json j;
  if (ess.empty() || particles == 0) return j;
  const double n = static_cast<double>(particles);
  double sum = 0;
  std::size_t below_half = 0;
  for (double e : ess) sum += e, below_half += e < 0.5 * n ? 1 : 0;
  std::sort(ess.begin(), ess.end());
  auto q = [&](double f) { return ess[static_cast<std::size_t>(f * static_cast<double>(ess.size() - 1))] / n; };
  j["mean_fraction"] = sum / static_cast<double>(ess.size()) / n;
  j["min_fraction"] = q(0), j["p10_fraction"] = q(0.1), j["median_fraction"] = q(0.5);
  j["below_half_fraction"] = static_cast<double>(below_half) / static_cast<double>(ess.size());
  return j;
}

Json filter_summary(const rbpf_slam::RbpfSlam& slam, std::size_t out_of_order, const io::GeoRef& g) {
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
  j["failed_matches"] = st.failed_matches;
  j["ess"] = st.ess;
  j["ess_summary"] = ess_summary(st.ess, slam.particle_count());
  // Distinct ancestors of the final particles 1, 10, 100 and 1000 updates back.
  const std::vector<std::size_t> lags{1, 10, 100, 1000};
  const auto anc = slam.distinct_ancestors(lags);
  for (std::size_t k = 0; k < lags.size(); ++k) j["distinct_ancestors"][std::to_string(lags[k]) + "_updates_back"] = anc[k];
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

std::string gib(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

// Physical memory, or the address-space limit if lower.
double available_memory() {
  double bytes = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
  rlimit as{};
  if (::getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, double(as.rlim_cur));
  return bytes;
}

/// Width and height (m) of the box around the odometry and the beam end
/// points seen from it: the least the filter's maps span. {-1, -1} without scans.
std::pair<double, double> scan_extent(const rbpf_slam::RbpfOptions& fo, const io::SensorLog& log,
                                      const std::vector<odometry::TimedPose>& odometry) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  auto add = [&](double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
  };
  for (std::size_t i = 0; i < odometry.size() && i < log.scans.size(); ++i) {
    const auto& p = odometry[i].pose;
    add(p.x(), p.y());
    const auto& s = *log.scans[i];
    const std::size_t n = s.getScanSize();
    const mrpt::poses::CPose3D sensor = mrpt::poses::CPose3D(p) + s.sensorPose;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = s.getScanRange(k);
      if (!s.getScanRangeValidity(k) || !(r > fo.map.min_range) || !(r < fo.map.max_range)) continue;
      const double a = n > 1 ? -0.5 * s.aperture + s.aperture * double(k) / double(n - 1) : 0.0;
      const double b = sensor.yaw() + (s.rightToLeft ? a : -a);
      add(sensor.x() + r * std::cos(b), sensor.y() + r * std::sin(b));
    }
  }
  if (x0 > x1) return {-1, -1};
  return {x1 - x0, y1 - y0};
}

// Options no machine here can run (a billion particles, a micrometre grid)
// are refused before anything is allocated, naming the key to change.
void check_memory(const rbpf_slam::RbpfOptions& fo, const io::SensorLog& log,
                  const std::vector<odometry::TimedPose>& odometry) {
  const auto [w, h] = scan_extent(fo, log, odometry);
  if (w < 0) return;
  const double need = rbpf_slam::RbpfSlam::memory_lower_bound(fo, w, h), have = available_memory();
  if (need <= have) return;
  const double particles_alone = rbpf_slam::RbpfSlam::memory_lower_bound(fo, 0, 0);
  char area[96];
  std::snprintf(area, sizeof area, "%.0f x %.0f m", w, h);
  if (particles_alone > have / 2)
    throw std::runtime_error("[slam] particles = " + std::to_string(fo.particles) + ": the filter needs at least " +
                             gib(need) + ", more than the " + gib(have) + " available; lower [slam] particles");
  char res[32];
  std::snprintf(res, sizeof res, "%g", fo.map.resolution);
  throw std::runtime_error("[slam] resolution = " + std::string(res) + " m: maps of the " + area +
                           " the scans cover need at least " + gib(need) + " for " + std::to_string(fo.particles) +
                           " particles, more than the " + gib(have) +
                           " available; raise [slam] resolution (or check the odometry)");
}

}  // namespace

SlamStageResult run_slam_stage(const SlamStageOptions& o, const odometry::MotionNoise& noise,
                               const io::SensorLog& log, const std::vector<odometry::TimedPose>& odometry_at_scans,
                               const RunContext& run, const InitialMap* initial) {
  const auto t_start = Clock::now();
  check_memory(o.filter, log, odometry_at_scans);
  rbpf_slam::RbpfSlam slam(o.filter, noise);
  if (initial) slam.start_from(initial->map, initial->pose);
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
  if (result.trajectory.empty() && run.stopped()) throw Interrupted("interrupted before the first scan");
  if (result.trajectory.empty()) io::fail(log.source, "no scans were processed by the SLAM stage");
  result.map_geo = write_map_outputs(run.dir, slam.best_map(), dead_reckoning, result.trajectory, &result.map_cells);
  io::write_tum(dir + "trajectory_online.tum", to_tum(slam.online_trajectory()),
                "online SLAM estimate (" + o.filter.online_estimate + " particle as known at each stamp)");
  result.summary = filter_summary(slam, out_of_order, result.map_geo);
  if (initial)
    result.summary["initial_map"] = {{"path", o.initial_map},
                                     {"found_by", initial->found_by},
                                     {"seconds", initial->seconds},
                                     {"start_pose", {initial->pose.x(), initial->pose.y(), initial->pose.phi()}}};
  result.seconds = seconds_since(t_start);
  result.summary["seconds"] = result.seconds;
  const auto& st = slam.stats();
  if (!run.quiet)
    std::cerr << "slam: " << st.scans << " scans, " << st.updates << " updates, " << st.resample_scans.size()
              << " resamplings, " << result.seconds << " s\n";
  return result;
}

}  // namespace slam::pipeline
