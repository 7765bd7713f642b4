// slam_relations: relations files from a dense ground-truth (or reference)
// trajectory, so slam_eval's relation metric applies to simulated data and
// to reference logs: short-term pairs, and pairs of revisits of one place.
//
// Usage:
//   slam_relations --ground-truth GT.tum --short OUT.relations --revisits OUT.relations
//                  [--short-spacing-m 1] [--short-distance-m 1] [--short-max-s 60]
//                  [--revisit-spacing-m 2] [--revisit-min-gap-s 120] [--revisit-radius-m 1]
//                  [--revisit-max-per-start 4]
// Exit status: 0 success; 1 bad input (message names the file) or no
// relation of a requested kind; 2 bad command line.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/error.hpp"

namespace {

constexpr const char* kUsage =
    "usage: slam_relations --ground-truth GT.tum [--short OUT] [--revisits OUT]\n"
    "                      [--short-spacing-m 1] [--short-distance-m 1] [--short-max-s 60]\n"
    "                      [--revisit-spacing-m 2] [--revisit-min-gap-s 120] [--revisit-radius-m 1]\n"
    "                      [--revisit-max-per-start 4]\n"
    "  short:    from a pose every short-spacing-m of travel to the pose short-distance-m further on\n"
    "            (if reached within short-max-s)\n"
    "  revisits: from a pose every revisit-spacing-m of travel to the nearest pose of each later visit\n"
    "            (at least revisit-min-gap-s later, within revisit-radius-m)\n";

struct UsageError {
  std::string what;
};

double positive(const std::string& opt, const std::string& v) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d) || d <= 0)
    throw UsageError{opt + ": '" + v + "' is not a positive number"};
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::string gt, short_out, revisit_out;
  slam::eval::RelationOptions o;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "-h" || a == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw UsageError{a.rfind("--", 0) == 0 ? a + ": missing value" : "unknown argument '" + a + "'"};
      const std::string v = argv[++i];
      if (a == "--ground-truth") gt = v;
      else if (a == "--short") short_out = v;
      else if (a == "--revisits") revisit_out = v;
      else if (a == "--short-spacing-m") o.short_spacing_m = positive(a, v);
      else if (a == "--short-distance-m") o.short_distance_m = positive(a, v);
      else if (a == "--short-max-s") o.short_max_s = positive(a, v);
      else if (a == "--revisit-spacing-m") o.revisit_spacing_m = positive(a, v);
      else if (a == "--revisit-min-gap-s") o.revisit_min_gap_s = positive(a, v);
      else if (a == "--revisit-radius-m") o.revisit_radius_m = positive(a, v);
      else if (a == "--revisit-max-per-start") {
        const double n = positive(a, v);
        if (n != std::floor(n)) throw UsageError{a + ": expected a whole number"};
        o.revisit_max_per_start = static_cast<int>(n);
      } else throw UsageError{"unknown option '" + a + "'"};
    }
    if (gt.empty()) throw UsageError{"--ground-truth is required"};
    if (short_out.empty() && revisit_out.empty()) throw UsageError{"give --short and/or --revisits"};
  } catch (const UsageError& e) {
    std::cerr << "slam_relations: " << e.what << "\n" << kUsage;
    return 2;
  }
  try {
    const auto truth = slam::eval::read_planar_tum(gt);
    if (truth.size() < 2) slam::io::fail(gt, "needs at least two poses");
    const auto rel = slam::eval::make_relations(truth, o);
    int status = 0;
    auto write = [&](const std::string& path, const std::vector<slam::eval::Relation>& r, const std::string& what) {
      if (path.empty()) return;
      if (r.empty()) {
        std::cerr << "slam_relations: " << gt << ": no " << what << " relations with these settings; " << path
                  << " not written\n";
        status = 1;
        return;
      }
      slam::eval::write_relations(path, r, what + " relations from " + gt);
      std::cerr << "slam_relations: " << r.size() << " " << what << " relations -> " << path << "\n";
    };
    char s[160], v[200];
    std::snprintf(s, sizeof s, "short-term (every %g m, %g m along the path, within %g s)", o.short_spacing_m,
                  o.short_distance_m, o.short_max_s);
    std::snprintf(v, sizeof v, "revisit (every %g m, later visits >= %g s on within %g m, up to %d per start)",
                  o.revisit_spacing_m, o.revisit_min_gap_s, o.revisit_radius_m, o.revisit_max_per_start);
    write(short_out, rel.short_term, s);
    write(revisit_out, rel.revisits, v);
    return status;
  } catch (const slam::io::InputError& e) {
    std::cerr << "slam_relations: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "slam_relations: error: " << e.what() << "\n";
    return 1;
  }
}
