#pragma once
#include <mrpt/poses/CPose3D.h>

#include <string>
#include <vector>

namespace slam::io {

/// One row of a TUM trajectory file: `t x y z qx qy qz qw`.
struct TumPose {
  double t = 0;
  mrpt::poses::CPose3D pose;
};

/// Reads a TUM trajectory; '#' lines and blank lines are skipped. Throws
/// InputError naming the file and line for malformed or non-finite rows.
std::vector<TumPose> read_tum(const std::string& path);
/// Writes atomically, with full precision for stamps (UNIX seconds need 6 decimals).
void write_tum(const std::string& path, const std::vector<TumPose>& poses, const std::string& header_comment = "");

}  // namespace slam::io
