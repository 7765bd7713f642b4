#include "slam/io/carmen.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string_view>

#include "slam/io/error.hpp"
#include "stamp_order.hpp"

// Why not mrpt::obs::carmen_log_parse_line: it assumes 0.5 deg per beam (a
// 90 deg aperture for 180 beams, where these logs span 180 deg), takes the
// sensor pose from the line (derived logs repeat the robot pose there),
// ignores ODOM lines, keeps PARAM state in a process-wide static, reports
// errors without file or line number, and silently reads a missing time
// stamp as 0. The formats are simple, so we parse them here, strictly.

namespace slam::io {
namespace {

constexpr double kPi = 3.14159265358979323846;
// MRPT stamps are 100 ns ticks in an int64 since 1601: stay far inside that.
constexpr double kMaxAbsStamp = 1e11;
// No laser measures kilometres; larger values are corrupt (and overflow float).
constexpr double kMaxAbsRange = 1e6;
// The longest real lines (ROBOTLASER1 with a few thousand beams and
// remissions) are tens of KiB; a longer "line" is not CARMEN text (a binary
// file, /dev/zero) and must not grow a buffer without bound.
constexpr std::size_t kMaxLineBytes = 4 << 20;

// Message types we know and deliberately do not use.
bool known_skipped(std::string_view type) {
  static const char* const names[] = {
      "NEFF", "TRUEPOS", "SYNC", "RAWLASER1", "RAWLASER2", "RAWLASER3", "RAWLASER4", "LASER3", "LASER4", "LASER5",
      "ROBOTLASER0", "SONAR", "BUMPER", "SCANMARK", "POSITIONLASER", "GPSNMEAGGA", "GPSNMEARMC", "VECTORMOVE",
      "ROBOTVELOCITY", "FOLLOWTRAJECTORY", "BASEVELOCITY", "IMU", "UNKNOWN_ENTRY", "LOCALIZEPOS", "GLOBALPOS"};
  return std::any_of(std::begin(names), std::end(names), [&](const char* n) { return type == n; });
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

// Locale-independent, whole-token number parse.
bool parse_double(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string shown(std::string_view s) {
  std::string out(s.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return s.size() > 40 ? out + "..." : out;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

using detail::StampOrder;

class Parser {
 public:
  Parser(const CarmenOptions& o, std::string name)
      : o_(o), name_(std::move(name)), file_(std::filesystem::path(name_).filename().string()) {
    log_.source = name_;
  }

  void line(std::string_view text, std::size_t number) {
    line_ = number;
    if (text.size() > kMaxLineBytes) too_long();
    split(text, tok_);
    if (tok_.empty() || tok_[0].front() == '#') {
      if (!tok_.empty()) comment(text);
      return;
    }
    const std::string_view type = tok_[0];
    for (char c : type)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f)
        bad("binary data, not a CARMEN text line (is this a CARMEN log?)");
    if (type == "FLASER") flaser(false);
    else if (type == "RLASER") o_.rear_laser ? flaser(true) : skip_rear(type);
    else if (type == "ROBOTLASER1") robotlaser(false);
    else if (type == "ROBOTLASER2") o_.rear_laser ? robotlaser(true) : skip_rear(type);
    else if (type == "ODOM") odom();
    else if (type == "PARAM") param();
    else if (!known_skipped(type)) ++unknown_[shown(type)];
  }

  SensorLog finish() {
    if (log_.scans.empty()) {
      std::string why = "no laser scans (FLASER or ROBOTLASER1 lines)";
      if (rear_skipped_) why += "; " + std::to_string(rear_skipped_) + " rear-laser lines skipped (rear_laser is off)";
      fail(name_, why);
    }
    if (scan_order_.back)
      warn("scan time stamps run backwards " + std::to_string(scan_order_.back) + " times (max " +
           fmt(scan_order_.max_back) + " s); kept file order");
    if (odom_order_.back)
      warn("ODOM time stamps run backwards " + std::to_string(odom_order_.back) + " times (max " +
           fmt(odom_order_.max_back) + " s); kept file order");
    if (rear_skipped_) warn("skipped " + std::to_string(rear_skipped_) + " rear-laser lines (rear_laser is off)");
    if (empty_scans_) warn("skipped " + std::to_string(empty_scans_) + " laser lines with 0 beams");
    if (!unknown_.empty()) {
      std::size_t total = 0;
      std::string list;
      std::size_t shown_types = 0;
      for (const auto& [type, count] : unknown_) {
        total += count;
        if (shown_types++ < 10) list += (list.empty() ? "" : ", ") + type + " x" + std::to_string(count);
      }
      if (unknown_.size() > 10) list += ", ...";
      warn("skipped " + std::to_string(total) + " lines of unknown message types (" + list + ")");
    }
    return std::move(log_);
  }

 private:
  [[noreturn]] void bad(const std::string& what) const { fail(name_, "line " + std::to_string(line_) + ": " + what); }

  void warn(const std::string& w) {
    const std::string text = file_ + ": " + w;
    if (std::find(log_.warnings.begin(), log_.warnings.end(), text) == log_.warnings.end())
      log_.warnings.push_back(text);
  }

  // Field i (0 = message type) as a finite number.
  double number(std::size_t i, const char* what) const {
    double v = 0;
    if (!parse_double(tok_[i], v))
      bad(std::string(tok_[0]) + ": field " + std::to_string(i + 1) + " (" + what + ") '" + shown(tok_[i]) +
          "' is not a number");
    if (!std::isfinite(v))
      bad(std::string(tok_[0]) + ": field " + std::to_string(i + 1) + " (" + what + ") is not finite ('" +
          shown(tok_[i]) + "')");
    return v;
  }

  double stamp(std::size_t i) const {
    const double t = number(i, "ipc_timestamp");
    if (std::abs(t) > kMaxAbsStamp) bad(std::string(tok_[0]) + ": time stamp " + shown(tok_[i]) + " is out of range");
    return t;
  }

  // Field i as a count, at most `limit` (what the rest of the line can hold).
  std::size_t count(std::size_t i, const char* what, std::size_t limit) const {
    const std::string_view s = tok_[i];
    std::size_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      bad(std::string(tok_[0]) + ": field " + std::to_string(i + 1) + " (" + what + ") '" + shown(s) +
          "' is not a non-negative integer");
    if (v > limit)
      bad(std::string(tok_[0]) + ": " + what + " = " + std::to_string(v) + " but the line has only " +
          std::to_string(tok_.size()) + " fields");
    return v;
  }

  void need_fields(std::size_t want, const std::string& layout) const {
    if (tok_.size() != want)
      bad(std::string(tok_[0]) + ": expected " + std::to_string(want) + " fields (" + layout + "), got " +
          std::to_string(tok_.size()));
  }

  double log_max_range(bool rear) const {
    const auto it = params_.find(rear ? "robot_rear_laser_max" : "robot_front_laser_max");
    if (it != params_.end()) return it->second;
    if (!rear && header_max_range_ > 0) return header_max_range_;
    return o_.default_max_range;
  }

  void skip_rear(std::string_view) { ++rear_skipped_; }

 public:
  [[noreturn]] void too_long() const {
    bad("longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB without a line break: not a CARMEN text log");
  }
  void set_line(std::size_t number) { line_ = number; }

 private:

  // Ranges in fields [first, first + n) into a scan spanning `aperture`,
  // whose first beam points `start_yaw` + aperture/2 off the laser's axis.
  void add_scan(bool rear, const std::string& label, std::size_t first, std::size_t n, double aperture,
                double yaw_offset, double max_range, const mrpt::poses::CPose2D& robot, double t) {
    if (n == 0) {
      ++empty_scans_;
      return;
    }
    auto scan = mrpt::obs::CObservation2DRangeScan::Create();
    scan->sensorLabel = label;
    scan->timestamp = from_seconds(t);
    scan->aperture = static_cast<float>(aperture);
    scan->rightToLeft = true;
    scan->maxRange = static_cast<float>(std::min(max_range, kMaxAbsRange));
    const double x = rear ? o_.rear_laser_x : o_.laser_x;
    const double y = rear ? o_.rear_laser_y : o_.laser_y;
    const double yaw = (rear ? o_.rear_laser_yaw : o_.laser_yaw) + yaw_offset;
    scan->sensorPose = mrpt::poses::CPose3D(x, y, 0.0, yaw, 0.0, 0.0);
    scan->resizeScan(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double r = number(first + k, "range");
      if (std::abs(r) > kMaxAbsRange) bad(std::string(tok_[0]) + ": range " + shown(tok_[first + k]) + " is implausible");
      scan->setScanRange(k, static_cast<float>(r));
      scan->setScanRangeValidity(k, r > 0 && r < max_range);
    }
    scan_order_.add(t);
    log_.scans.push_back(std::move(scan));
    log_.scan_odometry.push_back(robot);
  }

  // FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
  void flaser(bool rear) {
    if (tok_.size() < 2) bad(std::string(tok_[0]) + ": missing beam count");
    const std::size_t n = count(1, "beam count", tok_.size());
    const std::size_t want = n + 11;
    if (tok_.size() != want)
      bad(std::string(tok_[0]) + ": the line says " + std::to_string(n) + " beams, so it needs " +
          std::to_string(want) + " fields (" + std::string(tok_[0]) +
          " n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp), got " +
          std::to_string(tok_.size()));
    const std::size_t p = 2 + n;
    // In the derived logs both pose triples are raw odometry; in CARMEN the
    // first is the robot pose the logger knew at scan time.
    const mrpt::poses::CPose2D robot(number(p, "x"), number(p + 1, "y"), number(p + 2, "theta"));
    for (std::size_t i = p + 3; i < p + 6; ++i) number(i, "odometry pose");
    const double t = stamp(p + 6);
    number(p + 8, "logger_timestamp");
    const double max_range = o_.max_range > 0 ? o_.max_range : log_max_range(rear);
    add_scan(rear, rear ? "RLASER" : "FLASER", 2, n, o_.fov_deg * kPi / 180.0, 0.0, max_range, robot, t);
  }

  // ROBOTLASER1 laser_type start_angle fov resolution max_range accuracy remission_mode
  //   n r_1..r_n m rem_1..rem_m laser_x laser_y laser_theta robot_x robot_y robot_theta
  //   tv rv forward_safety_dist side_safety_dist turn_axis ipc_timestamp hostname logger_timestamp
  void robotlaser(bool rear) {
    const std::string layout =
        "laser_type start_angle fov resolution max_range accuracy remission_mode n ranges m remissions "
        "laser_pose(3) robot_pose(3) tv rv forward_safety side_safety turn_axis ipc_timestamp hostname "
        "logger_timestamp";
    if (tok_.size() < 10) bad(std::string(tok_[0]) + ": too few fields (" + layout + ")");
    const double start = number(2, "start_angle");
    const double fov = number(3, "fov");
    const double resolution = number(4, "angular_resolution");
    const double line_max = number(5, "max_range");
    number(6, "accuracy");
    const std::size_t n = count(8, "beam count", tok_.size());
    if (tok_.size() < 10 + n) bad(std::string(tok_[0]) + ": beam count " + std::to_string(n) + " exceeds the fields");
    const std::size_t m = count(9 + n, "remission count", tok_.size());
    if (tok_.size() != n + m + 24)
      bad(std::string(tok_[0]) + ": with " + std::to_string(n) + " beams and " + std::to_string(m) +
          " remissions the line needs " + std::to_string(n + m + 24) + " fields (" + layout + "), got " +
          std::to_string(tok_.size()));
    for (std::size_t i = 10 + n; i < 10 + n + m; ++i) number(i, "remission");
    const std::size_t p = 10 + n + m;
    for (std::size_t i = p; i < p + 3; ++i) number(i, "laser pose");
    const mrpt::poses::CPose2D robot(number(p + 3, "robot_x"), number(p + 4, "robot_y"), number(p + 5, "robot_theta"));
    for (std::size_t i = p + 6; i < p + 11; ++i) number(i, "velocity/safety field");
    const double t = stamp(p + 11);
    number(p + 13, "logger_timestamp");
    // Beam k points at start + k*resolution; MRPT spreads n beams evenly over
    // [-aperture/2, aperture/2], so aperture = (n-1)*resolution and the
    // asymmetry goes into the sensor yaw.
    double aperture = fov;
    if (n > 1 && resolution > 0) aperture = (static_cast<double>(n) - 1) * resolution;
    if (!(aperture > 0) || aperture > 2 * kPi + 1e-6)
      bad(std::string(tok_[0]) + ": field of view " + fmt(aperture) + " rad is not in (0, 2 pi]");
    const double max_range = o_.max_range > 0 ? o_.max_range : (line_max > 0 ? line_max : log_max_range(rear));
    add_scan(rear, rear ? "RLASER" : "ROBOTLASER1", 9, n, aperture, start + aperture / 2, max_range, robot, t);
  }

  // ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp
  void odom() {
    need_fields(10, "ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp");
    auto obs = mrpt::obs::CObservationOdometry::Create();
    obs->sensorLabel = "ODOM";
    obs->odometry = mrpt::poses::CPose2D(number(1, "x"), number(2, "y"), number(3, "theta"));
    obs->hasVelocities = true;
    obs->velocityLocal = mrpt::math::TTwist2D(number(4, "tv"), 0.0, number(5, "rv"));
    number(6, "accel");
    const double t = stamp(7);
    number(9, "logger_timestamp");
    obs->timestamp = from_seconds(t);
    odom_order_.add(t);
    log_.odometry.push_back(std::move(obs));
  }

  // PARAM name value [ipc_timestamp hostname logger_timestamp]
  void param() {
    if (tok_.size() < 3) bad("PARAM: expected 'PARAM name value ...', got " + std::to_string(tok_.size()) + " fields");
    const std::string key(tok_[1]);
    if (key == "robot_front_laser_max" || key == "robot_rear_laser_max") {
      double v = 0;
      if (!parse_double(tok_[2], v) || !std::isfinite(v) || v <= 0)
        bad("PARAM " + key + ": '" + shown(tok_[2]) + "' is not a positive number");
      params_[key] = v;
    } else if (key == "robot_frontlaser_offset" || key == "robot_rearlaser_offset") {
      const bool rear = key == "robot_rearlaser_offset";
      double v = 0;
      const double configured = rear ? o_.rear_laser_x : o_.laser_x;
      if (parse_double(tok_[2], v) && std::isfinite(v) && std::abs(v - configured) > 1e-6 && (!rear || o_.rear_laser))
        warn("PARAM " + key + " " + shown(tok_[2]) + " differs from the configured laser x offset " + fmt(configured) +
             " m; using the configured offset");
    }
  }

  // The derived logs state scan parameters and the laser tf in comments.
  void comment(std::string_view text) {
    if (text.find("scan params") != std::string_view::npos) {
      const auto p = text.find("range_max=");
      if (p != std::string_view::npos) {
        std::vector<std::string_view> rest;
        split(text.substr(p + 10), rest);
        double v = 0;
        if (!rest.empty() && parse_double(rest[0], v) && std::isfinite(v) && v > 0) header_max_range_ = v;
      }
    }
    const auto tf = text.find("'laser',");
    if (text.find("static tf") != std::string_view::npos && tf != std::string_view::npos) {
      std::string nums(text.substr(tf + 8));
      std::replace(nums.begin(), nums.end(), ',', ' ');
      std::replace(nums.begin(), nums.end(), ')', ' ');
      std::replace(nums.begin(), nums.end(), ']', ' ');
      std::vector<std::string_view> f;
      split(nums, f);
      double x = 0, y = 0, yaw = 0;
      if (f.size() >= 3 && parse_double(f[0], x) && parse_double(f[1], y) && parse_double(f[2], yaw) &&
          (std::abs(x - o_.laser_x) > 1e-6 || std::abs(y - o_.laser_y) > 1e-6 || std::abs(yaw - o_.laser_yaw) > 1e-6))
        warn("header says the laser sits at x " + fmt(x) + " y " + fmt(y) + " yaw " + fmt(yaw) +
             " on the robot but the configured offset is x " + fmt(o_.laser_x) + " y " + fmt(o_.laser_y) + " yaw " +
             fmt(o_.laser_yaw) + "; using the configured offset");
    }
  }

  const CarmenOptions& o_;
  std::string name_, file_;
  SensorLog log_;
  std::size_t line_ = 0;
  std::vector<std::string_view> tok_;
  std::map<std::string, double> params_;
  double header_max_range_ = 0;
  std::map<std::string, std::size_t> unknown_;
  std::size_t rear_skipped_ = 0, empty_scans_ = 0;
  StampOrder scan_order_, odom_order_;
};

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};

}  // namespace

SensorLog parse_carmen_text(const std::string& text, const CarmenOptions& options, const std::string& name) {
  Parser parser(options, name);
  std::size_t start = 0, number = 0;
  const std::string_view all(text);
  while (start < all.size()) {
    std::size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    parser.line(all.substr(start, end - start), ++number);
    start = end + 1;
  }
  return parser.finish();
}

SensorLog load_carmen(const CarmenOptions& options) {
  const std::string& path = options.path;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a CARMEN log");
  // gzread reads gzip and plain files alike. Streamed in chunks, split into
  // lines here (gzgets would cut lines at embedded NULs or its buffer size).
  std::unique_ptr<gzFile_s, GzCloser> f(gzopen(path.c_str(), "rb"));
  if (!f) fail(path, std::string("cannot open: ") + std::strerror(errno));
  gzbuffer(f.get(), 1 << 17);
  Parser parser(options, path);
  std::vector<char> chunk(1 << 20);
  std::string pending;
  std::size_t number = 0;
  for (;;) {
    const int got = gzread(f.get(), chunk.data(), static_cast<unsigned>(chunk.size()));
    // zlib flags a truncated stream (Z_BUF_ERROR) but may still return 0 as
    // at a clean end, so check the error state before trusting the end.
    int err = Z_OK;
    const char* msg = gzerror(f.get(), &err);
    if (got < 0 || (got == 0 && err != Z_OK))
      fail(path, std::string(err == Z_ERRNO ? "read error" : "truncated or corrupt gzip data") + " after line " +
                     std::to_string(number) + " (zlib: " + (err == Z_ERRNO ? std::strerror(errno) : msg) + ")");
    if (got == 0) break;
    pending.append(chunk.data(), static_cast<std::size_t>(got));
    std::size_t start = 0;
    for (std::size_t nl; (nl = pending.find('\n', start)) != std::string::npos; start = nl + 1)
      parser.line(std::string_view(pending).substr(start, nl - start), ++number);
    pending.erase(0, start);
    if (pending.size() > kMaxLineBytes) {
      parser.set_line(number + 1);
      parser.too_long();
    }
  }
  if (!pending.empty()) parser.line(pending, ++number);
  return parser.finish();
}

}  // namespace slam::io
