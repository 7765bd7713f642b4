#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace slam::io {

/// Writes a file atomically: callers write to temp_path(), then commit()
/// renames it into place. Destroyed without commit(), the temporary is removed,
/// so a failed run never leaves a half-written output behind. The temporary
/// is ".<stem>.tmp<pid><ext>" beside the target (see remove_stale_temp_files).
/// Prefer write_file(); this class is for libraries that write by file name,
/// whose own error checks must then be trusted.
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

/// Writes `bytes` to `path` atomically. Every write, the flush to disk
/// (fsync) and the close are checked; the file is renamed into place only
/// when all of them succeeded. Throws InputError "<path>: cannot write output:
/// <reason>" (e.g. "No space left on device", "File too large") otherwise,
/// and leaves neither the file nor its temporary behind.
void write_file(const std::string& path, std::string_view bytes);
/// The same, gzip-compressed in memory first (level 1..9).
void write_gzip_file(const std::string& path, std::string_view bytes, int level = 1);
/// Writes `content` to `path` atomically (write_file).
void write_text_file(const std::string& path, const std::string& content);

/// Removes the temporaries that runs killed between a write and its rename
/// (SIGKILL, a power cut) left in `dir`: files named ".<name>.tmp<pid>[.ext]"
/// whose process no longer exists. Returns how many were removed.
std::size_t remove_stale_temp_files(const std::string& dir);

}  // namespace slam::io
