#include "map_check.hpp"

#include <cstdio>
#include <stdexcept>

namespace slam::pipeline {

MapScore score_map(const MapCheckOptions& o, const io::SensorLog& log, const std::vector<odometry::TimedPose>& trajectory) {
  if (trajectory.size() != log.scans.size())
    throw std::logic_error("map check: the trajectory must hold one pose per scan");
  const auto t0 = Clock::now();
  std::vector<mrpt::poses::CPose2D> poses;
  poses.reserve(trajectory.size());
  for (const auto& p : trajectory) poses.push_back(p.pose);
  const std::vector<mrpt::obs::CObservation2DRangeScan::ConstPtr> scans(log.scans.begin(), log.scans.end());
  MapScore s;
  s.report = pose_graph::score_consistency(scans, poses, o.score);
  s.seconds = seconds_since(t0);
  return s;
}

double closures_missed(const std::vector<pose_graph::Closure>& closures,
                       const std::vector<odometry::TimedPose>& trajectory, double tolerance) {
  if (closures.empty()) return 0;
  std::size_t missed = 0;
  for (const auto& c : closures) {
    if (c.from >= trajectory.size() || c.to >= trajectory.size())
      throw std::logic_error("map check: a closure names a scan beyond the trajectory");
    const auto d = (-c.z) + ((-trajectory[c.from].pose) + trajectory[c.to].pose);
    missed += d.norm() > tolerance;
  }
  return static_cast<double>(missed) / static_cast<double>(closures.size());
}

bool keep_refined(const MapCheckOptions& o, const MapScore& filter, const MapScore& refined, double filter_missed) {
  return !refined.suspect(o) || refined.report.excess() <= filter.report.excess() + o.refine_margin ||
         filter_missed > o.unclosed_share;
}

Json to_json(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory) {
  const auto& r = s.report;
  Json worst = Json::array();
  for (const auto& w : r.worst) {
    Json e = {{"scan", w.scan}, {"free_share", w.free_share}};
    if (w.scan < trajectory.size()) e["t"] = trajectory[w.scan].t;
    worst.push_back(e);
  }
  return {{"suspect", s.suspect(o)},     {"free_share", r.free_share}, {"local_free_share", r.local_free_share},
          {"excess", r.excess()},        {"agreement", r.agreement},   {"beams", r.beams},
          {"scans_used", r.scans_used},  {"seconds", s.seconds},       {"worst_scans", worst}};
}

std::string describe(const MapCheckOptions& o, const MapScore& s, const std::vector<odometry::TimedPose>& trajectory) {
  const auto& r = s.report;
  char b[256];
  std::snprintf(b, sizeof b,
                "%.1f %% of beams end in free space of the map, %.1f %% within %.0f m stretches (excess %.1f %%, limit %.1f %%)",
                100 * r.free_share, 100 * r.local_free_share, o.score.local_travel, 100 * r.excess(), 100 * o.max_excess);
  std::string text = b;
  if (!r.worst.empty()) {
    text += "; least consistent scans";
    for (std::size_t i = 0; i < r.worst.size() && i < 3; ++i) {
      const auto& w = r.worst[i];
      std::snprintf(b, sizeof b, "%s %zu (t %.1f s, %.0f %%)", i ? "," : "", w.scan,
                    w.scan < trajectory.size() ? trajectory[w.scan].t : 0.0, 100 * w.free_share);
      text += b;
    }
  }
  return text;
}

}  // namespace slam::pipeline
