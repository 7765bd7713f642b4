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

/// Deflate (zip entries, PNG data) expands its input at most 1032:1, so a
/// container declaring more decoded bytes than that over its compressed ones
/// is corrupt (or a bomb): readers refuse it before sizing any buffer by it.
constexpr unsigned long long kMaxDeflateRatio = 1032;

}  // namespace slam::io
