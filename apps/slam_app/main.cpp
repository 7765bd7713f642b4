// slam_app: particle-filter SLAM from a recorded run, driven by one ini file.
//   slam_app --ini config/ds20.ini [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet]
//   slam_app --help     lists every section and key with its default.
#include <mrpt/config/CConfigFileMemory.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app_config.hpp"
#include "pipeline.hpp"
#include "slam/io/error.hpp"

namespace {

void usage(std::ostream& out) {
  out << "Usage: slam_app --ini FILE [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet] [--strict]\n"
         "  --ini FILE          configuration (MRPT ini dialect); relative paths in it resolve\n"
         "                      against the ini file's folder\n"
         "  --out DIR           output folder (overrides [output] dir)\n"
         "  --set S.K=V         override any ini key (repeatable); relative paths resolve\n"
         "                      against the working directory\n"
         "  --quiet             no progress or summary on stderr (warnings about the map still print)\n"
         "  --strict            exit with code 3 when the map check finds the map suspect\n"
         "                      (outputs are still written; same as --set check.strict=true)\n"
         "  --help              this text and every ini key with its default\n"
         "  --help-ini          every key as a commented ini file (config/reference.ini)\n";
}

// SIGINT (Ctrl-C) and SIGTERM (timeout, schedulers, docker stop) alike stop
// the run at the next scan; it still writes everything for the part processed.
volatile std::sig_atomic_t g_signal = 0;
void on_stop_signal(int sig) {
  g_signal = sig;
  slam::app::g_stop_requested = true;
}

int run(int argc, char** argv) {
  std::string ini_path, out_dir;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool quiet = false, strict = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      usage(std::cout);
      std::cout << "\nIni sections and keys (default after '='):\n";
      slam::app::AppConfig defaults;
      defaults.table().print_help(std::cout);
      return 0;
    } else if (a == "--help-ini") {
      slam::app::AppConfig defaults;
      defaults.table().print_ini(std::cout);
      return 0;
    } else if (a == "--ini") {
      ini_path = next();
    } else if (a == "--out") {
      out_dir = next();
    } else if (a == "--set") {
      const std::string kv = next();
      const auto eq = kv.find('='), dot = kv.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot > eq)
        throw std::runtime_error("--set expects SECTION.KEY=VALUE, got '" + kv + "'");
      overrides.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--strict") {
      strict = true;
    } else {
      usage(std::cerr);
      throw std::runtime_error("unknown argument '" + a + "'");
    }
  }
  if (ini_path.empty()) {
    usage(std::cerr);
    throw std::runtime_error("--ini FILE is required");
  }
  if (std::filesystem::is_directory(ini_path))
    throw slam::io::InputError(ini_path + ": is a directory, not an ini file (--ini takes the file, e.g. config/ds20.ini)");
  std::ifstream in(ini_path);
  if (!in) throw slam::io::InputError(ini_path + ": ini file not found or unreadable");
  std::stringstream text;
  text << in.rdbuf();
  mrpt::config::CConfigFileMemory ini;
  ini.setContent(text.str());
  std::vector<std::string> cwd_keys;
  for (const auto& [sk, v] : overrides) {
    const auto dot = sk.find('.');
    ini.write(sk.substr(0, dot), sk.substr(dot + 1), v);
    cwd_keys.push_back(sk);
  }
  slam::app::AppConfig config;
  const auto base = std::filesystem::absolute(ini_path).parent_path().string();
  config.table().load(ini, ini_path, base, cwd_keys);
  if (!out_dir.empty()) config.output.dir = out_dir;
  config.quiet = quiet;
  if (strict) config.check.strict = true;

  slam::app::Pipeline pipeline(config);
  try {
    pipeline.run();
  } catch (const std::bad_alloc&) {
    throw slam::io::InputError(config.input.path +
                               ": out of memory while processing it (lower [slam] particles or raise [slam] "
                               "resolution; the previous outputs in " + config.output.dir + " are unchanged)");
  }
  if (slam::app::g_stop_requested) {
    std::cerr << "interrupted (" << (g_signal == SIGTERM ? "SIGTERM" : "SIGINT")
              << "): outputs cover the part processed\n";
    return 128 + (g_signal ? g_signal : SIGINT);
  }
  if (pipeline.suspect() && config.check.strict) {
    std::cerr << "slam_app: the map is suspect (see the warning above); exit code 3 (--strict)\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // reads and writes in progress complete
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    return run(argc, argv);
  } catch (const slam::app::Interrupted& e) {
    std::cerr << "slam_app: " << e.what() << " (" << (g_signal == SIGTERM ? "SIGTERM" : "SIGINT")
              << "): nothing written\n";
    return 128 + (g_signal ? g_signal : SIGINT);
  } catch (const std::bad_alloc&) {
    std::cerr << "slam_app: error: out of memory (lower [slam] particles or raise [slam] resolution)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "slam_app: error: " << e.what() << "\n";
    return 1;
  }
}
