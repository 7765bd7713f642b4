// slam_app: particle-filter SLAM from a recorded run, driven by one ini file.
//   slam_app --ini config/ds20.ini [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet]
//   slam_app --help     also lists every section and key with its default.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include "slam/config/command_line.hpp"
#include "slam/io/error.hpp"
#include "slam/parallel/parallel.hpp"
#include "slam/pipeline/pipeline.hpp"
#include "slam/pipeline/recording.hpp"

namespace {

// SIGINT (Ctrl-C) and SIGTERM (timeout, schedulers, docker stop) alike stop
// the run at the next scan; it still writes everything for the part processed.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop = true;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // reads and writes in progress complete
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

const char* signal_name() { return g_signal == SIGTERM ? "SIGTERM" : "SIGINT"; }
int signal_exit_code() { return 128 + (g_signal ? g_signal : SIGINT); }

std::string ini_keys_help() {
  slam::pipeline::Config defaults;
  std::ostringstream out;
  out << "\nIni sections and keys (default after '='):\n";
  slam::pipeline::option_table(defaults).print_help(out);
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"slam_app: particle-filter SLAM from a recorded run, driven by one ini file (MRPT's dialect).",
               "slam_app"};
  std::string ini_path, out_dir;
  std::vector<std::string> sets;
  bool quiet = false, strict = false, suspect = false;
  cli.add_option("--ini", ini_path, "Configuration; relative paths in it resolve against its folder")->required();
  cli.add_option("--out", out_dir, "Output folder (overrides [output] dir)");
  cli.add_option("--set", sets, "Override any ini key: SECTION.KEY=VALUE (repeatable); relative paths resolve "
                                "against the working directory")
      ->take_all()
      ->expected(1);
  cli.add_flag("--quiet", quiet, "No progress or summary on stderr (warnings about the map still print)");
  cli.add_flag("--strict", strict,
               "Exit with code 3 when the map check finds the map suspect; the outputs are still written "
               "(same as --set check.strict=true)");
  cli.add_flag_callback("--help-ini", [] {
    slam::pipeline::Config defaults;
    slam::pipeline::option_table(defaults).print_ini(std::cout, "slam_app");
    throw CLI::Success();
  }, "Print every key as a commented ini file (config/reference.ini) and exit");
  cli.footer(ini_keys_help());
  install_stop_handlers();
  if (const auto code = slam::config::parse_command_line(cli, argc, argv)) return *code;
  try {
    auto config = slam::pipeline::load_config(ini_path, sets);
    if (!out_dir.empty()) config.output.dir = out_dir;
    config.quiet = quiet;
    if (strict) config.check.strict = true;
    strict = config.check.strict;
    try {
      slam::parallel::Arena(config.run.threads).run([&] {
        slam::pipeline::Pipeline pipeline(config);
        pipeline.run(&g_stop);
        suspect = pipeline.suspect();
      });
    } catch (const std::bad_alloc&) {
      throw slam::io::InputError(config.input.path +
                                 ": out of memory while processing it (lower [slam] particles or raise [slam] "
                                 "resolution; the previous outputs in " + config.output.dir + " are unchanged)");
    }
  } catch (const slam::pipeline::Interrupted& e) {
    std::cerr << "slam_app: " << e.what() << " (" << signal_name() << "): nothing written\n";
    return signal_exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "slam_app: error: out of memory (lower [slam] particles or raise [slam] resolution)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "slam_app: error: " << e.what() << "\n";
    return 1;
  }
  if (g_stop) {
    std::cerr << "interrupted (" << signal_name() << "): outputs cover the part processed\n";
    return signal_exit_code();
  }
  if (suspect && strict) {
    std::cerr << "slam_app: the map is suspect (see the warning above): exit code 3 (--strict)\n";
    return 3;
  }
  return 0;
}
