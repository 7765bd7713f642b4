// libFuzzer target: slam::io::NpzFile::read on a file made from the input.
// First byte even: the rest is the file itself (fuzzes the zip container).
// Odd: the rest, split at '|' bytes, becomes the entries of a valid zip
// (fuzzes the entry handling past libzip's CRC checks). Only InputError may
// escape; every array read back must be usable.
#include <unistd.h>
#include <zip.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_files.hpp"
#include "slam/io/error.hpp"
#include "slam/io/npz.hpp"

namespace {

void write_zip(const std::string& path, const std::uint8_t* data, std::size_t size, bool deflate) {
  int err = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) std::abort();
  std::size_t start = 0, k = 0;
  for (std::size_t i = 0; i <= size; ++i) {
    if (i < size && data[i] != '|') continue;
    zip_source_t* src = zip_source_buffer(z, data + start, i - start, 0);
    const std::string name = "k" + std::to_string(k) + (k % 3 ? ".npy" : "");  // some without .npy
    ++k;
    const zip_int64_t idx = src ? zip_file_add(z, name.c_str(), src, ZIP_FL_OVERWRITE) : -1;
    if (idx < 0) {
      zip_source_free(src);
      std::abort();
    }
    zip_set_file_compression(z, static_cast<zip_uint64_t>(idx), deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
    start = i + 1;
    if (k >= 8) break;
  }
  if (zip_close(z) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = slam::fuzz::input_file("npz", ".npz");
  if (size == 0) return 0;
  if (data[0] & 1) write_zip(path, data + 1, size - 1, data[0] & 2);
  else slam::fuzz::write_input(path, data + 1, size - 1);
  try {
    const auto npz = slam::io::NpzFile::read(path);
    for (const auto& key : npz.keys()) {
      const auto& a = npz.at(key);
      if (a.as_double().size() != a.size()) std::abort();
      try {
        (void)npz.vector(key);
      } catch (const slam::io::InputError&) {
      }
      try {
        (void)npz.scalar(key);
      } catch (const slam::io::InputError&) {
      }
    }
  } catch (const slam::io::InputError&) {
  }
  return 0;
}
