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
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "slam/config/command_line.hpp"
#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/error.hpp"

int main(int argc, char** argv) {
  std::string gt, short_out, revisit_out;
  slam::eval::RelationOptions o;
  CLI::App cli{"slam_relations: relations files from a dense ground-truth (or reference) trajectory.\n"
               "  short:    from a pose every short-spacing-m of travel to the pose short-distance-m further on\n"
               "            (if reached within short-max-s)\n"
               "  revisits: from a pose every revisit-spacing-m of travel to the nearest pose of each later visit\n"
               "            (at least revisit-min-gap-s later, within revisit-radius-m)",
               "slam_relations"};
  const auto& positive = slam::config::positive_number();
  cli.add_option("--ground-truth", gt, "Dense trajectory, TUM format")->required();
  cli.add_option("--short", short_out, "Write the short-term relations here");
  cli.add_option("--revisits", revisit_out, "Write the revisit relations here");
  cli.add_option("--short-spacing-m", o.short_spacing_m, "m of travel between short-term starts")->check(positive)->capture_default_str();
  cli.add_option("--short-distance-m", o.short_distance_m, "m along the path to the pair's end")->check(positive)->capture_default_str();
  cli.add_option("--short-max-s", o.short_max_s, "s at most to reach it")->check(positive)->capture_default_str();
  cli.add_option("--revisit-spacing-m", o.revisit_spacing_m, "m of travel between revisit starts")->check(positive)->capture_default_str();
  cli.add_option("--revisit-min-gap-s", o.revisit_min_gap_s, "s at least between visits")->check(positive)->capture_default_str();
  cli.add_option("--revisit-radius-m", o.revisit_radius_m, "m at most between the two poses")->check(positive)->capture_default_str();
  cli.add_option("--revisit-max-per-start", o.revisit_max_per_start, "later visits per start, at most")
      ->check(slam::config::whole_number(1))
      ->capture_default_str();
  cli.footer("Exit status: 0 success; 1 bad input (the message names the file) or no relation of a requested kind;\n"
             "2 bad command line.");
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  if (short_out.empty() && revisit_out.empty()) return slam::config::command_line_error(cli, "give --short and/or --revisits");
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
