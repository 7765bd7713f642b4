#include "slam/io/tum.hpp"

#include <mrpt/math/CQuaternion.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io {

std::vector<TumPose> read_tum(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "file not found or unreadable");
  std::vector<TumPose> out;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    double v[8];
    for (double& x : v) {
      if (!(ss >> x)) fail(path, "line " + std::to_string(n) + ": expected 't x y z qx qy qz qw'");
      if (!std::isfinite(x)) fail(path, "line " + std::to_string(n) + ": non-finite value");
    }
    std::string extra;
    if (ss >> extra) fail(path, "line " + std::to_string(n) + ": unexpected trailing field '" + extra + "'");
    const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(norm - 1.0) > 1e-3) fail(path, "line " + std::to_string(n) + ": quaternion is not unit length");
    mrpt::math::CQuaternionDouble q(v[7] / norm, v[4] / norm, v[5] / norm, v[6] / norm);
    out.push_back({v[0], mrpt::poses::CPose3D(q, v[1], v[2], v[3])});
  }
  return out;
}

void write_tum(const std::string& path, const std::vector<TumPose>& poses, const std::string& header_comment) {
  std::string text;
  if (!header_comment.empty()) text += "# " + header_comment + "\n";
  text += "# t x y z qx qy qz qw\n";
  char buf[256];
  for (const auto& p : poses) {
    mrpt::math::CQuaternionDouble q;
    p.pose.getAsQuaternion(q);
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", p.t, p.pose.x(), p.pose.y(),
                  p.pose.z(), q.x(), q.y(), q.z(), q.r());
    text += buf;
  }
  write_text_file(path, text);
}

}  // namespace slam::io
