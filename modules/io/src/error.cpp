#include "slam/io/error.hpp"

namespace slam::io {

void fail(const std::string& file, const std::string& detail) {
  throw InputError(file + ": " + detail);
}

}  // namespace slam::io
