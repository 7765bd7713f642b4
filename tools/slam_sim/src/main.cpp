// slam_sim: generates a UCSD ECE276A-format data set with ground truth from a
// world/scenario ini file.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "slam/io/error.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/sim/simulator.hpp"

namespace {

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: slam_sim --ini config/sim/<world>.ini --out DIR [--seed N] [--set SECTION.KEY=VALUE]...\n"
               "                [--threads N] [--quiet]\n"
               "  --ini FILE    world and scenario (MRPT ini dialect; see config/sim/*.ini)\n"
               "  --set S.K=V   replaces (or adds) key K of section [S] (repeatable), e.g. lidar.beams=1081\n"
               "  --out DIR     output folder (created; files of an earlier run are replaced)\n"
               "  --seed N      overrides [world] seed (all noise streams derive from it)\n"
               "  --threads N   worker threads (default: all cores)\n"
               "  --quiet       no progress or summary on stderr\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string ini, out;
  long long seed = -1;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "slam_sim: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    auto integer = [&](const std::string& v, long long lo) {
      char* end = nullptr;
      const long long n = std::strtoll(v.c_str(), &end, 10);
      if (v.empty() || *end || n < lo) {
        std::fprintf(stderr, "slam_sim: %s expects an integer >= %lld, got '%s'\n", a.c_str(), lo, v.c_str());
        std::exit(2);
      }
      return n;
    };
    if (a == "--ini") ini = value();
    else if (a == "--out") out = value();
    else if (a == "--seed") seed = integer(value(), 0);
    else if (a == "--set") overrides.push_back(value());
    else if (a == "--threads") threads = static_cast<int>(integer(value(), 1));
    else if (a == "--quiet") quiet = true;
    else if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else {
      std::fprintf(stderr, "slam_sim: unknown option '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    }
  }
  if (ini.empty() || out.empty()) {
    std::fprintf(stderr, "slam_sim: --ini and --out are required\n");
    usage(stderr);
    return 2;
  }
  const bool tty = !quiet && ::isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  try {
    const auto scenario = slam::sim::load_scenario(ini, seed, overrides);
    slam::sim::SimOptions o;
    if (tty) {
      o.progress = [](const std::string& stage, std::size_t done, std::size_t total) {
        if (total > 1) std::fprintf(stderr, "\rslam_sim: %s %zu/%zu   ", stage.c_str(), done, total);
        else std::fprintf(stderr, "\rslam_sim: %-40s", stage.c_str());
        std::fflush(stderr);
      };
    }
    slam::sim::SimSummary s;
    slam::parallel::Arena(threads).run([&] { s = slam::sim::simulate(scenario, out, o); });
    if (tty) std::fprintf(stderr, "\r%60s\r", "");
    for (const auto& w : s.warnings) std::fprintf(stderr, "slam_sim: warning: %s\n", w.c_str());
    if (!quiet) {
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr,
                   "slam_sim: %s (seed %llu): %.1f s, %.1f m driven; %zu encoder, %zu IMU, %zu lidar, "
                   "%zu disparity, %zu RGB samples -> %s (%.1f s)\n",
                   scenario.name.c_str(), static_cast<unsigned long long>(scenario.seed), s.duration, s.path_length,
                   s.encoders, s.imu, s.scans, s.disparity, s.rgb, out.c_str(), secs);
    }
  } catch (const slam::io::InputError& e) {
    if (tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "slam_sim: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    if (tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "slam_sim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
