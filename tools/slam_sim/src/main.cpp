// slam_sim: generates a UCSD ECE276A-format data set with ground truth from a
// world/scenario ini file.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "slam/config/command_line.hpp"
#include "slam/io/error.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/sim/simulator.hpp"

int main(int argc, char** argv) {
  std::string ini, out;
  long long seed = -1;
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  CLI::App cli{"slam_sim: generates a UCSD ECE276A-format data set with ground truth from a world/scenario ini file.",
               "slam_sim"};
  cli.add_option("--ini", ini, "World and scenario (MRPT ini dialect; see config/sim/*.ini)")->required();
  cli.add_option("--out", out, "Output folder (created; files of an earlier run are replaced)")->required();
  cli.add_option("--seed", seed, "Overrides [world] seed (all noise streams derive from it)")
      ->check(slam::config::whole_number(0));
  cli.add_option("--set", overrides, "S.K=V: replaces (or adds) key K of section [S] (repeatable), e.g. lidar.beams=1081")
      ->take_all()
      ->expected(1);
  cli.add_option("--threads", threads, "Worker threads (default: all cores)")->check(slam::config::whole_number(1));
  cli.add_flag("--quiet", quiet, "No progress or summary on stderr");
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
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
