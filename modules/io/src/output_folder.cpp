#include "slam/io/output_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kManifest = ".slam_outputs";

bool process_alive(pid_t pid) { return pid == ::getpid() || ::kill(pid, 0) == 0 || errno == EPERM; }

// Relative paths of the regular files under `root`.
std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), root).generic_string());
  return out;
}

std::set<std::string> read_manifest(const fs::path& dir) {
  std::set<std::string> out;
  std::ifstream in(dir / kManifest);
  for (std::string line; std::getline(in, line);) {
    const fs::path p(line);
    // Only plain relative paths inside the folder: a manifest must never
    // make us delete anything else.
    if (line.empty() || p.is_absolute() || line.find("..") != std::string::npos) continue;
    out.insert(p.generic_string());
  }
  return out;
}

}  // namespace

OutputFolder::OutputFolder(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  if (fs::exists(dir_, ec) && !fs::is_directory(dir_, ec)) fail(dir_, "the output folder exists and is not a folder");
  fs::create_directories(dir_, ec);
  if (ec) fail(dir_, "cannot create the output folder: " + ec.message());
  // What killed runs left: their staging folders, and temporaries of older versions.
  static const std::regex staging_name(R"(^\.staging\.([0-9]{1,9})$)");
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || !std::regex_match(name, m, staging_name)) continue;
    if (process_alive(static_cast<pid_t>(std::stol(m[1].str())))) continue;
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    if (!rm) ++stale_;
  }
  stale_ += remove_stale_temp_files(dir_) + remove_stale_temp_files(dir_ + "/snapshots");
  staging_ = (fs::path(dir_) / (".staging." + std::to_string(::getpid()))).string();
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) fail(dir_, "cannot write into the output folder: " + ec.message());
  // Writable for files too (a read-only mount can still list folders).
  write_text_file(staging_ + "/.probe", "");
  fs::remove(staging_ + "/.probe", ec);
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
}

void OutputFolder::commit() {
  const fs::path dir(dir_), staging(staging_);
  const auto written = files_under(staging);
  const auto previous = read_manifest(dir);
  for (const auto& rel : written) {
    const fs::path target = dir / rel;
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    fs::rename(staging / rel, target, ec);
    if (ec) fail(target.string(), "cannot move the output into place: " + ec.message());
  }
  // The previous run's outputs that this run did not write go too.
  std::set<fs::path> emptied;
  for (const auto& rel : previous) {
    if (written.count(rel) || rel == kManifest) continue;
    std::error_code ec;
    if (fs::is_regular_file(dir / rel, ec) && fs::remove(dir / rel, ec)) emptied.insert((dir / rel).parent_path());
  }
  for (const auto& d : emptied) {
    std::error_code ec;
    if (d != dir && fs::is_empty(d, ec)) fs::remove(d, ec);
  }
  std::string manifest;
  for (const auto& rel : written) manifest += rel + "\n";
  write_text_file((dir / kManifest).string(), manifest);
  committed_ = true;
}

}  // namespace slam::io
