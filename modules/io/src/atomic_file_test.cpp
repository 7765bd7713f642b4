#include "slam/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"
#include "test_support.hpp"

using namespace slam;
namespace fs = std::filesystem;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t files_in(const std::string& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// Lowers RLIMIT_FSIZE for this process while alive, as a full disk would
// (SIGXFSZ ignored, so writes fail with EFBIG).
struct FileSizeLimit {
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved);
    old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit l = saved;
    l.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &l);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, old_handler);
  }
  rlimit saved{};
  void (*old_handler)(int) = nullptr;
};

}  // namespace

TEST(AtomicFile, WritesTextAndGzipBytes) {
  const auto dir = test::temp_dir("atomic");
  io::write_text_file(dir + "/a.txt", "hello\n");
  EXPECT_EQ(read_bytes(dir + "/a.txt"), "hello\n");
  const std::string big(3 << 20, 'x');
  io::write_gzip_file(dir + "/b.gz", big);
  gzFile g = gzopen((dir + "/b.gz").c_str(), "rb");
  ASSERT_NE(g, nullptr);
  std::string back(big.size() + 1, '\0');
  EXPECT_EQ(gzread(g, back.data(), static_cast<unsigned>(back.size())), static_cast<int>(big.size()));
  gzclose(g);
  back.resize(big.size());
  EXPECT_EQ(back, big);
  EXPECT_EQ(files_in(dir), 2u);  // no temporaries
}

TEST(AtomicFile, FullDiskIsAnErrorAndCommitsNothing) {
  const auto dir = test::temp_dir("atomic");
  io::write_text_file(dir + "/keep.txt", "old contents\n");
  try {
    const FileSizeLimit limit(4096);
    io::write_file(dir + "/keep.txt", std::string(10000, 'n'));
    FAIL() << "a write beyond RLIMIT_FSIZE succeeded";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("keep.txt: cannot write output: File too large"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read_bytes(dir + "/keep.txt"), "old contents\n");  // the old file stands, whole
  EXPECT_EQ(files_in(dir), 1u);
  EXPECT_THROW(io::write_text_file(dir + "/no/such/folder/x.txt", "x"), io::InputError);
}

TEST(AtomicFile, RemovesOnlyStaleTemporaries) {
  const auto dir = test::temp_dir("atomic");
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);  // now a pid no process has
  const std::string dead = std::to_string(child), live = std::to_string(::getpid());
  for (const std::string& name : std::vector<std::string>{".map.tmp" + dead + ".pgm", ".summary.tmp" + dead + ".json", ".noext.tmp" + dead,
                                  ".map.tmp" + live + ".pgm", "map.pgm", ".hidden", "x.tmp" + dead + ".pgm"})
    test::write_file(dir + "/" + name, "x");
  EXPECT_EQ(io::remove_stale_temp_files(dir), 3u);
  EXPECT_TRUE(fs::exists(dir + "/.map.tmp" + live + ".pgm"));  // ours: still being written
  EXPECT_TRUE(fs::exists(dir + "/map.pgm"));
  EXPECT_TRUE(fs::exists(dir + "/.hidden"));
  EXPECT_TRUE(fs::exists(dir + "/x.tmp" + dead + ".pgm"));  // not our pattern
  EXPECT_EQ(io::remove_stale_temp_files(dir + "/absent"), 0u);
}
