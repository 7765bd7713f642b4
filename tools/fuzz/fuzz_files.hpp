#pragma once
// For fuzz targets whose parsers read files: the input, written to one file
// per process.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace slam::fuzz {

inline std::string input_file(const std::string& tag, const std::string& ext) {
  return "/tmp/slam_fuzz_" + tag + "_" + std::to_string(::getpid()) + ext;
}

inline void write_input(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

}  // namespace slam::fuzz
