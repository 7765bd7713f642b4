// slam_app: particle-filter SLAM from a recorded run, driven by one ini file.
//   slam_app --ini config/ds20.ini [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet]
//   slam_app --help     also lists every section and key with its default.
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include "slam/parallel/parallel.hpp"
#include "slam/pipeline/pipeline.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_sigint(int) { g_stop = true; }

std::string ini_keys_help() {
  slam::pipeline::Config defaults;
  std::ostringstream out;
  out << "\nIni sections and keys (default after '='):\n";
  slam::pipeline::option_table(defaults).print_help(out);
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"slam_app: particle-filter SLAM from a recorded run, driven by one ini file (MRPT's dialect)."};
  std::string ini_path, out_dir;
  std::vector<std::string> sets;
  bool quiet = false;
  cli.add_option("--ini", ini_path, "Configuration; relative paths in it resolve against its folder")->required();
  cli.add_option("--out", out_dir, "Output folder (overrides [output] dir)");
  cli.add_option("--set", sets, "Override any ini key: SECTION.KEY=VALUE (repeatable); relative paths resolve "
                                "against the working directory")
      ->take_all()
      ->expected(1);
  cli.add_flag("--quiet", quiet, "No progress or summary on stderr");
  cli.add_flag_callback("--help-ini", [] {
    slam::pipeline::Config defaults;
    slam::pipeline::option_table(defaults).print_ini(std::cout, "slam_app");
    throw CLI::Success();
  }, "Print every key as a commented ini file (config/reference.ini) and exit");
  cli.footer(ini_keys_help());
  CLI11_PARSE(cli, argc, argv);
  try {
    auto config = slam::pipeline::load_config(ini_path, sets);
    if (!out_dir.empty()) config.output.dir = out_dir;
    config.quiet = quiet;
    std::signal(SIGINT, on_sigint);
    slam::parallel::Arena(config.run.threads).run([&] { slam::pipeline::Pipeline(config).run(&g_stop); });
  } catch (const std::exception& e) {
    std::cerr << "slam_app: error: " << e.what() << "\n";
    return 1;
  }
  if (g_stop) {
    std::cerr << "interrupted: outputs cover the part processed\n";
    return 130;
  }
  return 0;
}
