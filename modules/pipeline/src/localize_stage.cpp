#include "localize_stage.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "progress.hpp"
#include "trajectory_output.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/occupancy_grid.hpp"
#include "slam/io/tum.hpp"
#include "slam/localization/localizer.hpp"
#include "slam/localization/smoothing.hpp"

namespace slam::pipeline {
namespace {

namespace fs = std::filesystem;
using localization::FieldMap;
using localization::Localizer;
using mrpt::poses::CPose2D;

std::string fixed(double v, int digits = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
std::string pose_text(const CPose2D& p) {
  return "(" + fixed(p.x()) + ", " + fixed(p.y()) + ", " + fixed(p.phi() * 180 / M_PI, 0) + " deg)";
}

// How the filter starts.
struct Start {
  bool global = true;
  CPose2D pose;
  double sigma_xy = 0, sigma_theta = 0;
};

// One run of the filter over the scans in `order` (forwards or backwards).
struct Pass {
  std::vector<std::size_t> scans;   // visited, in order
  std::vector<CPose2D> pose;        // the estimate after each visited scan
  std::vector<double> xy_std, theta_std;  // its main cluster's spread
  std::vector<char> converged;      // the filter's state after it
  std::vector<std::size_t> update_scan;  // the scan of each update
  std::vector<localization::UpdateRecord> history;
  std::vector<localization::ConvergenceEvent> events;
  std::size_t final_particles = 0;
  localization::Estimate last;
};

// `after` is called after every scan; returning false stops the pass.
Pass run_pass(const FieldMap& map, const localization::LocalizerOptions& o, const odometry::MotionNoise& noise,
              const io::SensorLog& log, const std::vector<odometry::TimedPose>& odo,
              const std::vector<std::size_t>& order, const Start& start,
              const std::function<bool(const Localizer&, std::size_t)>& after) {
  Localizer loc(o, noise, map);
  if (start.global) loc.start_global();
  else loc.start_at(start.pose, start.sigma_xy, start.sigma_theta);
  Pass pass;
  pass.scans.reserve(order.size());
  for (const std::size_t i : order) {
    const auto& od = odo[i];
    if (loc.due(od.pose)) {
      const auto model = map.scan_model(map.points(*log.scans[i]));
      loc.update(od.t, od.pose, *model);
      pass.update_scan.push_back(i);
    } else {
      loc.follow(od.t, od.pose);
    }
    pass.scans.push_back(i);
    pass.pose.push_back(loc.estimate().pose);
    pass.xy_std.push_back(loc.estimate().xy_std);
    pass.theta_std.push_back(loc.estimate().theta_std);
    pass.converged.push_back(loc.converged());
    if (after && !after(loc, i)) break;
  }
  pass.history = loc.history();
  pass.events = loc.events();
  pass.final_particles = loc.particles().size();
  pass.last = loc.estimate();
  return pass;
}

// An update the convergence test passes (whether or not the state changed).
bool good_update(const localization::UpdateRecord& r, const localization::ConvergenceOptions& c) {
  const auto& e = r.estimate;
  return e.weight >= c.min_weight && e.xy_std <= c.max_xy_std && e.theta_std <= c.max_theta_std &&
         e.quality >= c.min_quality;
}

// Tracks backwards from scan `from` (where the forward pass converged) down
// to scan `to`, and returns the poses it vouches for: those visited before
// its own fit failed for `updates` updates in a row.
std::vector<std::pair<std::size_t, CPose2D>> track_back(const FieldMap& map, const LocalizeStageOptions& o,
                                                        const odometry::MotionNoise& noise, const io::SensorLog& log,
                                                        const std::vector<odometry::TimedPose>& odo, std::size_t from,
                                                        std::size_t to, const CPose2D& pose) {
  std::vector<std::size_t> order;
  for (std::size_t i = from + 1; i-- > to;) order.push_back(i);
  localization::LocalizerOptions lo = o.filter;
  lo.seed = static_cast<unsigned long long>(o.seed) + 0x9E3779B9ULL * (from + 1);
  lo.recovery.enabled = false;  // a tracker that loses the robot stops instead
  const auto& c = lo.convergence;
  int bad = 0;
  std::size_t seen = 0;
  const Pass back = run_pass(map, lo, noise, log, odo, order, {false, pose, 0.05, 0.02},
                             [&](const Localizer& loc, std::size_t) {
                               if (loc.history().size() == seen) return true;  // no update at this scan
                               seen = loc.history().size();
                               bad = good_update(loc.history().back(), c) ? 0 : bad + 1;
                               return bad < c.updates;
                             });
  // Drop the scans of the failing streak: from its first bad update on.
  std::size_t keep = back.scans.size();
  if (bad >= c.updates) {
    const std::size_t first_bad = back.update_scan[back.update_scan.size() - static_cast<std::size_t>(bad)];
    keep = static_cast<std::size_t>(std::find(back.scans.begin(), back.scans.end(), first_bad) - back.scans.begin());
  }
  std::vector<std::pair<std::size_t, CPose2D>> out;
  for (std::size_t k = 0; k < keep; ++k) out.emplace_back(back.scans[k], back.pose[k]);
  return out;
}

io::GeoRef georef(const io::OccupancyGrid& g) {
  io::GeoRef geo;
  geo.resolution = g.resolution;
  geo.origin_x = g.origin_x;
  geo.origin_y = g.origin_y;
  geo.width = g.width;
  geo.height = g.height;
  return geo;
}

io::ColorImage map_image(const io::OccupancyGrid& g) {
  io::ColorImage img;
  img.width = g.width;
  img.height = g.height;
  img.rgb.resize(static_cast<std::size_t>(g.width) * g.height * 3);
  for (int r = 0; r < g.height; ++r)
    for (int c = 0; c < g.width; ++c) {
      const auto grey = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - g.at(c, g.height - 1 - r))));
      std::uint8_t* px = &img.rgb[(static_cast<std::size_t>(r) * g.width + c) * 3];
      px[0] = px[1] = px[2] = grey;
    }
  return img;
}

void write_snapshot(const std::string& dir, std::size_t scan, const FieldMap& map, const Localizer& loc,
                    const std::vector<odometry::TimedPose>& path) {
  const io::GeoRef geo = georef(map.grid());
  io::ColorImage img = map_image(map.grid());
  std::vector<std::pair<double, double>> cloud;
  for (const auto& p : loc.particles()) cloud.emplace_back(p.x(), p.y());
  io::draw_points(img, geo, cloud, {0, 170, 0}, 1);
  io::draw_polylines(img, geo, {polyline(path, {220, 0, 0})});
  const auto& e = loc.estimate().pose;
  io::draw_points(img, geo, {{e.x(), e.y()}}, {0, 60, 255}, 3);
  fs::create_directories(dir + "snapshots");
  io::write_color_png(dir + "snapshots/snapshot_" + std::to_string(scan) + ".png", img);
}

}  // namespace

CPose2D parse_pose(const std::string& key, const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  double x = 0, y = 0, yaw = 0;
  std::string rest;
  if (!(in >> x >> y >> yaw) || (in >> rest) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
    throw std::runtime_error(key + ": expected X,Y,YAW (m, m, rad), got '" + text + "'");
  return {x, y, yaw};
}

std::unique_ptr<FieldMap> load_field_map(const std::string& path, const localization::FieldOptions& o,
                                         double expected_resolution, std::vector<std::string>& warnings) {
  const io::OccupancyGrid grid = io::read_occupancy_grid(path);
  if (std::abs(grid.resolution - expected_resolution) > 1e-6 * expected_resolution)
    warnings.push_back(path + ": the map's resolution is " + fixed(grid.resolution, 3) + " m, not the " +
                       fixed(expected_resolution, 3) + " m of [slam] resolution; localizing at the map's resolution");
  return std::make_unique<FieldMap>(grid, o);
}

void check_start_pose(const FieldMap& map, const CPose2D& pose, const std::string& key,
                      std::vector<std::string>& warnings) {
  const auto& g = map.grid();
  switch (map.place(pose.x(), pose.y())) {
    case FieldMap::Place::Outside:
      throw std::runtime_error(key + " " + pose_text(pose) + " lies outside the map " + g.source + " (x " +
                               fixed(g.origin_x) + ".." + fixed(g.origin_x + g.width * g.resolution) + ", y " +
                               fixed(g.origin_y) + ".." + fixed(g.origin_y + g.height * g.resolution) + ")");
    case FieldMap::Place::Occupied:
      throw std::runtime_error(key + " " + pose_text(pose) + " lies in an occupied cell of " + g.source +
                               " (a wall or obstacle): no robot can stand there");
    case FieldMap::Place::Unknown:
      warnings.push_back(key + " " + pose_text(pose) + " lies on ground the map never saw free (" + g.source + ")");
      break;
    case FieldMap::Place::Free:
      if (map.clearance(pose.x(), pose.y()) < map.options().clearance)
        warnings.push_back(key + " " + pose_text(pose) + " lies within " +
                           fixed(map.clearance(pose.x(), pose.y())) + " m of an obstacle in " + g.source);
      break;
  }
}

bool find_start_pose(const FieldMap& map, const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                     const io::SensorLog& log, const std::vector<odometry::TimedPose>& odo, const CPose2D* guess,
                     CPose2D& pose, std::string& why) {
  Start start;
  if (guess) start = {false, *guess, o.initial_spread_xy, o.initial_spread_yaw};
  const std::size_t n = std::min(log.scans.size(), odo.size());
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  localization::LocalizerOptions lo = o.filter;
  lo.seed = static_cast<unsigned long long>(o.seed);
  const Pass fwd = run_pass(map, lo, noise, log, odo, order, start, [](const Localizer& loc, std::size_t) {
    return !loc.converged();
  });
  if (fwd.events.empty()) {
    const auto& e = fwd.last;
    why = std::string(guess ? "tracking from the given pose" : "global localization") +
          " never converged on the map (the heaviest cluster holds " + fixed(100 * e.weight, 0) +
          " % of the weight, and the map explains " + fixed(100 * e.quality, 0) + " % of the scan there)";
    return false;
  }
  const std::size_t b = fwd.scans.back();
  const auto back = track_back(map, o, noise, log, odo, b, 0, fwd.pose.back());
  if (back.empty() || back.back().first != 0) {
    why = "localization converged at scan " + std::to_string(b) +
          ", but tracking back to the first scan lost the robot";
    return false;
  }
  pose = back.back().second;
  return true;
}

namespace {

// [localize] initial: tracking from a given pose; none, global localization.
Start start_of(const LocalizeStageOptions& o, const FieldMap& map, std::vector<std::string>& warnings) {
  Start start;
  if (!o.initial.empty()) {
    start.global = false;
    start.pose = parse_pose("[localize] initial", o.initial);
    start.sigma_xy = o.initial_spread_xy;
    start.sigma_theta = o.initial_spread_yaw;
    check_start_pose(map, start.pose, "[localize] initial", warnings);
  }
  return start;
}

// Forward pass: the online estimate (into `online`), with snapshots and progress.
Pass run_forward(const FieldMap& map, const LocalizeStageOptions& o, const localization::LocalizerOptions& lo,
                 const odometry::MotionNoise& noise, const io::SensorLog& log,
                 const std::vector<odometry::TimedPose>& odo, const Start& start, const RunContext& run,
                 const std::string& dir, std::vector<odometry::TimedPose>& online) {
  const std::size_t n = std::min(log.scans.size(), odo.size());
  if (n == 0) io::fail(log.source, "no scans to localize");
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  Progress progress("localize", n, !run.quiet);
  online.reserve(n);
  std::size_t done = 0;
  Pass fwd = run_pass(map, lo, noise, log, odo, order, start, [&](const Localizer& loc, std::size_t i) {
    online.push_back({odo[i].t, loc.estimate().pose});
    if (o.snapshot_every > 0 && i % static_cast<std::size_t>(o.snapshot_every) == 0)
      write_snapshot(dir, i, map, loc, online);
    progress.update(++done);
    return !run.stopped();
  });
  progress.finish();
  return fwd;
}

// The trajectory: converged forward poses, backfilled stretches, the rest online.
struct Backfilled {
  std::vector<CPose2D> pose;
  std::vector<char> vouched;  // converged forward, or tracked back from where it converged
  std::size_t backfilled = 0;
  std::size_t smoothed = 0;  // scans the backward filter smoothed (smooth)
};

Backfilled backfill_unconverged(const FieldMap& map, const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                                const io::SensorLog& log, const std::vector<odometry::TimedPose>& odo,
                                const Pass& fwd) {
  Backfilled out;
  out.pose.assign(fwd.pose.begin(), fwd.pose.end());
  out.vouched.assign(fwd.converged.begin(), fwd.converged.end());
  if (!o.backfill) return out;
  for (std::size_t b = 0; b < fwd.scans.size(); ++b) {
    if (!fwd.converged[b] || (b > 0 && fwd.converged[b - 1])) continue;
    // Scan b starts a converged stretch; fill the unconverged one before it.
    std::size_t a = b;
    while (a > 0 && !fwd.converged[a - 1]) --a;
    for (const auto& [i, p] : track_back(map, o, noise, log, odo, b, a, fwd.pose[b])) {
      if (i == b) continue;
      out.pose[i] = p;
      out.vouched[i] = 1;
      ++out.backfilled;
    }
  }
  return out;
}

// Two-filter smoothing: a tracker runs the log backwards from the last
// converged scan; each scan both filters hold converged, at one place, gets
// their weighted mean. Returns the scans smoothed.
std::size_t smooth_backwards(const FieldMap& map, const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                             const io::SensorLog& log, const std::vector<odometry::TimedPose>& odo, const Pass& fwd,
                             Backfilled& traj) {
  std::size_t last = fwd.scans.size();
  while (last > 0 && !fwd.converged[last - 1]) --last;
  if (!o.smooth || last == 0) return 0;
  const std::size_t b = last - 1;  // forward: visit order = scan order
  std::vector<std::size_t> order;
  for (std::size_t i = b + 1; i-- > 0;) order.push_back(i);
  localization::LocalizerOptions lo = o.filter;
  lo.seed = static_cast<unsigned long long>(o.seed) + 0x5DEECE66DULL;
  lo.recovery.enabled = false;  // a tracker: it does not search the map
  const Pass back = run_pass(map, lo, noise, log, odo, order, {false, fwd.pose[b], 0.05, 0.02}, nullptr);
  const auto& c = lo.convergence;
  std::size_t smoothed = 0;
  for (std::size_t k = 0; k < back.scans.size(); ++k) {
    const std::size_t i = back.scans[k];
    if (!back.converged[k] || !fwd.converged[i]) continue;
    const localization::SpreadPose f{traj.pose[i], fwd.xy_std[i], fwd.theta_std[i]};
    const localization::SpreadPose s = localization::fuse(f, {back.pose[k], back.xy_std[k], back.theta_std[k]},
                                                          c.cluster_xy, c.cluster_theta);
    smoothed += s.pose.x() != f.pose.x() || s.pose.y() != f.pose.y() || s.pose.phi() != f.pose.phi();
    traj.pose[i] = s.pose;
  }
  return smoothed;
}

// Augmented MCL's searches: stretches of updates that injected random particles.
struct Search {
  const localization::UpdateRecord *from, *to;
  std::size_t injected;
};

std::vector<Search> random_searches(const std::vector<localization::UpdateRecord>& history) {
  std::vector<Search> searches;
  for (std::size_t k = 0; k < history.size(); ++k) {
    const auto& r = history[k];
    if (r.injected == 0) continue;
    if (!searches.empty() && searches.back().to == &history[k - 1]) {
      searches.back().to = &r;
      searches.back().injected += r.injected;
    } else {
      searches.push_back({&r, &r, r.injected});
    }
  }
  return searches;
}

// What happened in the forward pass, for the summary and the warnings
// (pointers into the pass).
struct PassStory {
  double travelled = 0;
  const localization::ConvergenceEvent* first = nullptr;  // the first convergence
  // Each loss of the robot, and where it was found again (null: never).
  std::vector<std::pair<const localization::ConvergenceEvent*, const localization::ConvergenceEvent*>> recoveries;
  double best_fit = 0, ambiguous_distance = 0, alike_distance = 0;
  const localization::Estimate* alike = nullptr;  // the last update where two places looked alike
  std::vector<Search> searches;
};

PassStory story_of(const Pass& fwd, const localization::ConvergenceOptions& c, const LocalizeStageOptions& o) {
  PassStory s;
  s.travelled = fwd.history.empty() ? 0 : fwd.history.back().distance;
  for (std::size_t k = 0; k < fwd.events.size(); ++k) {
    const auto& e = fwd.events[k];
    if (e.converged && !s.first) s.first = &e;
    if (!e.converged) s.recoveries.emplace_back(&e, k + 1 < fwd.events.size() ? &fwd.events[k + 1] : nullptr);
  }
  for (std::size_t k = 0; k < fwd.history.size(); ++k) {
    const auto& e = fwd.history[k].estimate;
    s.best_fit = std::max(s.best_fit, e.quality);
    const double step = k > 0 ? fwd.history[k].distance - fwd.history[k - 1].distance : 0.0;
    if (e.ambiguous && !e.converged) s.ambiguous_distance += step;
    if (e.ambiguous && e.quality >= c.min_quality && std::abs(e.quality - e.second_quality) <= o.alike_fit) {
      s.alike_distance += step;
      s.alike = &e;
    }
  }
  s.searches = random_searches(fwd.history);
  return s;
}

void warn_about(const PassStory& s, const localization::Estimate& last, const localization::ConvergenceOptions& c,
                const LocalizeStageOptions& o, double t0, std::vector<std::string>& warnings) {
  if (!s.first) {
    warnings.push_back(
        "never converged: after " + fixed(s.travelled, 1) + " m the heaviest cluster holds " + fixed(100 * last.weight, 0) +
        " % of the weight (spread " + fixed(last.xy_std) + " m) and the map explains " + fixed(100 * last.quality, 0) +
        " % of the scan there; trajectory.tum holds the filter's best guess");
    if (s.best_fit < c.min_quality)
      warnings.push_back("the log never enters the map: at best the map explains " + fixed(100 * s.best_fit, 0) +
                         " % of a scan (" + fixed(100 * c.min_quality, 0) + " % needed); is " + o.map +
                         " the map of this log?");
  }
  if (last.ambiguous && !last.converged)
    warnings.push_back("ambiguous: two clusters, at " + pose_text(last.pose) + " with " + fixed(100 * last.weight, 0) +
                       " % of the weight and at " + pose_text(last.second) + " with " +
                       fixed(100 * last.second_weight, 0) +
                       " %: the map looks the same from both (a symmetric building?)");
  else if (s.alike_distance >= o.alike_distance)
    warnings.push_back(
        "ambiguous: two clusters explained the scans alike (fits within " + fixed(100 * o.alike_fit, 0) +
        " %) for " + fixed(s.alike_distance, 1) + " m, last at " + pose_text(s.alike->pose) + " and " +
        pose_text(s.alike->second) + "; the filter then chose " + pose_text(last.pose) +
        " on small differences of the map: the building may look the same from both");
  for (const auto& [lost, found] : s.recoveries) {
    if (found) continue;
    warnings.push_back("lost the robot at " + fixed(lost->t - t0, 1) + " s (" + fixed(lost->distance, 1) +
                       " m) and did not find it again");
  }
}

void print_story(const Pass& fwd, const PassStory& s, double t0, double t_forward) {
  std::cerr << "localize: " << fwd.scans.size() << " scans, " << fwd.history.size() << " updates, ";
  if (s.first) std::cerr << "converged after " << fixed(s.first->t - t0, 1) << " s / " << fixed(s.first->distance, 2) << " m";
  else std::cerr << "never converged";
  std::cerr << ", " << s.recoveries.size() << " time(s) lost, " << s.searches.size() << " search(es) with random particles, "
            << fixed(t_forward, 2) << " s\n";
}

// map.png: the map with the trajectory, and where the filter first converged.
void write_map_image(const std::string& dir, const FieldMap& map, const io::GeoRef& geo,
                     const std::vector<odometry::TimedPose>& trajectory, const Pass& fwd, const PassStory& s) {
  io::ColorImage img = map_image(map.grid());
  io::draw_polylines(img, geo, {polyline(trajectory, {220, 0, 0}, 2)});
  if (s.first) {
    const auto& p = fwd.pose[fwd.update_scan[s.first->update]];  // forward: visit order = scan order
    io::draw_points(img, geo, {{p.x(), p.y()}}, {0, 170, 0}, 4);
  }
  io::write_color_png(dir + "map.png", img);
}

// Kidnappings and other losses as augmented MCL saw them: where the scans
// stopped fitting, how many random particles it took and how far it went.
Json searches_json(const PassStory& s, double t0) {
  Json out = Json::array();
  for (const auto& sr : s.searches)
    out.push_back({{"time_s", sr.from->t - t0}, {"distance_m", sr.from->distance},
                   {"end_time_s", sr.to->t - t0}, {"end_distance_m", sr.to->distance},
                   {"injected", sr.injected}});
  return out;
}

Json lost_json(const PassStory& s, double t0) {
  Json out = Json::array();
  for (const auto& [lost, found] : s.recoveries) {
    Json l = {{"time_s", lost->t - t0}, {"distance_m", lost->distance}, {"recovered", found != nullptr}};
    if (found) {
      l["recovered_time_s"] = found->t - t0;
      l["recovered_distance_m"] = found->distance;
      l["recovery_m"] = found->distance - lost->distance;
    }
    out.push_back(l);
  }
  return out;
}

Json final_json(const localization::Estimate& last) {
  Json fin = {{"pose", {last.pose.x(), last.pose.y(), last.pose.phi()}}, {"xy_std", last.xy_std},
              {"yaw_std", last.theta_std}, {"weight", last.weight}, {"fit", last.quality},
              {"clusters", last.clusters}, {"ambiguous", last.ambiguous}};
  if (last.second_weight > 0) {
    fin["second"] = {last.second.x(), last.second.y(), last.second.phi()};
    fin["second_weight"] = last.second_weight;
    fin["second_fit"] = last.second_quality;
  }
  return fin;
}

// Per update: time since the first scan, odometry travel, particles, fit,
// random particles injected; the main place's share of the belief, the
// next place's, the rivals followed.
Json per_update_json(const std::vector<localization::UpdateRecord>& history, double t0) {
  Json per = {{"time_s", Json::array()}, {"distance_m", Json::array()}, {"particles", Json::array()},
              {"fit", Json::array()},    {"injected", Json::array()},   {"weight", Json::array()},
              {"second_weight", Json::array()}, {"rivals", Json::array()}, {"cloud_fit", Json::array()}, {"coasting", Json::array()}};
  for (const auto& r : history) {
    per["time_s"].push_back(r.t - t0), per["distance_m"].push_back(r.distance);
    per["particles"].push_back(r.particles), per["fit"].push_back(r.estimate.quality);
    per["cloud_fit"].push_back(r.quality);
    per["coasting"].push_back(r.coasting ? 1 : 0);
    per["injected"].push_back(r.injected), per["weight"].push_back(r.estimate.weight);
    per["second_weight"].push_back(r.estimate.second_weight), per["rivals"].push_back(r.estimate.rivals);
  }
  return per;
}

// Seconds: of data, loading the map, the forward pass.
struct Timing {
  double data_s = 0, map_s = 0, forward_s = 0;
};

// summary.json's "localization" object.
Json summary_json(const LocalizeStageOptions& o, const FieldMap& map, const Start& start, const Pass& fwd,
                  const PassStory& s, const Backfilled& traj, const Timing& timing, const LocalizeStageResult& result,
                  double t0) {
  const auto& g = map.grid();
  const auto& last = fwd.last;
  Json j;
  j["map"] = o.map;
  j["map_info"] = {{"resolution", g.resolution}, {"width", g.width}, {"height", g.height}, {"origin_x", g.origin_x},
                   {"origin_y", g.origin_y}, {"obstacle_cells", map.obstacle_cells()},
                   {"free_area_m2", map.free_area()}};
  j["mode"] = start.global ? "global" : "tracking";
  if (!start.global) j["initial"] = {start.pose.x(), start.pose.y(), start.pose.phi()};
  j["scans"] = fwd.scans.size();
  j["updates"] = fwd.history.size();
  j["converged"] = s.first != nullptr;
  j["convergence"] = Json::object();
  if (s.first)
    j["convergence"] = {{"time_s", s.first->t - t0}, {"distance_m", s.first->distance}, {"stamp", s.first->t},
                        {"update", s.first->update}, {"scan", fwd.update_scan[s.first->update]}};
  j["converged_at_end"] = last.converged;
  j["ambiguous_distance_m"] = s.ambiguous_distance;
  j["alike_distance_m"] = s.alike_distance;
  j["searches"] = searches_json(s, t0);
  j["lost"] = lost_json(s, t0);
  j["final"] = final_json(last);
  j["best_fit"] = s.best_fit;
  j["backfilled_scans"] = traj.backfilled;
  j["smoothed_scans"] = traj.smoothed;
  j["unvouched_scans"] = std::count(traj.vouched.begin(), traj.vouched.end(), 0);
  j["per_update"] = per_update_json(fwd.history, t0);
  j["final_particles"] = fwd.final_particles;
  j["distance_m"] = s.travelled;
  j["data_s"] = timing.data_s;
  j["map_s"] = timing.map_s;
  j["forward_s"] = timing.forward_s;
  j["seconds"] = result.seconds;
  j["x_real_time"] = result.seconds > 0 ? timing.data_s / result.seconds : 0.0;
  j["warnings"] = result.warnings;
  return j;
}

}  // namespace

LocalizeStageResult run_localize_stage(const LocalizeStageOptions& o, const odometry::MotionNoise& noise,
                                       double expected_resolution, const io::SensorLog& log,
                                       const std::vector<odometry::TimedPose>& odo, const RunContext& run) {
  const auto t_start = Clock::now();
  LocalizeStageResult result;
  const std::string dir = run.dir + "/";
  fs::create_directories(dir);
  auto map = load_field_map(o.map, o.field, expected_resolution, result.warnings);
  Timing timing;
  timing.map_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  const Start start = start_of(o, *map, result.warnings);
  localization::LocalizerOptions lo = o.filter;
  lo.seed = static_cast<unsigned long long>(o.seed);
  std::vector<odometry::TimedPose> online;
  const Pass fwd = run_forward(*map, o, lo, noise, log, odo, start, run, dir, online);
  timing.forward_s = std::chrono::duration<double>(Clock::now() - t_start).count() - timing.map_s;
  const std::size_t m = fwd.scans.size();

  Backfilled traj = backfill_unconverged(*map, o, noise, log, odo, fwd);
  traj.smoothed = smooth_backwards(*map, o, noise, log, odo, fwd, traj);
  result.trajectory.reserve(m);
  for (std::size_t i = 0; i < m; ++i) result.trajectory.push_back({odo[i].t, traj.pose[i]});

  const double t0 = odo[0].t;
  const PassStory story = story_of(fwd, lo.convergence, o);
  warn_about(story, fwd.last, lo.convergence, o, t0, result.warnings);
  if (!run.quiet) print_story(fwd, story, t0, timing.forward_s);

  result.map_geo = georef(map->grid());
  write_map_image(dir, *map, result.map_geo, result.trajectory, fwd, story);
  io::write_tum(dir + "trajectory_online.tum", to_tum(online), "localization: the estimate as known at each stamp");

  result.seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  timing.data_s = odo[m - 1].t - t0;
  result.summary = summary_json(o, *map, start, fwd, story, traj, timing, result, t0);
  return result;
}

}  // namespace slam::pipeline
