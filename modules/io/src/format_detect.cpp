#include "slam/io/format_detect.hpp"

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

namespace fs = std::filesystem;

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The first bytes of a file, gunzipped when it is gzip.
std::string head(const std::string& path, std::size_t n) {
  struct Closer {
    void operator()(gzFile_s* g) const { gzclose(g); }
  };
  std::unique_ptr<gzFile_s, Closer> g(gzopen(path.c_str(), "rb"));
  if (!g) return "";
  std::string buf(n, '\0');
  const int got = gzread(g.get(), buf.data(), static_cast<unsigned>(n));
  buf.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return buf;
}

}  // namespace

std::string detect_format(const std::string& path) {
  std::error_code ec;
  if (path.empty()) fail("[input] path", "no input given (set input.path)");
  if (!fs::exists(path, ec)) fail(path, "input not found");
  if (fs::is_directory(path, ec)) {
    bool encoders = false, bag = false;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      const std::string name = e.path().filename().string();
      if (name == "metadata.yaml" || ends_with(name, ".db3")) bag = true;
      if (std::regex_match(name, std::regex(R"(Encoders\d+\.npz)"))) encoders = true;
    }
    if (bag) return "rosbag";
    if (encoders) return "ece276a";
    fail(path, "a folder with neither Encoders<N>.npz (ECE276A) nor a rosbag2 metadata.yaml / .db3: set input.format");
  }
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ends_with(name, ".bag") || ends_with(name, ".bag.active") || ends_with(name, ".db3") || name == "metadata.yaml")
    return "rosbag";
  if (ends_with(name, ".rawlog")) return "rawlog";
  for (const char* e : {".clf", ".log", ".clf.gz", ".log.gz"})
    if (ends_with(name, e)) return "carmen";
  const std::string h = head(path, 4096);
  if (h.rfind("#ROSBAG", 0) == 0 || h.rfind("SQLite format 3", 0) == 0) return "rosbag";
  for (const char* m : {"FLASER ", "ROBOTLASER1 ", "ODOM ", "PARAM "})
    if (h.find(std::string("\n") + m) != std::string::npos || h.rfind(m, 0) == 0) return "carmen";
  fail(path, "cannot tell the input format (not an ECE276A folder, ROS bag, rawlog or CARMEN log): set input.format");
}

int detect_ece276a_dataset(const std::string& folder, int preferred) {
  std::error_code ec;
  if (fs::exists(fs::path(folder) / ("Encoders" + std::to_string(preferred) + ".npz"), ec)) return preferred;
  int found = -1, count = 0;
  const std::regex re(R"(Encoders(\d+)\.npz)");
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, re)) found = std::stoi(m[1]), ++count;
  }
  return count == 1 ? found : preferred;
}

}  // namespace slam::io
