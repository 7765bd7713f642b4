#include "slam/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>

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

namespace {

[[noreturn]] void write_error(const std::string& path, int err) {
  fail(path, std::string("cannot write output: ") + std::strerror(err));
}

// Owns a file descriptor; closing is checked by close_checked().
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  int close_checked() {
    const int r = ::close(fd_);
    fd_ = -1;
    return r;
  }

 private:
  int fd_;
};

}  // namespace

void write_file(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  Fd fd(::open(f.temp_path().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) write_error(path, errno);
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(fd.get(), bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) write_error(path, errno);
    if (n == 0) write_error(path, EIO);
    done += static_cast<std::size_t>(n);
  }
  // A full disk can surface only at the flush or the close (delayed
  // allocation, network file systems): both are checked before the rename.
  if (::fsync(fd.get()) != 0 && errno != EINVAL && errno != EROFS) write_error(path, errno);
  if (fd.close_checked() != 0) write_error(path, errno);
  f.commit();
}

void write_gzip_file(const std::string& path, std::string_view bytes, int level) {
  z_stream z{};
  if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    fail(path, "cannot write output: zlib cannot start a gzip stream");
  std::string out;
  std::size_t in_done = 0;
  int r = Z_OK;
  // zlib counts in 32 bits: feed and drain at most 1 GiB at a time.
  constexpr std::size_t kStep = std::size_t{1} << 30;
  while (r != Z_STREAM_END) {
    if (z.avail_in == 0 && in_done < bytes.size()) {
      const std::size_t n = std::min(kStep, bytes.size() - in_done);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + in_done));
      z.avail_in = static_cast<uInt>(n);
      in_done += n;
    }
    const std::size_t used = out.size();
    const std::size_t room = std::min(kStep, std::max<std::size_t>(1 << 16, z.avail_in / 2));
    out.resize(used + room);
    z.next_out = reinterpret_cast<Bytef*>(out.data() + used);
    z.avail_out = static_cast<uInt>(room);
    r = deflate(&z, in_done == bytes.size() ? Z_FINISH : Z_NO_FLUSH);
    out.resize(used + room - z.avail_out);
    if (r != Z_OK && r != Z_STREAM_END && r != Z_BUF_ERROR) break;
  }
  deflateEnd(&z);
  if (r != Z_STREAM_END) fail(path, "cannot write output: gzip compression failed");
  write_file(path, out);
}

void write_text_file(const std::string& path, const std::string& content) { write_file(path, content); }

std::size_t remove_stale_temp_files(const std::string& dir) {
  static const std::regex temp_name(R"(^\..+\.tmp([0-9]{1,9})(\.[^.]*)?$)");
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::smatch m;
    if (!std::regex_match(name, m, temp_name) || !it->is_regular_file(ec)) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(m[1].str()));
    // A live process (ours, or another run writing here) still owns its file.
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno == EPERM) continue;
    std::error_code rm;
    if (std::filesystem::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace slam::io
