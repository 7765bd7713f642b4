#include "slam/io/occupancy_grid.hpp"

#include <mrpt/io/CMemoryStream.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CArchive.h>

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

namespace fs = std::filesystem;

// A gridmap bigger than this (decompressed) is no map we could use.
constexpr std::uint64_t kMaxBytes = std::uint64_t{1} << 30;
constexpr double kMaxCells = 400e6;

void check_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "map file not found");
  if (fs::is_directory(path, ec)) fail(path, "is a folder, not a map file");
  if (fs::file_size(path, ec) == 0) fail(path, "map file is empty");
}

// The whole file, gunzipped if it is gzip (zlib reads plain files as they
// are); a cut or corrupt gzip stream is an error, not a short map.
std::string read_all(const std::string& path) {
  struct Closer {
    void operator()(gzFile_s* g) const { gzclose(g); }
  };
  std::unique_ptr<gzFile_s, Closer> g(gzopen(path.c_str(), "rb"));
  if (!g) fail(path, "cannot open the map file");
  std::string out;
  std::vector<char> buf(1 << 20);
  for (;;) {
    const int got = gzread(g.get(), buf.data(), static_cast<unsigned>(buf.size()));
    int err = Z_OK;
    const char* msg = gzerror(g.get(), &err);
    if (got < 0 || err != Z_OK) fail(path, std::string("truncated or corrupt gzip data (zlib: ") + msg + ")");
    if (got == 0) return out;
    out.append(buf.data(), static_cast<std::size_t>(got));
    if (out.size() > kMaxBytes) fail(path, "larger than 1 GiB: not a gridmap this program can use");
  }
}

void check_geometry(const OccupancyGrid& g) {
  if (!(g.resolution >= 1e-3 && g.resolution <= 10))
    fail(g.source, "implausible map resolution " + std::to_string(g.resolution) + " m per cell");
  if (g.width <= 0 || g.height <= 0) fail(g.source, "the map has no cells");
  if (!std::isfinite(g.origin_x) || !std::isfinite(g.origin_y)) fail(g.source, "the map origin is not finite");
}

std::string trim(std::string s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  s = s.substr(a, b - a + 1);
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) s = s.substr(1, s.size() - 2);
  return s;
}

double number(const std::string& path, const std::string& key, const std::string& text) {
  std::istringstream in(text);
  double v = 0;
  std::string rest;
  if (!(in >> v) || (in >> rest) || !std::isfinite(v)) fail(path, key + ": '" + text + "' is not a number");
  return v;
}

// MRPT sizes the grid from its header before it reads the cells: check that
// header against the bytes there are, so a corrupt one cannot allocate
// gigabytes. Layout: 0x80 | name length, the class name, a version byte,
// (version >= 2) bits per cell, size_x, size_y (uint32), x_min, x_max,
// y_min, y_max, resolution (float32), then the cells.
void check_header(const std::string& path, const std::string& bytes) {
  static const std::string name = "mrpt::maps::COccupancyGridMap2D";
  if (bytes.size() < 1 + name.size() || static_cast<unsigned char>(bytes[0]) != (0x80 | name.size()) ||
      bytes.compare(1, name.size(), name) != 0)
    return;  // not this class: MRPT's own reader says what it is
  std::size_t at = 1 + name.size();
  auto need = [&](std::size_t n) {
    if (bytes.size() < at + n) fail(path, "not an MRPT gridmap: the file ends inside its header");
  };
  need(1);
  const int version = static_cast<unsigned char>(bytes[at++]);
  int bits = 16;
  if (version >= 2) {
    need(1);
    bits = static_cast<unsigned char>(bytes[at++]);
  }
  if (bits != 8 && bits != 16) fail(path, "not an MRPT gridmap: " + std::to_string(bits) + " bits per cell");
  need(8 + 20);
  float f[5];
  std::memcpy(f, bytes.data() + at + 8, sizeof f);
  const double res = f[4], cells_x = (static_cast<double>(f[1]) - f[0]) / res, cells_y = (static_cast<double>(f[3]) - f[2]) / res;
  if (!(res >= 1e-3 && res <= 10) || !(cells_x >= 0) || !(cells_y >= 0) || !std::isfinite(cells_x * cells_y))
    fail(path, "not an MRPT gridmap: implausible bounds or resolution in its header");
  const double cells = std::round(cells_x) * std::round(cells_y);  // as MRPT sizes it
  if (cells > kMaxCells) fail(path, "the map has more than 400 million cells");
  if (cells * bits / 8 > static_cast<double>(bytes.size()))
    fail(path, "not an MRPT gridmap: its header announces more cells than the file holds (truncated?)");
}

}  // namespace

OccupancyGrid read_gridmap(const std::string& path) {
  check_file(path);
  const std::string bytes = read_all(path);
  check_header(path, bytes);
  mrpt::maps::COccupancyGridMap2D grid;
  try {
    mrpt::io::CMemoryStream mem;
    mem.assignMemoryNotOwn(bytes.data(), bytes.size());
    auto ar = mrpt::serialization::archiveFrom(mem);
    auto obj = ar.ReadObject();
    auto m = std::dynamic_pointer_cast<mrpt::maps::COccupancyGridMap2D>(obj);
    if (!m) fail(path, std::string("holds a ") + (obj ? obj->GetRuntimeClass()->className : "null object") +
                           ", not an MRPT COccupancyGridMap2D");
    grid = *m;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    fail(path, "not a gridmap: its header asks for more memory than the machine has");
  } catch (const std::exception& e) {
    std::string what = e.what();
    const auto msg = what.find("Message:");
    if (msg != std::string::npos) what = what.substr(msg + 8);
    what = what.substr(what.find_first_not_of(" \t\n") == std::string::npos ? 0 : what.find_first_not_of(" \t\n"));
    what = what.substr(0, std::min<std::size_t>(what.find('\n'), 160));
    fail(path, "not an MRPT gridmap (COccupancyGridMap2D, optionally gzip): " + what);
  }
  OccupancyGrid g;
  g.source = path;
  g.resolution = grid.getResolution();
  g.origin_x = grid.getXMin();
  g.origin_y = grid.getYMin();
  g.width = static_cast<int>(grid.getSizeX());
  g.height = static_cast<int>(grid.getSizeY());
  check_geometry(g);
  if (static_cast<double>(g.width) * g.height > kMaxCells) fail(path, "the map has more than 400 million cells");
  g.occupied.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) g.occupied[static_cast<std::size_t>(j) * g.width + i] = 1.0f - grid.getCell(i, j);
  return g;
}

namespace {

/// The keys of a map_server YAML that the map needs.
struct MapYaml {
  std::string image, mode = "trinary";
  double resolution = 0, occupied_thresh = 0.65, free_thresh = 0.196, origin_x = 0, origin_y = 0;
  bool negate = false;
};

MapYaml parse_map_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open the map YAML");
  MapYaml y;
  std::string origin, line;
  bool have_res = false, have_origin = false;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    if (trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) fail(path, "line " + std::to_string(n) + ": expected 'key: value'");
    const std::string key = trim(line.substr(0, colon)), value = trim(line.substr(colon + 1));
    if (key == "image") y.image = value;
    else if (key == "resolution") y.resolution = number(path, key, value), have_res = true;
    else if (key == "origin") origin = value, have_origin = true;
    else if (key == "negate") y.negate = number(path, key, value) != 0;
    else if (key == "occupied_thresh") y.occupied_thresh = number(path, key, value);
    else if (key == "free_thresh") y.free_thresh = number(path, key, value);
    else if (key == "mode") y.mode = value;
  }
  if (y.image.empty()) fail(path, "no 'image:' key: not a map_server map");
  if (!have_res) fail(path, "no 'resolution:' key");
  if (!have_origin) fail(path, "no 'origin:' key");
  if (y.mode != "trinary" && y.mode != "scale") fail(path, "mode '" + y.mode + "' is not supported (trinary or scale)");
  std::replace(origin.begin(), origin.end(), ',', ' ');
  if (origin.size() < 2 || origin.front() != '[' || origin.back() != ']')
    fail(path, "origin: expected [x, y, yaw], got '" + origin + "'");
  std::istringstream o(origin.substr(1, origin.size() - 2));
  double yaw = 0;
  if (!(o >> y.origin_x >> y.origin_y >> yaw)) fail(path, "origin: expected [x, y, yaw], got '" + origin + "'");
  if (std::abs(yaw) > 1e-9) fail(path, "origin: rotated maps (yaw " + std::to_string(yaw) + ") are not supported");
  return y;
}

// cv::imread picks its decoder by sniffing the content, and some of the
// decoders OpenCV links (GDCM's DICOM reader) abort the process on a damaged
// file: only the formats map_server maps come in are handed to it.
void check_map_picture_format(const std::string& image_path) {
  std::ifstream in(image_path, std::ios::binary);
  char m[8] = {};
  in.read(m, sizeof m);
  const auto starts = [&](const char* magic, std::size_t n) { return in.gcount() >= static_cast<std::streamsize>(n) && std::memcmp(m, magic, n) == 0; };
  const bool pnm = starts("P", 1) && m[1] >= '1' && m[1] <= '6';
  if (!(pnm || starts("\x89PNG\r\n\x1a\n", 8) || starts("BM", 2) || starts("\xff\xd8\xff", 3)))
    fail(image_path, "map image is not a PGM/PPM, PNG, BMP or JPEG file");
}

cv::Mat read_map_picture(const std::string& path, const std::string& image) {
  const fs::path image_path = fs::path(image).is_absolute() ? fs::path(image) : fs::path(path).parent_path() / image;
  if (!fs::exists(image_path)) fail(path, "its image '" + image_path.string() + "' is missing");
  check_map_picture_format(image_path.string());
  cv::Mat m;
  try {
    m = cv::imread(image_path.string(), cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    fail(image_path.string(), std::string("unreadable map image: ") + e.what());
  }
  if (m.empty()) fail(image_path.string(), "unreadable or corrupt map image");
  return m;
}

}  // namespace

OccupancyGrid read_map_server_yaml(const std::string& path) {
  check_file(path);
  const MapYaml y = parse_map_yaml(path);
  const cv::Mat m = read_map_picture(path, y.image);
  OccupancyGrid g;
  g.source = path;
  g.resolution = y.resolution;
  g.origin_x = y.origin_x;
  g.origin_y = y.origin_y;
  g.width = m.cols;
  g.height = m.rows;
  check_geometry(g);
  g.occupied.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int r = 0; r < m.rows; ++r) {
    const auto* px = m.ptr<std::uint8_t>(r);
    const int j = m.rows - 1 - r;  // image row 0 is the top
    for (int i = 0; i < m.cols; ++i) {
      const double p = y.negate ? px[i] / 255.0 : (255 - px[i]) / 255.0;
      float v = 0.5f;  // map_server: between the thresholds is unknown
      if (y.mode == "scale") v = p > y.occupied_thresh || p < y.free_thresh ? static_cast<float>(p) : 0.5f;
      else v = p > y.occupied_thresh ? 1.0f : (p < y.free_thresh ? 0.0f : 0.5f);
      g.occupied[static_cast<std::size_t>(j) * g.width + i] = v;
    }
  }
  return g;
}

OccupancyGrid read_occupancy_grid(const std::string& path) {
  std::string name = fs::path(path).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  auto ends = [&](const std::string& s) { return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0; };
  if (ends(".yaml") || ends(".yml")) return read_map_server_yaml(path);
  if (ends(".gridmap") || ends(".gridmap.gz")) return read_gridmap(path);
  check_file(path);
  fail(path, "not a map file this program reads: expected an MRPT .gridmap (as slam_app writes) or a map_server .yaml");
}

}  // namespace slam::io
