#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace slam::io {

/// The project's one JSON type (nlohmann-json): keys keep their insertion
/// order, so a summary reads in the order it was built. Build values with
/// <nlohmann/json.hpp>; this header only names the type.
using Json = nlohmann::ordered_json;

/// The one way JSON is written: compact, one line and a newline; NaN and
/// infinities as null; bytes of a path that are not UTF-8 replaced by U+FFFD.
std::string json_text(const Json& j);
/// Writes json_text(j) to `path` atomically (write_file).
void write_json_file(const std::string& path, const Json& j);

}  // namespace slam::io
