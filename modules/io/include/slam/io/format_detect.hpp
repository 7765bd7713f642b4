#pragma once
#include <string>

namespace slam::io {

/// The input format of `path` by its name and first bytes: "ece276a" (a
/// folder with Encoders<N>.npz), "rosbag" (.bag, .db3, a rosbag2 folder or
/// its metadata.yaml), "rawlog" (.rawlog) or "carmen" (.clf, .log, their .gz,
/// or text with CARMEN messages). Throws InputError naming the path when it
/// is missing or none of these.
std::string detect_format(const std::string& path);

/// The data set number <N> of an ECE276A folder: `preferred` when
/// Encoders<preferred>.npz is there, else the only Encoders<N>.npz of the
/// folder, else `preferred` (the loader then names the missing file).
int detect_ece276a_dataset(const std::string& folder, int preferred);

}  // namespace slam::io
