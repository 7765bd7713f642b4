#include "slam/io/atomic_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"

namespace slam::io {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const auto p = std::filesystem::path(path_);
  // Keep the extension last so libraries that pick a format by name still work.
  temp_ = (p.parent_path() / ("." + p.stem().string() + ".tmp" + std::to_string(::getpid()) + p.extension().string()))
              .string();
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) fail(path_, "cannot write output: " + ec.message());
  committed_ = true;
}

void write_text_file(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  {
    std::ofstream out(f.temp_path(), std::ios::binary);
    out << content;
    if (!out.good()) fail(path, "cannot write output");
  }
  f.commit();
}

}  // namespace slam::io
