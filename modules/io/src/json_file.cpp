#include "slam/io/json_file.hpp"

#include <nlohmann/json.hpp>

#include "slam/io/atomic_file.hpp"

namespace slam::io {

std::string json_text(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; }

void write_json_file(const std::string& path, const Json& j) { write_file(path, json_text(j)); }

}  // namespace slam::io
