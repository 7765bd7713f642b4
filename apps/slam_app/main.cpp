// slam_app: particle-filter SLAM from a recorded run, driven by one ini file.
//   slam_app --ini config/ds20.ini [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet]
//   slam_app --help     lists every section and key with its default.
#include <csignal>
#include <filesystem>
#include <iostream>

#include "app_config.hpp"
#include "pipeline.hpp"
#include "slam/io/error.hpp"
#include "slam/parallel/parallel.hpp"

namespace {

void usage(std::ostream& out) {
  out << "Usage: slam_app --ini FILE [--out DIR] [--set SECTION.KEY=VALUE]... [--quiet]\n"
         "  --ini FILE          configuration (MRPT ini dialect); relative paths in it resolve\n"
         "                      against the ini file's folder\n"
         "  --out DIR           output folder (overrides [output] dir)\n"
         "  --set S.K=V         override any ini key (repeatable); relative paths resolve\n"
         "                      against the working directory\n"
         "  --quiet             no progress or summary on stderr\n"
         "  --help              this text and every ini key with its default\n"
         "  --help-ini          every key as a commented ini file (config/reference.ini)\n";
}

void on_sigint(int) { slam::app::g_stop_requested = true; }

int run(int argc, char** argv) {
  std::string ini_path, out_dir;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool quiet = false;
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
      defaults.table().print_ini(std::cout, "slam_app");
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
    } else {
      usage(std::cerr);
      throw std::runtime_error("unknown argument '" + a + "'");
    }
  }
  if (ini_path.empty()) {
    usage(std::cerr);
    throw std::runtime_error("--ini FILE is required");
  }
  auto ini = slam::config::IniFile::read(ini_path);
  std::vector<std::string> cwd_keys;
  for (const auto& [sk, v] : overrides) {
    const auto dot = sk.find('.');
    ini.set(sk.substr(0, dot), sk.substr(dot + 1), v);
    cwd_keys.push_back(sk);
  }
  slam::app::AppConfig config;
  const auto base = std::filesystem::absolute(ini_path).parent_path().string();
  config.table().load(ini, base, cwd_keys, " (see slam_app --help)");
  if (!out_dir.empty()) config.output.dir = out_dir;
  config.quiet = quiet;

  std::signal(SIGINT, on_sigint);
  slam::parallel::Arena(config.run.threads).run([&] { slam::app::Pipeline(config).run(); });
  if (slam::app::g_stop_requested) {
    std::cerr << "interrupted: outputs cover the part processed\n";
    return 130;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "slam_app: error: " << e.what() << "\n";
    return 1;
  }
}
