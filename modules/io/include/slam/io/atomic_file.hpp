#pragma once
#include <string>

namespace slam::io {

/// Writes a file atomically: callers write to temp_path(), then commit()
/// renames it into place. Destroyed without commit(), the temporary is removed,
/// so a failed run never leaves a half-written output behind.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  void commit();

 private:
  std::string path_;
  std::string temp_;
  bool committed_ = false;
};

/// Writes `content` to `path` atomically.
void write_text_file(const std::string& path, const std::string& content);

}  // namespace slam::io
