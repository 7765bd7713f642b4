#include "slam/sim/simulator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "slam/io/atomic_file.hpp"
#include "slam/io/carmen.hpp"
#include "slam/io/error.hpp"
#include "slam/io/images.hpp"
#include "slam/io/json_file.hpp"
#include "slam/io/map_image.hpp"
#include "slam/io/npz.hpp"
#include "slam/io/tum.hpp"
#include "slam/sim/floor_texture.hpp"
#include "slam/sim/kinect_render.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/sim/raycast.hpp"
#include "slam/sim/sensors.hpp"
#include "slam/sim/trajectory.hpp"
#include "slam/odometry/wheel_odometry.hpp"

namespace slam::sim {
namespace fs = std::filesystem;
using io::NpyArray;

namespace {

std::vector<double> absolute(const std::vector<double>& t, double t0) {
  std::vector<double> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = t0 + t[i];
  return out;
}

io::GeoRef geo_ref(double resolution, V2 origin) {
  io::GeoRef g;
  g.resolution = resolution;
  g.origin_x = origin.x, g.origin_y = origin.y;
  return g;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

io::Json rgb_json(Rgb c) { return {c.r, c.g, c.b}; }

io::Json pose_json(const mrpt::poses::CPose2D& p) { return {p.x(), p.y(), p.phi()}; }

double segment_distance(V2 p, V2 a, V2 b) {
  const V2 e = b - a;
  const double l2 = dot(e, e);
  const double s = l2 > 0 ? std::clamp(dot(p - a, e) / l2, 0.0, 1.0) : 0.0;
  return norm(p - (a + s * e));
}

/// Signed distance from p to a box's outline (negative inside).
double box_distance(const Box& b, V2 p) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const V2 q = p - b.center;
  const double u = std::abs(c * q.x + s * q.y) - b.size.x / 2, v = std::abs(-s * q.x + c * q.y) - b.size.y / 2;
  return std::hypot(std::max(u, 0.0), std::max(v, 0.0)) + std::min(std::max(u, v), 0.0);
}

/// Distance from p to the nearest wall or obstacle outline.
double clearance(const World& w, V2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& s : w.walls) d = std::min(d, segment_distance(p, s.a, s.b));
  for (const auto& c : w.cylinders) d = std::min(d, norm(p - c.center) - c.radius);
  for (const auto& b : w.boxes) d = std::min(d, box_distance(b, p));
  return d;
}

/// ROS map_server occupancy: 0 occupied, 254 free (reachable from the start
/// by 4-connected flood fill), 205 unknown; row 0 is the top (max y).
std::vector<std::uint8_t> occupancy(const World& w, V2 start, int& width, int& height) {
  const double res = w.occupancy_resolution;
  width = std::max(1, static_cast<int>(std::ceil((w.hi.x - w.lo.x) / res)));
  height = std::max(1, static_cast<int>(std::ceil((w.hi.y - w.lo.y) / res)));
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(width) * height, 0);  // rows from lo.y up; 1 = occupied
  auto cell = [&](int c, int r) -> std::uint8_t& { return occ[static_cast<std::size_t>(r) * width + c]; };
  // A cell is occupied when a surface passes within half a cell (the cell's inscribed disc,
  // widened to its corners so thin walls never leave gaps): the same as clearance() <= thr,
  // tested primitive by primitive over the cells near it (large worlds have thousands).
  const double thr = res * 0.7072;
  auto mark = [&](V2 lo, V2 hi, const std::function<double(V2)>& distance) {
    const int c0 = std::max(0, static_cast<int>(std::floor((lo.x - thr - w.lo.x) / res - 0.5)));
    const int c1 = std::min(width - 1, static_cast<int>(std::ceil((hi.x + thr - w.lo.x) / res - 0.5)));
    const int r0 = std::max(0, static_cast<int>(std::floor((lo.y - thr - w.lo.y) / res - 0.5)));
    const int r1 = std::min(height - 1, static_cast<int>(std::ceil((hi.y + thr - w.lo.y) / res - 0.5)));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        if (!cell(c, r) && distance({w.lo.x + (c + 0.5) * res, w.lo.y + (r + 0.5) * res}) <= thr) cell(c, r) = 1;
  };
  for (const auto& s : w.walls)
    mark({std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y)}, {std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)},
         [&](V2 p) { return segment_distance(p, s.a, s.b); });
  for (const auto& cy : w.cylinders)
    mark(cy.center - V2{cy.radius, cy.radius}, cy.center + V2{cy.radius, cy.radius},
         [&](V2 p) { return norm(p - cy.center) - cy.radius; });
  for (const auto& b : w.boxes) {
    const double h = 0.5 * std::hypot(b.size.x, b.size.y);
    mark(b.center - V2{h, h}, b.center + V2{h, h}, [&](V2 p) { return box_distance(b, p); });
  }
  std::vector<std::uint8_t> out(occ.size(), 205);
  const int c0 = static_cast<int>((start.x - w.lo.x) / res), r0 = static_cast<int>((start.y - w.lo.y) / res);
  std::vector<std::pair<int, int>> stack;
  if (c0 >= 0 && c0 < width && r0 >= 0 && r0 < height && !cell(c0, r0)) stack.push_back({c0, r0});
  std::vector<std::uint8_t> seen(occ.size(), 0);
  while (!stack.empty()) {
    const auto [c, r] = stack.back();
    stack.pop_back();
    const std::size_t k = static_cast<std::size_t>(r) * width + c;
    if (seen[k]) continue;
    seen[k] = 1;
    out[k] = 254;
    const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
    for (int n = 0; n < 4; ++n) {
      const int cc = c + dc[n], rr = r + dr[n];
      if (cc >= 0 && cc < width && rr >= 0 && rr < height && !cell(cc, rr) &&
          !seen[static_cast<std::size_t>(rr) * width + cc])
        stack.push_back({cc, rr});
    }
  }
  for (std::size_t k = 0; k < occ.size(); ++k)
    if (occ[k]) out[k] = 0;
  // Flip so the first image row is the top of the map.
  std::vector<std::uint8_t> img(out.size());
  for (int r = 0; r < height; ++r)
    std::copy_n(&out[static_cast<std::size_t>(r) * width], width, &img[static_cast<std::size_t>(height - 1 - r) * width]);
  return img;
}


std::vector<io::TumPose> poses_at(const TrueMotion& m, const std::vector<double>& t, double t0) {
  std::vector<io::TumPose> out;
  out.reserve(t.size());
  for (double s : t) out.push_back({t0 + s, m.pose3d(s)});
  return out;
}

/// Removes images of an earlier, longer run so the folder holds exactly this run.
void remove_stale(const fs::path& dir, const std::string& prefix, std::size_t count) {
  if (!fs::is_directory(dir)) return;
  const std::regex re(prefix + "_([0-9]+)\\.png");
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, re) && std::stoull(m[1]) > count) fs::remove(e.path());
  }
}

io::Json robot_json(const Scenario& sc, const EncoderData& enc) {
  const auto& r = sc.robot;
  return {{"meters_per_tick", r.meters_per_tick},
          {"track_width", r.track_width},
          {"wheelbase", r.wheelbase},
          {"wheel_scale_FR_FL_RR_RL", {enc.scale[0], enc.scale[1], enc.scale[2], enc.scale[3]}}};
}

io::Json imu_json(const Scenario& sc, const SimSummary& s, const ImuData& imu) {
  return {{"position", {0, 0, 0}},
          {"rate", sc.imu.clock.rate},
          {"gyro_noise", sc.imu.gyro_noise},
          {"gyro_bias_walk", sc.imu.gyro_bias_walk},
          {"gyro_bias_initial", {imu.gyro_bias0[0], imu.gyro_bias0[1], imu.gyro_bias0[2]}},
          {"accel_noise_g", sc.imu.accel_noise},
          {"accel_bias_g", {imu.accel_bias[0], imu.accel_bias[1], imu.accel_bias[2]}},
          {"samples", s.imu}};
}

io::Json lidar_json(const Scenario& sc, const SimSummary& s) {
  const auto& r = sc.robot;
  const auto& l = sc.lidar;
  return {{"x", r.lidar_x}, {"y", r.lidar_y}, {"z", r.lidar_z}, {"roll", 0}, {"pitch", 0}, {"yaw", 0},
          {"rate", l.clock.rate}, {"beams", l.beams}, {"angle_min", l.angle_min}, {"angle_increment", l.increment},
          {"range_min", l.range_min}, {"range_max", l.range_max}, {"range_noise", l.range_noise},
          {"dropout", l.dropout}, {"dropout_value", 0}, {"no_return_value", l.range_max},
          {"valid", "range_min <= r < range_max"}, {"scans", s.scans}};
}

io::Json kinect_json(const Scenario& sc, const SimSummary& s) {
  const auto& k = sc.robot.kinect;
  return {{"x", k.x}, {"y", k.y}, {"z", k.z}, {"roll", k.roll}, {"pitch", k.pitch}, {"yaw", k.yaw},
          {"rotation_order", "ZYX (yaw, pitch, roll); positive pitch looks down"},
          {"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
          {"rate", sc.kinect.clock.rate}, {"min_depth", sc.kinect.min_depth}, {"max_depth", sc.kinect.max_depth},
          {"invalid_disparity", kInvalidDisparity}, {"disparity_frames", s.disparity}, {"rgb_frames", s.rgb}};
}

/// ground_truth/world.json: what a user needs to know about the data set
/// (generator, sensors and their mounts, the world's parts, teleports).
io::Json world_json(const Scenario& sc, const SimSummary& s, const EncoderData& enc, const ImuData& imu,
                    const std::vector<Jump>& jumps) {
  io::Json ramps = io::Json::array(), teleports = io::Json::array();
  for (const auto& rp : sc.world.ramps)
    ramps.push_back({{"center", {rp.center.x, rp.center.y}}, {"length", rp.length}, {"width", rp.width},
                     {"yaw", rp.yaw}, {"rise", rp.rise}, {"flat", rp.flat}, {"side_color", rgb_json(rp.side_color)}});
  for (const auto& j : jumps)
    teleports.push_back({{"stamp", sc.start_time + j.t}, {"from", pose_json(j.from)}, {"to", pose_json(j.to)}});
  return {{"generator", "slam_sim"},
          {"format", sc.output.format == OutputOptions::Format::Carmen ? "carmen" : "ece276a"},
          {"name", sc.name},
          {"seed", sc.seed},
          {"dataset", sc.dataset},
          {"start_time", sc.start_time},
          {"duration", s.duration},
          {"path_length", s.path_length},
          {"frames", "world: x-y floor plane, z up; body: x forward, y left, z up, origin on the floor between the "
                     "wheels; poses in ground_truth/*.tum are body poses"},
          {"robot", robot_json(sc, enc)},
          {"encoders", {{"rate", sc.encoders.clock.rate}, {"jitter", sc.encoders.clock.jitter},
                        {"slip_std", sc.encoders.slip_std}, {"samples", s.encoders}}},
          {"imu", imu_json(sc, s, imu)},
          {"lidar", lidar_json(sc, s)},
          {"kinect", kinect_json(sc, s)},
          {"walls", sc.world.walls.size()},
          {"boxes", sc.world.boxes.size()},
          {"cylinders", sc.world.cylinders.size()},
          {"ramps", std::move(ramps)},
          {"teleports", std::move(teleports)},
          {"min_clearance", s.min_clearance}};
}

/// The run as a CARMEN log: ODOM lines at the encoder stamps (the encoders'
/// dead reckoning, the drift a real platform books), ROBOTLASER1 lines at the
/// lidar stamps carrying the odometry pose interpolated there.
void write_carmen_log(const std::string& path, const Scenario& sc, const EncoderData& enc, const ImuData& imu,
                      const LidarData& lidar) {
  const double t0 = sc.start_time;
  io::SensorLog in;
  const std::size_t n = enc.t.size();
  for (std::size_t i = 0; i < n; ++i)
    in.encoders.push_back({t0 + enc.t[i], enc.counts[i], enc.counts[n + i], enc.counts[2 * n + i], enc.counts[3 * n + i]});
  if (sc.output.carmen_imu)
    for (std::size_t i = 0; i < imu.t.size(); ++i) {
      auto m = mrpt::obs::CObservationIMU::Create();
      m->timestamp = io::from_seconds(t0 + imu.t[i]);
      m->set(mrpt::obs::IMU_WZ, imu.gyro[2 * imu.t.size() + i]);
      in.imu.push_back(m);
    }
  odometry::OdometryOptions oo;
  oo.meters_per_tick = sc.robot.meters_per_tick;
  oo.track_width = sc.robot.track_width;
  oo.use_imu = sc.output.carmen_imu;
  const auto steps = odometry::motion_steps(in, oo);
  const auto odo = odometry::dead_reckoning(steps);
  io::SensorLog log;
  for (std::size_t i = 0; i < odo.size(); ++i) {
    auto m = mrpt::obs::CObservationOdometry::Create();
    m->timestamp = io::from_seconds(odo[i].t);
    m->odometry = odo[i].pose;
    m->hasVelocities = true;
    if (i > 0) m->velocityLocal = mrpt::math::TTwist2D(steps[i - 1].v, 0, steps[i - 1].w);
    log.odometry.push_back(m);
  }
  const auto& L = sc.lidar;
  const std::size_t k = lidar.t.size();
  const double aperture = (L.beams - 1) * L.increment;
  for (std::size_t j = 0; j < k; ++j) {
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    scan->timestamp = io::from_seconds(t0 + lidar.t[j]);
    scan->aperture = static_cast<float>(aperture);
    scan->rightToLeft = true;
    scan->maxRange = static_cast<float>(L.range_max);
    scan->sensorPose = mrpt::poses::CPose3D(sc.robot.lidar_x, sc.robot.lidar_y, 0, L.angle_min + aperture / 2, 0, 0);
    scan->resizeScan(static_cast<std::size_t>(L.beams));
    for (int b = 0; b < L.beams; ++b) {
      const float r = lidar.ranges[static_cast<std::size_t>(b) * k + j];
      scan->setScanRange(static_cast<std::size_t>(b), r);
      scan->setScanRangeValidity(static_cast<std::size_t>(b), r >= L.range_min && r < L.range_max);
    }
    log.scans.push_back(scan);
    log.scan_odometry.push_back(odometry::interpolate(odo, t0 + lidar.t[j]));
  }
  io::CarmenWriteOptions wo;
  wo.robot_laser = true;
  wo.hostname = "slam_sim";
  wo.header = {"slam_sim world '" + sc.name + "' (seed " + std::to_string(sc.seed) + "): " + std::to_string(k) +
                   " scans of " + std::to_string(L.beams) + " beams",
               "laser at x " + num(sc.robot.lidar_x) + " y " + num(sc.robot.lidar_y) +
                   " m on the robot (give it to slam_app as robot.lidar_x / lidar_y); odometry from the wheel encoders" +
                   (sc.output.carmen_imu ? " and the gyro" : ""),
               "ground truth: ground_truth/lidar.tum (body pose at each scan stamp)"};
  io::write_carmen(path, log, wo);
}

/// Path length of the body centre (planar poses at 20 Hz; a teleport is no
/// travel) and the closest the body comes to a wall or obstacle.
void path_summary(const Scenario& sc, const TrueMotion& motion, SimSummary& sum) {
  // Path length of the body centre, from the planar poses at 20 Hz.
  auto prev = motion.pose2d(0);
  sum.min_clearance = std::numeric_limits<double>::infinity();
  double worst_t = 0;
  std::size_t next_jump = 0;
  for (double t = 0.05; t <= motion.duration(); t += 0.05) {
    const auto p = motion.pose2d(t);
    bool jumped = false;  // a teleport is no travel
    while (next_jump < motion.jumps().size() && motion.jumps()[next_jump].t <= t) ++next_jump, jumped = true;
    if (!jumped) sum.path_length += std::hypot(p.x() - prev.x(), p.y() - prev.y());
    prev = p;
    const double c = clearance(sc.world, {p.x(), p.y()});
    if (c < sum.min_clearance) sum.min_clearance = c, worst_t = t;
  }
  if (sum.min_clearance < 0.3)
    sum.warnings.push_back("the path passes " + num(sum.min_clearance) + " m from a wall or obstacle at t = " +
                           num(worst_t) + " s (the robot is ~0.3 m in radius)");
}

/// The Kinect streams' stamps (run time), disparity and RGB on their own clocks.
void kinect_stamps(const Scenario& sc, const TrueMotion& motion, std::vector<double>& td, std::vector<double>& tr) {
  std::mt19937_64 clock_d(stream_seed(sc.seed, "kinect/disparity_clock"));
  std::mt19937_64 clock_r(stream_seed(sc.seed, "kinect/rgb_clock"));
  td = make_stamps(sc.kinect.clock, motion.duration(), clock_d);
  ClockOptions rc = sc.kinect.clock;
  rc.start_delay += sc.kinect.rgb_offset;
  tr = make_stamps(rc, motion.duration(), clock_r);
  if (sc.kinect.max_frames > 0) {
    td.resize(std::min<std::size_t>(td.size(), sc.kinect.max_frames));
    tr.resize(std::min<std::size_t>(tr.size(), sc.kinect.max_frames));
  }
}

/// Renders and writes every frame, each at its own true pose, in parallel.
void render_kinect_frames(const Scenario& sc, const TrueMotion& motion, const Scene& scene, const std::vector<double>& td,
                          const std::vector<double>& tr, const fs::path& ddir, const fs::path& rdir,
                          const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  const std::string N = std::to_string(sc.dataset);
  fs::create_directories(ddir);
  fs::create_directories(rdir);
  const std::uint64_t kseed = stream_seed(sc.seed, "kinect");
  const std::size_t total = td.size() + tr.size();
  std::mutex m;
  std::size_t done = 0;
  parallel::for_each(total, [&](std::size_t f) {
    if (f < td.size()) {
      std::mt19937_64 rng(stream_seed(kseed, "disparity" + std::to_string(f)));
      const auto img = render_disparity(scene, sc.robot.kinect, motion.pose3d(td[f]), sc.kinect, rng);
      io::write_depth_png((ddir / ("disparity" + N + "_" + std::to_string(f + 1) + ".png")).string(), img);
    } else {
      const std::size_t g = f - td.size();
      const auto img = render_rgb(scene, sc.robot.kinect, motion.pose3d(tr[g]), sc.kinect);
      io::write_color_png((rdir / ("rgb" + N + "_" + std::to_string(g + 1) + ".png")).string(), img);
    }
    std::lock_guard<std::mutex> lock(m);
    progress("kinect frames", ++done, total);
  });
}

/// ground_truth/: the true poses at every sensor stamp and per stream (TUM),
/// the true occupancy map and floor colour (map_server PNG + YAML).
/// `stamps`: encoders, IMU, lidar, disparity, RGB (run time).
void write_ground_truth(const Scenario& sc, const TrueMotion& motion, const FloorTexture& floor, const fs::path& gt,
                        const std::array<const std::vector<double>*, 5>& stamps) {
  const double t0 = sc.start_time;
  const auto& lidar_t = *stamps[2];
  const auto& td = *stamps[3];
  const auto& tr = *stamps[4];
  std::vector<double> all = *stamps[0];
  for (std::size_t k = 1; k < stamps.size(); ++k) all.insert(all.end(), stamps[k]->begin(), stamps[k]->end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  const std::string body = "true body pose (x forward, y left, z up; origin on the floor) in the world frame";
  io::write_tum((gt / "trajectory.tum").string(), poses_at(motion, all, t0), body + " at every sensor stamp");
  io::write_tum((gt / "lidar.tum").string(), poses_at(motion, lidar_t, t0), body + " at each Hokuyo stamp");
  io::write_tum((gt / "disparity.tum").string(), poses_at(motion, td, t0), body + " at each disparity stamp");
  io::write_tum((gt / "rgb.tum").string(), poses_at(motion, tr, t0), body + " at each RGB stamp");

  const auto start = motion.pose2d(0);
  int ow = 0, oh = 0;
  const auto occ = occupancy(sc.world, {start.x(), start.y()}, ow, oh);
  io::write_gray_image((gt / "occupancy.png").string(), ow, oh, occ);
  io::write_map_yaml((gt / "occupancy.yaml").string(), "occupancy.png", geo_ref(sc.world.occupancy_resolution, sc.world.lo),
                     {"true occupancy (ROS map_server): black occupied, white free (reachable), grey unknown"});
  io::ColorImage tex;
  tex.width = floor.width;
  tex.height = floor.height;
  tex.rgb.resize(floor.rgb.size());
  const std::size_t row = static_cast<std::size_t>(floor.width) * 3;
  for (int r = 0; r < floor.height; ++r)
    std::copy_n(&floor.rgb[r * row], row, &tex.rgb[(floor.height - 1 - r) * row]);
  io::write_color_png((gt / "floor_texture.png").string(), tex);
  io::write_map_yaml((gt / "floor_texture.yaml").string(), "floor_texture.png", geo_ref(floor.resolution, floor.origin),
                     {"true floor colour seen from above; row 0 is the top (max y), origin is the lower-left corner", false});
}

/// Encoders<N>.npz and Imu<N>.npz (ECE276A layout, absolute stamps).
void write_encoder_and_imu_npz(const fs::path& out, const std::string& N, double t0, const EncoderData& enc,
                               const ImuData& imu) {
  io::write_npz((out / ("Encoders" + N + ".npz")).string(),
                {{"counts", NpyArray::from_int16(enc.counts, {4, enc.t.size()})},
                 {"time_stamps", NpyArray::from_double(absolute(enc.t, t0), {enc.t.size()})}},
                true);
  io::write_npz((out / ("Imu" + N + ".npz")).string(),
                {{"angular_velocity", NpyArray::from_double(imu.gyro, {3, imu.t.size()})},
                 {"linear_acceleration", NpyArray::from_double(imu.accel, {3, imu.t.size()})},
                 {"time_stamps", NpyArray::from_double(absolute(imu.t, t0), {imu.t.size()})}},
                true);
}

/// Hokuyo<N>.npz (ECE276A layout, absolute stamps).
void write_hokuyo_npz(const fs::path& out, const std::string& N, double t0, const LidarOptions& L, const LidarData& lidar) {
  io::write_npz((out / ("Hokuyo" + N + ".npz")).string(),
                {{"angle_min", NpyArray::scalar(L.angle_min)},
                 {"angle_max", NpyArray::scalar(L.angle_min + (L.beams - 1) * L.increment)},
                 {"angle_increment", NpyArray::scalar(L.increment)},
                 {"range_min", NpyArray::scalar(L.range_min)},
                 {"range_max", NpyArray::scalar(L.range_max)},
                 {"ranges", NpyArray::from_float(lidar.ranges, {static_cast<std::size_t>(L.beams), lidar.t.size()})},
                 {"time_stamps", NpyArray::from_double(absolute(lidar.t, t0), {lidar.t.size()})}},
                true);
}

/// Kinect<N>.npz: the frames' stamps. It needs at least one stamp per stream to load; an empty
/// run keeps the key with no samples.
void write_kinect_npz(const fs::path& out, const std::string& N, double t0, const std::vector<double>& td,
                      const std::vector<double>& tr) {
  io::write_npz((out / ("Kinect" + N + ".npz")).string(),
                {{"disparity_time_stamps", NpyArray::from_double(absolute(td, t0), {td.size()})},
                 {"rgb_time_stamps", NpyArray::from_double(absolute(tr, t0), {tr.size()})}},
                true);
}

void create_output_folder(const fs::path& folder, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) io::fail(out_dir, "cannot create output folder: " + ec.message());
}

}  // namespace

SimSummary simulate(const Scenario& sc, const std::string& out_dir, const SimOptions& opt) {
  const std::function<void(const std::string&, std::size_t, std::size_t)> progress =
      [&](const std::string& stage, std::size_t done, std::size_t total) {
        if (opt.progress) opt.progress(stage, done, total);
      };
  const fs::path out(out_dir), gt = out / "ground_truth";
  create_output_folder(gt, out_dir);
  const std::string N = std::to_string(sc.dataset);
  const double t0 = sc.start_time;

  SimSummary sum;
  progress("motion", 0, 1);
  const TrueMotion motion = make_motion(sc);
  sum.duration = motion.duration();
  path_summary(sc, motion, sum);

  progress("floor texture", 0, 1);
  const FloorTexture floor = make_floor_texture(sc.world);
  const Scene scene(sc.world, &floor);

  progress("encoders", 0, 1);
  const EncoderData enc = simulate_encoders(motion, sc.encoders, sc.robot, sc.seed);
  const ImuData imu = simulate_imu(motion, sc.imu, sc.seed);
  sum.encoders = enc.t.size();
  sum.imu = imu.t.size();
  if (enc.t.size() < 2 || imu.t.size() < 2) io::fail(sc.ini_path, "[motion]: the run is too short to hold sensor data");
  const bool carmen = sc.output.format == OutputOptions::Format::Carmen;
  if (!carmen) write_encoder_and_imu_npz(out, N, t0, enc, imu);

  progress("lidar", 0, 1);
  const LidarData lidar = simulate_lidar(scene, motion, sc.lidar, sc.robot, sc.seed);
  sum.scans = lidar.t.size();
  if (carmen) {
    progress("carmen log", 0, 1);
    write_carmen_log((out / "log.clf.gz").string(), sc, enc, imu, lidar);
  } else {
    write_hokuyo_npz(out, N, t0, sc.lidar, lidar);
  }

  // Kinect: disparity and RGB on their own clocks, each frame rendered at its own true pose.
  std::vector<double> td, tr;
  if (sc.kinect.enabled) kinect_stamps(sc, motion, td, tr);
  sum.disparity = td.size();
  sum.rgb = tr.size();
  const fs::path ddir = out / "dataRGBD" / ("Disparity" + N), rdir = out / "dataRGBD" / ("RGB" + N);
  if (sc.kinect.enabled) render_kinect_frames(sc, motion, scene, td, tr, ddir, rdir, progress);
  remove_stale(ddir, "disparity" + N, td.size());
  remove_stale(rdir, "rgb" + N, tr.size());
  if (!carmen) write_kinect_npz(out, N, t0, td, tr);

  // Ground truth.
  progress("ground truth", 0, 1);
  write_ground_truth(sc, motion, floor, gt, {&enc.t, &imu.t, &lidar.t, &td, &tr});
  io::write_json_file((gt / "world.json").string(), world_json(sc, sum, enc, imu, motion.jumps()));
  return sum;
}

}  // namespace slam::sim
