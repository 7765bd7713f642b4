#pragma once
#include <stdexcept>
#include <string>

namespace slam::io {

/// Every bad input (missing file, corrupt container, wrong key, dtype, shape,
/// malformed line, ...) is reported with this exception. The message always
/// starts with the file name, then the key or line, then what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Builds "<file>: <detail>" messages consistently.
[[noreturn]] void fail(const std::string& file, const std::string& detail);

}  // namespace slam::io
