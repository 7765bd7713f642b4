#include "test_support.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace slam::test {
namespace fs = std::filesystem;

std::string data_dir() {
  const fs::path p(SLAM_DATA_DIR);
  return fs::is_directory(p) ? p.string() : std::string();
}

std::string temp_dir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = tag;
  if (info) name += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (auto& c : name)
    if (c == '/') c = '_';
  const fs::path p = fs::temp_directory_path() / ("slam_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

int run(const std::string& command, std::string* output) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  while (std::fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ensure_numpy() {
  static std::once_flag once;
  static std::string reason;
  std::call_once(once, [] {
    if (run("python3 -c 'import numpy'") == 0) return;
    std::string out;
    if (run("python3 -m pip install --quiet numpy", &out) != 0 || run("python3 -c 'import numpy'") != 0)
      reason = "numpy is not importable and 'python3 -m pip install numpy' failed: " + out;
  });
  return reason;
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream f(path, std::ios::binary);
  f << content;
}

}  // namespace slam::test
