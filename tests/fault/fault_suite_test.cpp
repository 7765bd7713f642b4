// The fault suite: hostile inputs and faults, the way a careless user, a
// broken recorder, a full disk or a scheduler supply them, each run against
// the real slam_app in a child process. Every case must end as a clear error
// (exit 1, naming the file or key and the problem) or a warning with counts,
// never as a crash, a half-written file or a silent exit 0. Each case builds
// its input from the simulator's data set (tests/fault/fault_world.ini) or the
// io writers, and checks the exit code, the message, the child's peak memory
// and what the output folder holds afterwards.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zip.h>
#include <zlib.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "fault_inputs.hpp"
#include "slam/io/images.hpp"
#include "slam/io/npz.hpp"
#include "slam/io/tum.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using slam::fault::ChildResult;
using slam::fault::ChildRun;
using slam::io::NpyArray;

namespace {

constexpr double kPeakLimitMib = 1024;  // the issue's bound for these inputs
constexpr std::size_t kScans = 818;     // lidar scans (and encoder samples) of the simulated set

ChildResult run_app(const std::vector<std::string>& args, ChildRun run = {}) {
  run.argv = {SLAM_APP_EXE};
  run.argv.insert(run.argv.end(), args.begin(), args.end());
  auto r = slam::fault::run_child(run);
  // Kept in the test report (--gtest_output=json): the largest child of the case.
  static std::string test;
  static double largest = 0;
  const std::string current = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  if (current != test) test = current, largest = 0;
  largest = std::max(largest, r.peak_rss_mib);
  ::testing::Test::RecordProperty("peak_rss_mib", std::to_string(static_cast<int>(std::lround(largest))));
  return r;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::size_t tum_rows(const std::string& path) { return slam::io::read_tum(path).size(); }

std::string text_of(const std::string& path) { return slam::fault::read_bytes(path); }

// A binary PGM ("P5 W H MAXVAL" and one byte per pixel) with all its pixels.
bool whole_binary_pgm(const std::string& bytes) {
  std::istringstream in(bytes);
  std::string magic;
  long w = 0, h = 0, maxval = 0;
  if (!(in >> magic >> w >> h >> maxval) || magic != "P5" || w <= 0 || h <= 0 || maxval != 255) return false;
  const auto header = static_cast<std::size_t>(in.tellg()) + 1;  // one white-space byte ends the header
  return bytes.size() == header + static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
}

// A gzip file is complete when zlib reads it to its end without an error.
bool gzip_complete(const std::string& path) {
  gzFile g = gzopen(path.c_str(), "rb");
  if (!g) return false;
  char buf[1 << 16];
  int got = 0, err = Z_OK;
  while ((got = gzread(g, buf, sizeof buf)) > 0) {
  }
  gzerror(g, &err);
  gzclose(g);
  return got == 0 && err == Z_OK;
}

// Every file under `dir` is a complete one of its kind; no temporaries or
// staging folders remain.
void expect_outputs_complete(const std::string& dir) {
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  static const std::regex temp_name(R"(^\..+\.tmp[0-9]+(\.[^.]*)?$)");
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = e.path().filename().string(), ext = e.path().extension().string(), p = e.path().string();
    if (e.is_directory()) {
      EXPECT_EQ(name.rfind(".staging.", 0), std::string::npos) << "staging folder left behind: " << p;
      continue;
    }
    if (name == ".slam_outputs") continue;  // the manifest of the current set
    EXPECT_FALSE(std::regex_match(name, temp_name)) << "temporary left behind: " << p;
    EXPECT_GT(fs::file_size(p), 0u) << "empty output: " << p;
    if (ext == ".tum") {
      EXPECT_NO_THROW(slam::io::read_tum(p)) << p;
      EXPECT_EQ(text_of(p).back(), '\n') << "cut short: " << p;
    } else if (ext == ".png") {
      EXPECT_NO_THROW(slam::io::read_color_png(p)) << "unreadable image: " << p;
    } else if (ext == ".pgm") {
      EXPECT_TRUE(whole_binary_pgm(text_of(p))) << "cut short: " << p;
    } else if (ext == ".yaml") {
      const auto t = text_of(p);
      EXPECT_TRUE(has(t, "resolution:") && t.back() == '\n') << "cut short: " << p;
    } else if (ext == ".json") {
      const auto t = text_of(p);
      EXPECT_TRUE(t.size() > 2 && t.front() == '{' && t.substr(t.size() - 2) == "}\n") << "cut short: " << p;
    } else if (ext == ".gridmap") {
      EXPECT_TRUE(gzip_complete(p)) << "cut short: " << p;
    } else {
      ADD_FAILURE() << "unexpected output file " << p;
    }
  }
}

// Everything in an output folder (hidden files and folders too).
std::vector<std::string> outputs_in(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::is_directory(dir)) return names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The staging folder a running slam_app writes into.
std::string staging_of(const std::string& out, pid_t pid) { return out + "/.staging." + std::to_string(pid); }

// A bad input: exit 1 with one error line naming the file (or key) and the
// problem, bounded memory, and no output at all.
void expect_input_error(const ChildResult& r, const std::string& file, const std::string& problem,
                        const std::string& out) {
  EXPECT_EQ(r.exit_code, 1) << slam::fault::describe(r) << "\n" << r.output;
  EXPECT_TRUE(has(r.output, "slam_app: error: ")) << r.output;
  EXPECT_TRUE(has(r.output, file)) << "the message does not name " << file << ":\n" << r.output;
  EXPECT_TRUE(has(r.output, problem)) << "expected '" << problem << "' in:\n" << r.output;
  EXPECT_LT(r.peak_rss_mib, kPeakLimitMib);
  EXPECT_TRUE(outputs_in(out).empty()) << "a failed run wrote outputs into " << out;
}

// A tolerated fault: exit 0 with the warning, bounded memory, complete outputs.
void expect_warned_run(const ChildResult& r, const std::string& warning, const std::string& out) {
  EXPECT_EQ(r.exit_code, 0) << slam::fault::describe(r) << "\n" << r.output;
  EXPECT_TRUE(has(r.output, "warning: ")) << r.output;
  EXPECT_TRUE(has(r.output, warning)) << "expected the warning '" << warning << "' in:\n" << r.output;
  EXPECT_LT(r.peak_rss_mib, kPeakLimitMib);
  ASSERT_TRUE(fs::exists(out + "/summary.json")) << r.output;
  EXPECT_TRUE(has(text_of(out + "/summary.json"), warning)) << "summary.json lacks the warning";
  expect_outputs_complete(out);
}

NpyArray int32_array(const std::vector<std::int32_t>& v, std::vector<std::size_t> shape) {
  NpyArray a;
  a.dtype = NpyArray::DType::I32;
  a.shape = std::move(shape);
  a.bytes.resize(v.size() * 4);
  std::memcpy(a.bytes.data(), v.data(), a.bytes.size());
  return a;
}

// A fixture per case: a fresh copy of the simulated set, an ini, an output folder.
class Fault : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = slam::test::temp_dir("fault");
    data_ = slam::fault::copy_set(root_ + "/data");
    out_ = root_ + "/out";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  std::string ini(bool camera = false, const std::string& extra = "") {
    return slam::fault::write_ece276a_ini(root_ + "/run.ini", data_, camera, extra);
  }
  std::vector<std::string> args(bool camera = false, const std::string& extra = "") {
    return {"--ini", ini(camera, extra), "--out", out_};
  }
  void edit(const std::string& file, const std::function<void(std::map<std::string, NpyArray>&)>& fn) {
    slam::fault::edit_npz(data_ + "/" + file, fn);
  }
  std::string root_, data_, out_;
};

// --- 1. Impossible encoder increments ---------------------------------------

class FaultEncoderSpike : public Fault, public ::testing::WithParamInterface<int> {};

// One sample of 2^30 ticks crashed the run (SIGABRT); 2^22 took 50 s and 6.4 GB.
TEST_P(FaultEncoderSpike, OneImpossibleSampleIsHeldAndWarned) {
  edit("Encoders20.npz", [](auto& a) {
    auto v = a.at("counts").as_int64();
    std::vector<std::int32_t> c(v.begin(), v.end());
    c[0 * kScans + 400] = 1 << GetParam();  // front-right wheel, sample 400
    a["counts"] = int32_array(c, {4, kScans});
  });
  const auto r = run_app(args());
  expect_warned_run(r,
                    "Encoders20.npz: 1 of " + std::to_string(kScans) +
                        " encoder intervals imply a wheel speed above [odometry] max_speed = 10 m/s",
                    out_);
  // The held interval keeps the path what it was: 12.2 m driven.
  const auto summary = text_of(out_ + "/summary.json");
  const auto p = summary.find("\"path_length_m\":");
  ASSERT_NE(p, std::string::npos);
  EXPECT_NEAR(std::stod(summary.substr(p + 16)), 12.2, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Ticks, FaultEncoderSpike, ::testing::Values(30, 22),
                         [](const auto& p) { return "TwoTo" + std::to_string(p.param); });

TEST_F(Fault, EncoderCountsImpossibleThroughoutAreAnError) {
  // meters_per_tick a thousand times too large: every interval is impossible.
  auto a = args();
  a.insert(a.end(), {"--set", "odometry.meters_per_tick=2.2"});
  expect_input_error(run_app(a), data_ + "/Encoders20.npz",
                     "the counts are corrupt or [odometry] meters_per_tick = 2.2 is wrong", out_);
}

// --- 2. Memory bombs ----------------------------------------------------------

// Sets the uncompressed size of entry `name` in both the local header and the
// central directory of a zip held in `zip`.
void declare_size(std::string& zip, const std::string& name, std::uint32_t size) {
  std::size_t patched = 0;
  for (std::size_t p = 0; (p = zip.find("PK", p)) != std::string::npos; p += 2) {
    const bool local = zip.compare(p, 4, "PK\x03\x04") == 0, central = zip.compare(p, 4, "PK\x01\x02") == 0;
    if (!local && !central) continue;
    const std::size_t name_len_at = p + (local ? 26 : 28), name_at = p + (local ? 30 : 46);
    const std::size_t len = static_cast<unsigned char>(zip[name_len_at]) | (static_cast<unsigned char>(zip[name_len_at + 1]) << 8);
    if (zip.compare(name_at, len, name) != 0) continue;
    std::memcpy(&zip[p + (local ? 22 : 24)], &size, 4);  // little-endian host
    ++patched;
  }
  ASSERT_EQ(patched, 2u) << "entry " << name << " not found in both headers";
}

// A 1 KiB .npz whose entry declared 3.75 GiB reached 4 GB of memory before failing.
TEST_F(Fault, NpzEntryDeclaringGigabytesIsRefused) {
  const std::string enc = data_ + "/Encoders20.npz";
  std::vector<std::int16_t> counts(4 * 20, 3);
  std::vector<double> t(20);
  for (int i = 0; i < 20; ++i) t[i] = 1600000000.0 + 0.025 * i;
  slam::io::write_npz(enc, {{"counts", NpyArray::from_int16(counts, {4, 20})}, {"time_stamps", NpyArray::from_double(t, {20})}},
                      true);
  std::string zip = slam::fault::read_bytes(enc);
  ASSERT_LT(zip.size(), 1024u);
  declare_size(zip, "counts.npy", 0xF0000000u);  // 3.75 GiB
  slam::fault::write_bytes(enc, zip);
  expect_input_error(run_app(args()), enc, "entry 'counts' declares 4026531840 bytes from", out_);
}

// A 2 MB corrupt rawlog reached 7.5 GB. Here the count of actions in one
// CActionCollection says 2^31 - 1 (MRPT resizes a deque to it before reading).
TEST_F(Fault, RawlogCountDeclaringGigabytesIsRefused) {
  const std::string log = root_ + "/run.rawlog";
  slam::fault::write_rawlog_of(data_, log);
  std::string bytes = slam::fault::read_bytes(log).substr(0, 2'000'000);
  const std::string tag = std::string(1, char(0x80 | 28)) + "mrpt::obs::CActionCollection";
  std::size_t at = 0;
  for (int k = 0; k < 10; ++k) at = bytes.find(tag, k == 0 ? 0 : at + 1);  // the 10th: object #18
  ASSERT_NE(at, std::string::npos);
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(&bytes[at + tag.size() + 1], &huge, 4);  // after the version byte
  slam::fault::write_bytes(log, bytes);
  const auto r = run_app({"--ini", std::string(SLAM_SOURCE_DIR) + "/config/rawlog.ini", "--set", "input.path=" + log,
                          "--out", out_});
  expect_input_error(r, log, "corrupt rawlog at object #18: it declares more data than", out_);
}

// The beam count of one scan says 2^31 - 1. MRPT allocates its aligned float
// vector first and, when that fails, writes through a null pointer: the
// trial decode in a child process turns the crash into an error.
TEST_F(Fault, RawlogBeamCountDeclaringGigabytesIsRefused) {
  const std::string log = root_ + "/run.rawlog";
  slam::fault::write_rawlog_of(data_, log);
  std::string bytes = slam::fault::read_bytes(log).substr(0, 2'000'000);
  const std::string tag = std::string(1, char(0x80 | 34)) + "mrpt::obs::CObservation2DRangeScan";
  const std::size_t at = bytes.find(tag);
  ASSERT_NE(at, std::string::npos);
  const std::string beams("\x39\x04\x00\x00", 4);  // 1081, the simulated Hokuyo's
  const std::size_t n_at = bytes.find(beams, at + tag.size());
  ASSERT_LT(n_at, at + tag.size() + 200);
  const std::uint32_t huge = 0x7fffffff;
  std::memcpy(&bytes[n_at], &huge, 4);
  slam::fault::write_bytes(log, bytes);
  const auto r = run_app({"--ini", std::string(SLAM_SOURCE_DIR) + "/config/rawlog.ini", "--set", "input.path=" + log,
                          "--out", out_});
  expect_input_error(r, log, "corrupt rawlog at object #1: ", out_);
}

// /dev/zero as a CARMEN log died with a bare std::bad_alloc.
TEST_F(Fault, DevZeroAsCarmenLogIsRefused) {
  const auto r = run_app({"--ini", std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini", "--set", "input.path=/dev/zero",
                          "--out", out_});
  expect_input_error(r, "/dev/zero", "line 1: longer than 4 MiB without a line break: not a CARMEN text log", out_);
}

// --- 3. A full disk -----------------------------------------------------------

std::string regex_escape(const std::string& s) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(s, special, R"(\$&)");
}

class FaultFullDisk : public Fault, public ::testing::WithParamInterface<int> {};

// On a tiny filesystem map.pgm was committed at 8 KiB, map.yaml and
// map.gridmap at 0 bytes. RLIMIT_FSIZE makes every write beyond the limit
// fail with EFBIG, as a full disk fails with ENOSPC, without root. The
// limits cut the first output (map.pgm, 15 KiB), later ones (the 77 KiB
// trajectories), or none.
TEST_P(FaultFullDisk, NoFileIsCommittedTruncated) {
  ChildRun run;
  run.file_size = static_cast<std::uint64_t>(GetParam()) << 10;
  const auto r = run_app(args(true), run);
  EXPECT_LT(r.peak_rss_mib, kPeakLimitMib);
  if (GetParam() >= 1024) {
    EXPECT_EQ(r.exit_code, 0) << slam::fault::describe(r) << "\n" << r.output;
  } else {
    EXPECT_EQ(r.exit_code, 1) << slam::fault::describe(r) << "\n" << r.output;
    // Named where it was going (not the staging folder it was written in).
    const std::regex named("slam_app: error: " + regex_escape(out_) + "/[a-z_]+\\.[a-z]+: cannot write output: File too large");
    EXPECT_TRUE(std::regex_search(r.output, named)) << r.output;
    EXPECT_TRUE(outputs_in(out_).empty()) << "the failed run left files in " << out_;
  }
  expect_outputs_complete(out_);
}

INSTANTIATE_TEST_SUITE_P(LimitKiB, FaultFullDisk, ::testing::Values(4, 12, 64, 1024),
                         [](const auto& p) { return std::to_string(p.param) + "KiB"; });

// --- 4. Signals ---------------------------------------------------------------

// Polls until `file` exists in the child's staging folder, then sends `sig` once.
std::function<bool(pid_t, double)> signal_when_staged(const std::string& out, const std::string& file, int sig) {
  return [=](pid_t pid, double) {
    if (!fs::exists(staging_of(out, pid) + "/" + file)) return true;
    ::kill(pid, sig);
    return false;
  };
}

// timeout, schedulers and docker stop send SIGTERM: nothing was written, and
// hidden temporaries stayed behind.
TEST_F(Fault, SigtermDuringSlamWritesThePartProcessed) {
  ChildRun run;
  run.poll = signal_when_staged(out_, "snapshots/snapshot_100.png", SIGTERM);
  const auto r = run_app(args(false, "snapshot_every = 100\n"), run);
  EXPECT_EQ(r.exit_code, 128 + SIGTERM) << slam::fault::describe(r) << "\n" << r.output;
  EXPECT_TRUE(has(r.output, "interrupted (SIGTERM): outputs cover the part processed")) << r.output;
  expect_outputs_complete(out_);
  const std::size_t rows = tum_rows(out_ + "/trajectory.tum");
  EXPECT_GT(rows, 100u);
  EXPECT_LT(rows, kScans);
  // Both trajectories cover the same part of the log.
  EXPECT_EQ(tum_rows(out_ + "/dead_reckoning.tum"), rows);
  EXPECT_TRUE(has(text_of(out_ + "/summary.json"), "\"interrupted\":true"));
}

class FaultStopWhileLoading : public Fault, public ::testing::WithParamInterface<int> {};

// Ctrl-C during loading exited 1 blaming the log. The log is a FIFO here, so
// the signal arrives while slam_app is certainly reading it.
TEST_P(FaultStopWhileLoading, WritesNothingAndBlamesNoInput) {
  const int sig = GetParam();
  const std::string fifo = root_ + "/log.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string log = root_ + "/run.clf";
  slam::fault::write_carmen_log(data_, log);
  const std::string text = slam::fault::read_bytes(log);
  ChildRun run;
  run.poll = [&](pid_t pid, double) {
    // Opening the write end succeeds once the reader (slam_app) has the FIFO open.
    const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd < 0) return true;
    ::fcntl(fd, F_SETFL, 0);
    ::kill(pid, sig);
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n <= 0) break;
      done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    return false;
  };
  const auto r = run_app({"--ini", std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini", "--set", "input.path=" + fifo,
                          "--set", "carmen.fov_deg=270", "--set", "robot.lidar_x=0.30", "--out", out_},
                         run);
  EXPECT_EQ(r.exit_code, 128 + sig) << slam::fault::describe(r) << "\n" << r.output;
  EXPECT_TRUE(has(r.output, std::string("slam_app: interrupted while loading the data (") +
                                (sig == SIGTERM ? "SIGTERM" : "SIGINT") + "): nothing written"))
      << r.output;
  EXPECT_FALSE(has(r.output, "error")) << r.output;
  EXPECT_TRUE(outputs_in(out_).empty());
}

INSTANTIATE_TEST_SUITE_P(Signal, FaultStopWhileLoading, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& p) { return p.param == SIGINT ? "Sigint" : "Sigterm"; });

// A pid that no process has (a child that has exited and been reaped).
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

// Killed (SIGKILL: no handler runs), a run leaves its staging folder and any
// temporary in it; the next run removes them, but not a live process's.
TEST_F(Fault, StaleTemporariesAreRemovedAtStart) {
  fs::create_directories(out_ + "/snapshots");
  const std::string dead = std::to_string(dead_pid()), live = std::to_string(::getpid());
  const std::vector<std::string> stale = {out_ + "/.trajectory.tmp" + dead + ".tum",
                                          out_ + "/snapshots/.snapshot_5.tmp" + dead + ".png",
                                          out_ + "/.staging." + dead + "/map.pgm"};
  const std::vector<std::string> owned = {out_ + "/.map.tmp" + live + ".pgm", out_ + "/.staging." + live + "/map.pgm"};
  for (const auto& f : stale) {
    fs::create_directories(fs::path(f).parent_path());
    slam::fault::write_bytes(f, "half");
  }
  for (const auto& f : owned) {
    fs::create_directories(fs::path(f).parent_path());
    slam::fault::write_bytes(f, "half");
  }
  const auto r = run_app(args());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "removed 3 temporary files or folders that a killed run left behind")) << r.output;
  for (const auto& f : stale) EXPECT_FALSE(fs::exists(f)) << f;
  for (const auto& f : owned) EXPECT_TRUE(fs::exists(f)) << "a live process's file was removed: " << f;
  fs::remove(owned[0]);
  fs::remove_all(fs::path(owned[1]).parent_path());
  expect_outputs_complete(out_);
}

std::size_t temporaries_in(const std::string& dir) {
  static const std::regex temp_name(R"(^\..+\.tmp[0-9]+(\.[^.]*)?$)");
  std::size_t n = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    n += std::regex_match(it->path().filename().string(), temp_name);
  return n;
}

// SIGKILL while a snapshot is between its write and its rename: the staging
// folder and the temporary in it stay (no handler can run), the previous
// outputs are untouched, and the next run removes the leftovers.
TEST_F(Fault, SigkillBetweenWriteAndRenameIsCleanedByTheNextRun) {
  ASSERT_EQ(run_app(args()).exit_code, 0);
  const std::string before = text_of(out_ + "/trajectory.tum");
  ChildRun run;
  pid_t killed_pid = 0;
  run.poll = [&](pid_t pid, double seconds) {
    killed_pid = pid;
    if (temporaries_in(out_) == 0 && seconds < 30) return true;
    ::kill(pid, SIGKILL);
    return false;
  };
  const auto killed = run_app(args(false, "snapshot_every = 1\n"), run);
  EXPECT_EQ(killed.term_signal, SIGKILL) << slam::fault::describe(killed) << "\n" << killed.output;
  EXPECT_TRUE(fs::is_directory(staging_of(out_, killed_pid)));
  EXPECT_EQ(text_of(out_ + "/trajectory.tum"), before) << "a killed run changed the previous outputs";
  const auto r = run_app(args());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "removed 1 temporary files or folders")) << r.output;
  expect_outputs_complete(out_);
}

// Checksums of every file in a folder, by name.
std::map<std::string, std::size_t> contents_of(const std::string& dir) {
  std::map<std::string, std::size_t> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = std::hash<std::string>{}(text_of(e.path().string()));
  return out;
}

// A failed run left a new trajectory.tum beside the old summary.json (which
// said 100 particles). Now it leaves the previous run's outputs as they were.
TEST_F(Fault, FailedRunLeavesThePreviousOutputsWhole) {
  ASSERT_EQ(run_app(args(true)).exit_code, 0);
  const auto before = contents_of(out_);
  ASSERT_GT(before.size(), 10u);
  ChildRun full_disk;
  full_disk.file_size = 32 << 10;  // the trajectories (77 KiB) cannot be written
  auto a = args(true);
  a.insert(a.end(), {"--set", "slam.particles=30"});
  const auto r = run_app(a, full_disk);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "cannot write output: File too large")) << r.output;
  EXPECT_EQ(contents_of(out_), before) << "the failed run changed the previous outputs";
  expect_outputs_complete(out_);
}

// A run replaces the previous outputs as a set: files the previous run wrote
// and this one did not (here the texture) go; the user's own files stay.
TEST_F(Fault, SuccessfulRunReplacesThePreviousSet) {
  ASSERT_EQ(run_app(args(true, "snapshot_every = 400\n")).exit_code, 0);
  ASSERT_TRUE(fs::exists(out_ + "/texture.png"));
  ASSERT_TRUE(fs::exists(out_ + "/snapshots/snapshot_400.png"));
  slam::fault::write_bytes(out_ + "/my_notes.txt", "mine\n");
  const auto r = run_app(args(false));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* gone : {"texture.png", "texture.yaml", "texture_path.png", "snapshots"})
    EXPECT_FALSE(fs::exists(out_ + "/" + gone)) << gone << " of the previous run is still there";
  EXPECT_TRUE(fs::exists(out_ + "/trajectory.tum"));
  EXPECT_EQ(text_of(out_ + "/my_notes.txt"), "mine\n");
  fs::remove(out_ + "/my_notes.txt");
  expect_outputs_complete(out_);
}

TEST_F(Fault, OutputFolderIsCheckedBeforeAnyWork) {
  slam::fault::write_bytes(root_ + "/a_file", "x");
  auto a = args();
  a.back() = root_ + "/a_file";
  auto r = run_app(a);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, root_ + "/a_file: the output folder exists and is not a folder")) << r.output;
  // Checked before the data are even looked at: a missing data folder is not what it reports.
  a.back() = root_ + "/a_file/out";
  a.insert(a.end(), {"--set", "input.path=" + root_ + "/no_data"});
  r = run_app(a);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, root_ + "/a_file/out: cannot create the output folder")) << r.output;
  EXPECT_FALSE(has(r.output, "no_data")) << r.output;
}

// --- 5. Degenerate data -------------------------------------------------------
// Each of these ran to exit 0 with "warnings: []".

void set_stamps(std::map<std::string, NpyArray>& a, const std::string& key, const std::function<double(double, std::size_t)>& f) {
  auto t = a.at(key).as_double();
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = f(t[i], i);
  a[key] = NpyArray::from_double(t, {t.size()});
}

TEST_F(Fault, AllLidarStampsEqualIsAnError) {
  edit("Hokuyo20.npz", [](auto& a) { set_stamps(a, "time_stamps", [](double, std::size_t) { return 1600000005.0; }); });
  expect_input_error(run_app(args()), data_ + "/Hokuyo20.npz",
                     "all " + std::to_string(kScans) + " scan stamps are equal (1600000005.000 s)", out_);
}

TEST_F(Fault, LidarStampsThousandTimesTooLargeAreAnError) {
  edit("Hokuyo20.npz", [](auto& a) { set_stamps(a, "time_stamps", [](double t, std::size_t) { return t * 1000; }); });
  const auto r = run_app(args());
  expect_input_error(r, data_ + "/Hokuyo20.npz", "key 'time_stamps': time stamp 1600000000", out_);
  EXPECT_TRUE(has(r.output, "is out of range (not seconds since 1970?)")) << r.output;
}

TEST_F(Fault, LidarStampsNotOverlappingTheEncodersAreAnError) {
  edit("Hokuyo20.npz", [](auto& a) { set_stamps(a, "time_stamps", [](double t, std::size_t) { return t + 86400; }); });
  expect_input_error(run_app(args()), data_ + "/Hokuyo20.npz",
                     "none of the " + std::to_string(kScans) + " scan stamps", out_);
}

TEST_F(Fault, AllEncoderStampsEqualIsAnError) {
  edit("Encoders20.npz", [](auto& a) { set_stamps(a, "time_stamps", [](double, std::size_t) { return 1600000005.0; }); });
  expect_input_error(run_app(args()), data_ + "/Encoders20.npz",
                     "all " + std::to_string(kScans) + " encoder stamps are equal", out_);
}

TEST_F(Fault, AllRangesNanIsAnError) {
  edit("Hokuyo20.npz", [](auto& a) {
    const auto& r = a.at("ranges");
    a["ranges"] = NpyArray::from_float(std::vector<float>(r.size(), std::numeric_limits<float>::quiet_NaN()), r.shape);
  });
  expect_input_error(run_app(args()), data_ + "/Hokuyo20.npz",
                     "no valid beam in any of the " + std::to_string(kScans) + " scans", out_);
}

TEST_F(Fault, ImuShiftedAwayIsWarnedWithCoverage) {
  edit("Imu20.npz", [](auto& a) { set_stamps(a, "time_stamps", [](double t, std::size_t) { return t + 1000; }); });
  const auto r = run_app(args());
  expect_warned_run(r, "Imu20.npz: the IMU stamps", out_);
  EXPECT_TRUE(has(r.output, "cover 0 % of the encoders'")) << r.output;
  EXPECT_TRUE(has(text_of(out_ + "/summary.json"), "\"imu_fallback_steps\":" + std::to_string(kScans)));
}

TEST_F(Fault, AllFlaserStampsEqualPlaceScansByTheirPose) {
  const std::string log = root_ + "/equal.clf";
  slam::fault::write_carmen_log(data_, log, true);
  const auto r = run_app({"--ini", std::string(SLAM_SOURCE_DIR) + "/config/carmen.ini", "--set", "input.path=" + log,
                          "--set", "carmen.fov_deg=270", "--set", "robot.lidar_x=0.30", "--set", "slam.particles=20",
                          "--set", "refine.enabled=false", "--out", out_});
  expect_warned_run(r, "equal.clf: all " + std::to_string(kScans) + " scan stamps are equal", out_);
  EXPECT_TRUE(has(r.output, "used the pose stored with each scan instead")) << r.output;
  EXPECT_EQ(tum_rows(out_ + "/trajectory.tum"), kScans);
  const auto summary = text_of(out_ + "/summary.json");
  const auto p = summary.find("\"path_length_m\":");
  ASSERT_NE(p, std::string::npos);
  EXPECT_NEAR(std::stod(summary.substr(p + 16)), 12.2, 0.5);  // the scans were placed along the path
}

// --- 7. Messages --------------------------------------------------------------

// A numpy string array (dtype '<U5') beside the arrays we read.
void add_string_entry(const std::string& npz, const std::string& key) {
  std::string header = "{'descr': '<U5', 'fortran_order': False, 'shape': (1,), }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::string npy = std::string("\x93NUMPY\x01\x00", 8) + char(header.size() & 0xff) + char(header.size() >> 8) + header;
  for (char c : std::string("hello")) npy += std::string{c, 0, 0, 0};  // UTF-32LE
  int err = 0;
  zip_t* z = zip_open(npz.c_str(), 0, &err);
  ASSERT_NE(z, nullptr);
  auto* copy = static_cast<char*>(std::malloc(npy.size()));
  std::memcpy(copy, npy.data(), npy.size());
  zip_source_t* src = zip_source_buffer(z, copy, npy.size(), 1);
  ASSERT_GE(zip_file_add(z, (key + ".npy").c_str(), src, ZIP_FL_OVERWRITE), 0);
  ASSERT_EQ(zip_close(z), 0);
}

TEST_F(Fault, UnusedStringKeyInNpzIsIgnored) {
  add_string_entry(data_ + "/Encoders20.npz", "robot_name");
  const auto r = run_app(args());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  expect_outputs_complete(out_);
}

TEST_F(Fault, StringArrayWhereNumbersAreNeededNamesTheKey) {
  edit("Encoders20.npz", [](auto& a) { a.erase("time_stamps"); });
  add_string_entry(data_ + "/Encoders20.npz", "time_stamps");
  expect_input_error(run_app(args()), data_ + "/Encoders20.npz: key 'time_stamps'", "unsupported dtype '<U5'", out_);
}

// "--ini DIR" said "required key is missing"; --set errors were blamed on
// the ini file; "--set slam.particles=" silently kept the default.
TEST_F(Fault, CommandLineMistakesAreNamedAsSuch) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::string ini_file = ini(false, "[odometry]\nmeters_per_tick = 0.0022\n");
  const std::vector<Case> cases = {
      {{"--ini", data_}, data_ + ": is a directory, not an ini file"},
      {{"--ini", ini_file, "--set", "odometry.meters_per_tick=fast"},
       "--set odometry.meters_per_tick: expected a number, got 'fast'"},
      {{"--ini", ini_file, "--set", "slam.particles="},
       "--set slam.particles=: empty value (leave the --set out to keep the default 100)"},
      {{"--ini", ini_file, "--set", "slam.partikles=10"}, "--set slam.partikles: unknown key"},
  };
  for (const auto& c : cases) {
    auto a = c.args;
    a.insert(a.end(), {"--out", out_});
    const auto r = run_app(a);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_TRUE(has(r.output, "slam_app: error: " + c.message)) << "expected '" << c.message << "' in:\n" << r.output;
    EXPECT_FALSE(has(r.output, "run.ini")) << "blamed on the ini file:\n" << r.output;
    EXPECT_TRUE(outputs_in(out_).empty());
  }
  // A bad value in the ini file is still the ini file's.
  slam::fault::write_bytes(ini_file, text_of(ini_file) + "[input]\nmax_seconds = soon\n");
  const auto r = run_app({"--ini", ini_file, "--out", out_});
  EXPECT_TRUE(has(r.output, ini_file + ": [input] max_seconds: expected a number, got 'soon'")) << r.output;
}

// slam.particles=1000000000 or slam.resolution=1e-5 gave a bare std::bad_alloc.
TEST_F(Fault, OptionsNoMachineCanRunAreRefusedWithTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"slam.particles=1000000000", "[slam] particles = 1000000000: the filter needs at least "},
      {"slam.resolution=1e-5", "[slam] resolution = 1e-05 m: maps of the 7 x 5 m the scans cover need at least "},
  };
  for (const auto& [set, message] : cases) {
    auto a = args();
    a.insert(a.end(), {"--set", set});
    const auto r = run_app(a);
    EXPECT_EQ(r.exit_code, 1) << slam::fault::describe(r) << "\n" << r.output;
    EXPECT_TRUE(has(r.output, "slam_app: error: " + message)) << "expected '" << message << "' in:\n" << r.output;
    EXPECT_LT(r.peak_rss_mib, kPeakLimitMib);
    EXPECT_TRUE(outputs_in(out_).empty());
  }
}

// gave std::bad_alloc
TEST_F(Fault, DirectoryNamedLikeAnImageIsAnError) {
  const std::string png = data_ + "/dataRGBD/RGB20/rgb20_3.png";
  fs::remove(png);
  fs::create_directory(png);
  expect_input_error(run_app(args(true)), png, "is a directory, not the RGB image listed in", out_);
}

}  // namespace
