#include "slam/eval/report.hpp"

#include <mrpt/math/wrap2pi.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double rot_deg_abs(double phi) { return std::abs(mrpt::math::wrapToPi(phi)) * kRadToDeg; }

// Parses a whole token as a finite double, or returns false.
bool parse_double(const std::string& tok, double* out) {
  if (tok.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(tok.c_str(), &end);
  if (end != tok.c_str() + tok.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

}  // namespace

Trajectory2D to_planar(const std::vector<slam::io::TumPose>& poses) {
  Trajectory2D out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back({p.t, mrpt::poses::CPose2D(p.pose.x(), p.pose.y(), p.pose.yaw())});
  return out;
}

Trajectory2D read_planar_tum(const std::string& path) { return to_planar(slam::io::read_tum(path)); }

Trajectory2D in_frame(const Trajectory2D& body, const mrpt::poses::CPose2D& mount) {
  Trajectory2D out = body;
  for (auto& p : out) p.pose = p.pose + mount;
  return out;
}

std::vector<Relation> parse_relations(std::istream& in, const std::string& name) {
  std::vector<Relation> out;
  std::string line;
  std::size_t n = 0;
  static const char* kFields[8] = {"timestamp1", "timestamp2", "x", "y", "z", "roll", "pitch", "yaw"};
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::string where = "line " + std::to_string(n) + ": ";
    std::istringstream ss(line);
    std::vector<std::string> tok;
    for (std::string s; ss >> s;) tok.push_back(s);
    if (tok.size() != 8)
      slam::io::fail(name, where + "expected 8 fields 'timestamp1 timestamp2 x y z roll pitch yaw', got " +
                               std::to_string(tok.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) {
      if (!parse_double(tok[i], &v[i]))
        slam::io::fail(name, where + "field " + std::to_string(i + 1) + " (" + kFields[i] + ") '" + tok[i] +
                                 "' is not a number");
      if (!std::isfinite(v[i]))
        slam::io::fail(name, where + "field " + std::to_string(i + 1) + " (" + kFields[i] + ") is not finite");
    }
    Relation r;
    r.t1 = v[0];
    r.t2 = v[1];
    r.delta = mrpt::poses::CPose2D(v[2], v[3], v[7]);
    r.line = n;
    out.push_back(r);
  }
  if (in.bad()) slam::io::fail(name, "read error");
  return out;
}

std::vector<Relation> read_relations(const std::string& path) {
  std::ifstream in(path);
  if (!in) slam::io::fail(path, "file not found or unreadable");
  return parse_relations(in, path);
}

GeneratedRelations make_relations(const Trajectory2D& unsorted, const RelationOptions& o) {
  const Trajectory2D t = sort_by_stamp(unsorted);
  GeneratedRelations out;
  const std::size_t n = t.size();
  if (n < 2) return out;
  std::vector<double> s(n, 0.0);  // path length up to each pose
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + t[i].pose.distanceTo(t[i - 1].pose);
  auto relation = [&](std::size_t a, std::size_t b) {
    Relation r;
    r.t1 = t[a].t, r.t2 = t[b].t;
    r.delta = t[b].pose - t[a].pose;
    return r;
  };
  // Distances compare with a little slack: sums of equal steps land a hair short.
  constexpr double kSlack = 1e-9;
  // Short-term.
  double next = 0;
  for (std::size_t i = 0, j = 0; i < n; ++i) {
    if (s[i] < next - kSlack) continue;
    next = s[i] + o.short_spacing_m;
    j = std::max(j, i + 1);
    while (j < n && s[j] - s[i] < o.short_distance_m - kSlack) ++j;
    if (j < n && t[j].t - t[i].t <= o.short_max_s) out.short_term.push_back(relation(i, j));
  }
  // Revisits.
  next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < next - kSlack) continue;
    next = s[i] + o.revisit_spacing_m;
    std::vector<std::pair<double, std::size_t>> visits;  // (distance, nearest pose) per visit
    bool inside = false;
    for (std::size_t j = i + 1; j < n; ++j) {
      const bool near = t[j].t - t[i].t >= o.revisit_min_gap_s && t[j].pose.distanceTo(t[i].pose) <= o.revisit_radius_m;
      if (near) {
        const double d = t[j].pose.distanceTo(t[i].pose);
        if (!inside) visits.emplace_back(d, j);
        else if (d < visits.back().first) visits.back() = {d, j};
      }
      inside = near;
    }
    std::stable_sort(visits.begin(), visits.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (static_cast<int>(visits.size()) > o.revisit_max_per_start) visits.resize(std::max(0, o.revisit_max_per_start));
    std::sort(visits.begin(), visits.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& v : visits) out.revisits.push_back(relation(i, v.second));
  }
  return out;
}

void write_relations(const std::string& path, const std::vector<Relation>& rel, const std::string& comment) {
  std::string o = "# " + comment + "\n# timestamp1 timestamp2 x y z roll pitch yaw\n";
  char line[256];
  for (const auto& r : rel) {
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f %.6f 0 0 0 %.6f\n", r.t1, r.t2, r.delta.x(), r.delta.y(),
                  r.delta.phi());
    o += line;
  }
  slam::io::write_text_file(path, o);
}

Stats compute_stats(std::vector<double> values) {
  Stats s;
  s.n = values.size();
  if (values.empty()) {
    s.mean = s.std = s.rmse = s.median = s.min = s.max = kNaN;
    return s;
  }
  const double n = static_cast<double>(values.size());
  double sum = 0, sum_sq = 0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n;
  double var = 0;
  for (double v : values) var += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(var / n);
  s.rmse = std::sqrt(sum_sq / n);
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  s.median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

Trajectory2D sort_by_stamp(Trajectory2D traj) {
  std::stable_sort(traj.begin(), traj.end(),
                   [](const StampedPose2D& a, const StampedPose2D& b) { return a.t < b.t; });
  return traj;
}

long find_nearest(const Trajectory2D& sorted, double t, double tolerance) {
  if (sorted.empty()) return -1;
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t,
                                   [](const StampedPose2D& p, double v) { return p.t < v; });
  long best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  if (it != sorted.begin()) {
    const auto prev = it - 1;
    best = static_cast<long>(prev - sorted.begin());
    best_d = t - prev->t;
  }
  if (it != sorted.end() && it->t - t < best_d) {
    best = static_cast<long>(it - sorted.begin());
    best_d = it->t - t;
  }
  return best_d <= tolerance ? best : -1;
}

RelationResult evaluate_relations(const Trajectory2D& estimate, const std::vector<Relation>& relations,
                                  double tolerance) {
  const Trajectory2D sorted = sort_by_stamp(estimate);
  RelationResult r;
  r.total = relations.size();
  std::vector<double> tr, rot, tr2, rot2;
  for (std::size_t k = 0; k < relations.size(); ++k) {
    const Relation& rel = relations[k];
    const long i = find_nearest(sorted, rel.t1, tolerance);
    const long j = find_nearest(sorted, rel.t2, tolerance);
    if (i < 0 || j < 0) {
      r.unmatched_index.push_back(k);
      continue;
    }
    // MRPT: a - b == b^-1 (+) a.
    const mrpt::poses::CPose2D delta = sorted[j].pose - sorted[i].pose;  // x(t1)^-1 (+) x(t2)
    const mrpt::poses::CPose2D eps = delta - rel.delta;                  // d_ref^-1 (+) d
    RelationError e;
    e.index = k;
    e.trans = std::hypot(eps.x(), eps.y());
    e.rot_deg = rot_deg_abs(eps.phi());
    r.errors.push_back(e);
    tr.push_back(e.trans);
    rot.push_back(e.rot_deg);
    tr2.push_back(e.trans * e.trans);
    rot2.push_back(e.rot_deg * e.rot_deg);
  }
  r.evaluated = r.errors.size();
  r.unmatched = r.unmatched_index.size();
  r.trans = compute_stats(tr);
  r.rot_deg = compute_stats(rot);
  r.trans_sq = compute_stats(tr2);
  r.rot_sq_deg = compute_stats(rot2);
  r.worst = r.errors;
  std::stable_sort(r.worst.begin(), r.worst.end(), [](const RelationError& a, const RelationError& b) { return a.trans > b.trans; });
  if (r.worst.size() > RelationResult::kWorstRelations) r.worst.resize(RelationResult::kWorstRelations);
  return r;
}

Association associate(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance) {
  const Trajectory2D gt = sort_by_stamp(ground_truth);
  Association a;
  for (const auto& p : sort_by_stamp(estimate)) {
    const long i = find_nearest(gt, p.t, tolerance);
    if (i < 0) {
      ++a.unassociated;
      continue;
    }
    a.estimate.push_back(p);
    a.ground_truth.push_back(gt[i]);
  }
  return a;
}

mrpt::poses::CPose2D align_se2(const Trajectory2D& from, const Trajectory2D& to) {
  const std::size_t n = std::min(from.size(), to.size());
  if (n == 0) return {};
  double px = 0, py = 0, qx = 0, qy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    px += from[i].pose.x();
    py += from[i].pose.y();
    qx += to[i].pose.x();
    qy += to[i].pose.y();
  }
  px /= n;
  py /= n;
  qx /= n;
  qy /= n;
  // For centred points p', q': maximise sum q'.(R p') -> theta = atan2(sum p' x q', sum p'.q').
  double s_dot = 0, s_cross = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = from[i].pose.x() - px, ay = from[i].pose.y() - py;
    const double bx = to[i].pose.x() - qx, by = to[i].pose.y() - qy;
    s_dot += ax * bx + ay * by;
    s_cross += ax * by - ay * bx;
  }
  const double theta = (s_dot == 0 && s_cross == 0) ? 0.0 : std::atan2(s_cross, s_dot);
  const double c = std::cos(theta), s = std::sin(theta);
  return mrpt::poses::CPose2D(qx - (c * px - s * py), qy - (s * px + c * py), theta);
}

AteResult evaluate_ate(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance) {
  const Association a = associate(estimate, ground_truth, tolerance);
  AteResult r;
  r.estimate_poses = estimate.size();
  r.associated = a.estimate.size();
  r.unassociated = a.unassociated;
  r.alignment = align_se2(a.estimate, a.ground_truth);
  std::vector<double> al, un, al_rot, un_rot;
  for (std::size_t i = 0; i < a.estimate.size(); ++i) {
    const auto& e = a.estimate[i].pose;
    const auto& g = a.ground_truth[i].pose;
    const mrpt::poses::CPose2D ea = r.alignment + e;
    al.push_back(std::hypot(ea.x() - g.x(), ea.y() - g.y()));
    un.push_back(std::hypot(e.x() - g.x(), e.y() - g.y()));
    al_rot.push_back(rot_deg_abs(ea.phi() - g.phi()));
    un_rot.push_back(rot_deg_abs(e.phi() - g.phi()));
  }
  r.aligned = compute_stats(al);
  r.unaligned = compute_stats(un);
  r.aligned_rot_deg = compute_stats(al_rot);
  r.unaligned_rot_deg = compute_stats(un_rot);
  return r;
}

RpeResult evaluate_rpe(const Trajectory2D& estimate, const Trajectory2D& ground_truth, double tolerance,
                       const RpeOptions& options) {
  const Association a = associate(estimate, ground_truth, tolerance);
  RpeResult r;
  const bool by_time = options.delta_s > 0;
  r.delta = by_time ? options.delta_s : options.delta_m;
  r.unit = by_time ? "s" : "m";
  const std::size_t n = a.estimate.size();
  // Travelled ground-truth distance up to each associated pose.
  std::vector<double> dist(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto& p = a.ground_truth[i - 1].pose;
    const auto& q = a.ground_truth[i].pose;
    dist[i] = dist[i - 1] + std::hypot(q.x() - p.x(), q.y() - p.y());
  }
  std::vector<double> tr, rot;
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (j <= i) j = i + 1;
    if (by_time) {
      while (j < n && a.estimate[j].t - a.estimate[i].t < options.delta_s) ++j;
    } else {
      while (j < n && dist[j] - dist[i] < options.delta_m) ++j;
    }
    if (j >= n) break;  // every later i is even shorter of the delta
    const mrpt::poses::CPose2D d_gt = a.ground_truth[j].pose - a.ground_truth[i].pose;
    const mrpt::poses::CPose2D d_est = a.estimate[j].pose - a.estimate[i].pose;
    const mrpt::poses::CPose2D err = d_est - d_gt;  // d_gt^-1 (+) d_est
    tr.push_back(std::hypot(err.x(), err.y()));
    rot.push_back(rot_deg_abs(err.phi()));
  }
  r.pairs = tr.size();
  r.trans = compute_stats(tr);
  r.rot_deg = compute_stats(rot);
  return r;
}

// ---------------------------------------------------------------- output

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

io::Json stats_json(const Stats& s) {
  // Figures of an empty set are null (NaN is written as null).
  return {{"n", s.n}, {"mean", s.mean}, {"std", s.std}, {"rmse", s.rmse},
          {"median", s.median}, {"min", s.min}, {"max", s.max}};
}

std::string pm(const Stats& s, const char* unit, const char* f = "%.4f") {
  if (s.n == 0) return "n/a";
  return fmt(f, s.mean) + " +- " + fmt(f, s.std) + " " + unit + "  (median " + fmt(f, s.median) + ", max " +
         fmt(f, s.max) + ")";
}

}  // namespace

std::string format_summary(const Report& r) {
  std::string o = "slam_eval: estimate " + r.estimate_path + " (" + std::to_string(r.estimate_poses) +
                  " poses), stamp tolerance " + fmt("%g", r.tolerance) + " s\n";
  if (r.frame.norm() > 0 || r.frame.phi() != 0)
    o += "  evaluated frame: (" + fmt("%g", r.frame.x()) + ", " + fmt("%g", r.frame.y()) + ", " +
         fmt("%g", r.frame.phi()) + " rad) on the estimate's body\n";
  if (r.has_relations) {
    const auto& x = r.relations;
    o += "\nRelation metric (Kuemmerle et al. 2009) against " + r.relations_path + "\n";
    o += "  relations: " + std::to_string(x.total) + " total, " + std::to_string(x.evaluated) + " evaluated, " +
         std::to_string(x.unmatched) + " unmatched (stamp not in the estimate within tolerance)\n";
    o += "  translation |eps_t|   : " + pm(x.trans, "m") + "\n";
    o += "  rotation    |eps_r|   : " + pm(x.rot_deg, "deg") + "\n";
    o += "  translation eps_t^2   : " + pm(x.trans_sq, "m^2", "%.5f") + "\n";
    o += "  rotation    eps_r^2   : " + pm(x.rot_sq_deg, "deg^2") + "\n";
    if (!x.worst.empty()) {
      o += "  largest translation errors (t1 t2: m, deg):";
      for (const auto& w : x.worst) {
        if (w.index < r.relation_list.size())
          o += " " + fmt("%.3f", r.relation_list[w.index].t1) + " " + fmt("%.3f", r.relation_list[w.index].t2) + ":";
        o += " " + fmt("%.3f", w.trans) + ", " + fmt("%.2f", w.rot_deg) + ";";
      }
      o += "\n";
    }
  }
  if (r.has_ground_truth) {
    const auto& a = r.ate;
    o += "\nAbsolute trajectory error against " + r.ground_truth_path + "\n";
    o += "  poses: " + std::to_string(a.associated) + " associated, " + std::to_string(a.unassociated) +
         " without ground truth within tolerance\n";
    auto line = [&](const char* name, const Stats& s, const Stats& rot) {
      if (s.n == 0) return std::string("  ") + name + ": n/a\n";
      return std::string("  ") + name + ": rmse " + fmt("%.4f", s.rmse) + " m, mean " + fmt("%.4f", s.mean) +
             ", median " + fmt("%.4f", s.median) + ", max " + fmt("%.4f", s.max) + " m; heading rmse " +
             fmt("%.3f", rot.rmse) + " deg\n";
    };
    o += "  SE(2) alignment: x " + fmt("%.4f", a.alignment.x()) + " m, y " + fmt("%.4f", a.alignment.y()) +
         " m, yaw " + fmt("%.4f", a.alignment.phi() * kRadToDeg) + " deg\n";
    o += line("aligned  ", a.aligned, a.aligned_rot_deg);
    o += line("unaligned", a.unaligned, a.unaligned_rot_deg);
    const auto& p = r.rpe;
    o += "\nRelative pose error, delta " + fmt("%g", p.delta) + " " + p.unit + " (" + std::to_string(p.pairs) +
         " pairs)\n";
    if (p.pairs == 0) {
      o += "  n/a (trajectory shorter than the delta)\n";
    } else {
      o += "  translation: rmse " + fmt("%.4f", p.trans.rmse) + " m, mean " + fmt("%.4f", p.trans.mean) +
           ", max " + fmt("%.4f", p.trans.max) + " m\n";
      o += "  rotation   : rmse " + fmt("%.4f", p.rot_deg.rmse) + " deg, mean " + fmt("%.4f", p.rot_deg.mean) +
           ", max " + fmt("%.4f", p.rot_deg.max) + " deg\n";
    }
  }
  return o;
}

io::Json to_json(const Report& r) {
  io::Json o = {{"estimate", r.estimate_path},
                {"estimate_poses", r.estimate_poses},
                {"tolerance_s", r.tolerance},
                {"frame", {{"x", r.frame.x()}, {"y", r.frame.y()}, {"yaw", r.frame.phi()}}}};
  if (r.has_relations) {
    const auto& x = r.relations;
    io::Json worst = io::Json::array();
    for (const auto& w : x.worst) {
      io::Json e = {{"line", w.index < r.relation_list.size() ? r.relation_list[w.index].line : 0}};
      if (w.index < r.relation_list.size()) {
        e["t1"] = r.relation_list[w.index].t1;
        e["t2"] = r.relation_list[w.index].t2;
      }
      e["translation_m"] = w.trans;
      e["rotation_deg"] = w.rot_deg;
      worst.push_back(std::move(e));
    }
    o["relations"] = {{"file", r.relations_path},
                      {"total", x.total},
                      {"evaluated", x.evaluated},
                      {"unmatched", x.unmatched},
                      {"translation_m", stats_json(x.trans)},
                      {"rotation_deg", stats_json(x.rot_deg)},
                      {"translation_sq_m2", stats_json(x.trans_sq)},
                      {"rotation_sq_deg2", stats_json(x.rot_sq_deg)},
                      {"worst", std::move(worst)}};
  }
  if (r.has_ground_truth) {
    const auto& a = r.ate;
    o["ate"] = {{"ground_truth", r.ground_truth_path},
                {"associated", a.associated},
                {"unassociated", a.unassociated},
                {"alignment", {{"x", a.alignment.x()}, {"y", a.alignment.y()}, {"yaw_deg", a.alignment.phi() * kRadToDeg}}},
                {"aligned_m", stats_json(a.aligned)},
                {"unaligned_m", stats_json(a.unaligned)},
                {"aligned_rot_deg", stats_json(a.aligned_rot_deg)},
                {"unaligned_rot_deg", stats_json(a.unaligned_rot_deg)}};
    const auto& p = r.rpe;
    o["rpe"] = {{"delta", p.delta},
                {"delta_unit", p.unit},
                {"pairs", p.pairs},
                {"translation_m", stats_json(p.trans)},
                {"rotation_deg", stats_json(p.rot_deg)}};
  }
  return o;
}

}  // namespace slam::eval
