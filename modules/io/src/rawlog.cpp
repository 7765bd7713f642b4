#include "slam/io/rawlog.hpp"

#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/io/CMemoryStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/serialization/CArchive.h>

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <csignal>
#include <cstring>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "address_space_cap.hpp"
#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io {
namespace {

using mrpt::obs::CActionCollection;
using mrpt::obs::CActionRobotMovement2D;
using mrpt::obs::CObservation;
using mrpt::obs::CObservation2DRangeScan;
using mrpt::obs::CObservationIMU;
using mrpt::obs::CObservationOdometry;
using mrpt::obs::CSensoryFrame;
using mrpt::poses::CPose2D;

// MRPT exceptions carry a banner, location and backtrace: keep the message.
std::string mrpt_message(const std::exception& e) {
  std::string what = e.what();
  const auto m = what.find("Message:");
  if (m != std::string::npos) what = what.substr(m + 8);
  const auto first = what.find_first_not_of(" \t\n");
  what = first == std::string::npos ? "" : what.substr(first);
  what = what.substr(0, what.find('\n'));
  if (what.size() > 200) what = what.substr(0, 200) + "...";
  for (char& c : what)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return what;
}

// MRPT's gzip stream reads a truncated file as a clean end, so check that the
// gzip container (if it is one) is complete: zlib reports a cut or a bad CRC.
// Returns the size of the content (decompressed, for gzip).
std::uint64_t check_gzip_complete(const std::string& path) {
  std::error_code ec;
  const std::uint64_t file_size = std::filesystem::file_size(path, ec);
  {
    std::ifstream f(path, std::ios::binary);
    unsigned char magic[2] = {0, 0};
    f.read(reinterpret_cast<char*>(magic), 2);
    if (!f || magic[0] != 0x1f || magic[1] != 0x8b) return ec ? 0 : file_size;
  }
  struct Closer {
    void operator()(gzFile_s* g) const { gzclose(g); }
  };
  std::unique_ptr<gzFile_s, Closer> g(gzopen(path.c_str(), "rb"));
  if (!g) fail(path, "cannot open the rawlog");
  std::vector<char> buf(1 << 20);
  std::uint64_t total = 0;
  for (;;) {
    const int got = gzread(g.get(), buf.data(), static_cast<unsigned>(buf.size()));
    int err = Z_OK;
    const char* msg = gzerror(g.get(), &err);
    if (got < 0 || err != Z_OK) fail(path, std::string("truncated or corrupt gzip data (zlib: ") + msg + ")");
    if (got == 0) return total;
    total += static_cast<std::uint64_t>(got);
  }
}

// Loaded MRPT observations take about 6x their serialised size (Intel: 19 MB
// of rawlog, 110 MB in memory); this leaves room for that and more.
std::size_t decoding_budget(std::uint64_t content_bytes) {
  return (std::size_t{512} << 20) + 16 * static_cast<std::size_t>(content_bytes);
}

class Reader {
 public:
  Reader(std::string path, const RawlogOptions& o)
      : path_(std::move(path)), file_(std::filesystem::path(path_).filename().string()), o_(o) {
    log_.source = path_;
  }

  void object(const mrpt::serialization::CSerializable::Ptr& obj) {
    if (auto acts = std::dynamic_pointer_cast<CActionCollection>(obj)) {
      action(*acts);
    } else if (auto sf = std::dynamic_pointer_cast<CSensoryFrame>(obj)) {
      frame(*sf);
    } else if (auto o = std::dynamic_pointer_cast<CObservation>(obj)) {
      observation(o, nullptr);
    } else {
      ++skipped_[obj ? obj->GetRuntimeClass()->className : "nullptr"];
    }
  }

  SensorLog finish() {
    if (log_.scans.empty()) fail(path_, "no 2-D laser scans (CObservation2DRangeScan) in the rawlog");
    // A pure observation-only log leaves scan_odometry empty; a pure
    // action-observation one has one pose per scan.
    if (standalone_scans_ && !log_.scan_odometry.empty()) {
      log_.scan_odometry.clear();
      warn(std::to_string(standalone_scans_) +
           " scans outside sensory frames (mixed rawlog forms): no odometry per scan kept");
    }
    std::size_t back = 0;
    double max_back = 0;
    for (std::size_t i = 1; i < log_.scans.size(); ++i) {
      const double d = to_seconds(log_.scans[i - 1]->timestamp) - to_seconds(log_.scans[i]->timestamp);
      if (d > 0) {
        ++back;
        max_back = std::max(max_back, d);
      }
    }
    if (back) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", max_back);
      warn("scan time stamps run backwards " + std::to_string(back) + " times (max " + buf + " s); kept file order");
    }
    if (!skipped_.empty()) {
      std::string list;
      std::size_t total = 0;
      for (const auto& [type, count] : skipped_) {
        total += count;
        list += (list.empty() ? "" : ", ") + type + " x" + std::to_string(count);
      }
      warn("skipped " + std::to_string(total) + " objects of unused types (" + list + ")");
    }
    return std::move(log_);
  }

 private:
  void warn(const std::string& w) { log_.warnings.push_back(file_ + ": " + w); }

  void action(CActionCollection& acts) {
    bool moved = false;
    for (std::size_t i = 0; i < acts.size(); ++i) {
      const auto a = acts.get(i);
      auto move = std::dynamic_pointer_cast<CActionRobotMovement2D>(a);
      if (!move) {
        ++skipped_[a ? a->GetRuntimeClass()->className : "nullptr"];
        continue;
      }
      if (moved) continue;  // several estimates of one motion: use the first
      moved = true;
      CPose2D increment;
      if (move->estimationMethod == CActionRobotMovement2D::emOdometry)
        increment = move->rawOdometryIncrementReading;
      else if (move->poseChange)
        move->poseChange->getMean(increment);
      pose_ = pose_ + increment;
    }
  }

  void frame(const CSensoryFrame& sf) {
    // An odometry observation in the frame states the absolute pose exactly.
    const CPose2D* exact = nullptr;
    for (const auto& o : sf) {
      if (auto odo = std::dynamic_pointer_cast<CObservationOdometry>(o)) exact = &odo->odometry;
    }
    if (exact) pose_ = *exact;
    for (const auto& o : sf) observation(o, &pose_);
  }

  void observation(const CObservation::Ptr& o, const CPose2D* pose) {
    if (auto scan = std::dynamic_pointer_cast<CObservation2DRangeScan>(o)) {
      if (!o_.scan_label.empty() && scan->sensorLabel != o_.scan_label) {
        ++skipped_["CObservation2DRangeScan '" + scan->sensorLabel + "'"];
        return;
      }
      log_.scans.push_back(scan);
      if (pose) log_.scan_odometry.push_back(*pose);
      else ++standalone_scans_;
    } else if (auto odo = std::dynamic_pointer_cast<CObservationOdometry>(o)) {
      log_.odometry.push_back(odo);
    } else if (auto imu = std::dynamic_pointer_cast<CObservationIMU>(o)) {
      log_.imu.push_back(imu);
    } else {
      ++skipped_[o ? o->GetRuntimeClass()->className : "nullptr"];
    }
  }

  std::string path_, file_;
  const RawlogOptions& o_;
  SensorLog log_;
  CPose2D pose_;
  std::size_t standalone_scans_ = 0;
  std::map<std::string, std::size_t> skipped_;
};

}  // namespace

namespace {

// Where a decode got to, in memory shared with a trial decode's child process.
struct Progress {
  std::uint64_t object = 0;
  char error[1024] = {};
};

// Reads every object of the rawlog into `reader`, under an address-space
// cap of `budget` bytes; `progress` (optional) follows the object index.
// Throws InputError.
void read_objects(const std::string& path, std::size_t budget, Reader& reader, Progress* progress) {
  mrpt::io::CFileGZInputStream in;
  if (!in.open(path)) fail(path, "cannot open the rawlog");
  auto archive = mrpt::serialization::archiveFrom(in);
  // MRPT's deserialisers resize containers to counts read from the file, so
  // one corrupt byte can ask for gigabytes: cap what decoding may allocate.
  const AddressSpaceCap cap(budget);
  const std::string too_much =
      ": it declares more data than " +
      (cap.budget() ? "the " + std::to_string(cap.budget() >> 20) + " MiB allowed for decoding" : std::string("memory holds"));
  // One object at a time, so large files stream.
  for (std::size_t index = 0;; ++index) {
    if (progress) progress->object = index;
    mrpt::serialization::CSerializable::Ptr obj;
    // MRPT signals the end by CExceptionEOF: a clean end if no byte of the
    // next object was read, else the file stops inside an object.
    const auto start = in.getPosition();
    try {
      obj = archive.ReadObject();
    } catch (const mrpt::serialization::CExceptionEOF&) {
      if (in.getPosition() == start && in.checkEOF()) break;
      fail(path, "truncated rawlog: object #" + std::to_string(index) + " ends early");
    } catch (const std::bad_alloc&) {
      fail(path, "corrupt rawlog at object #" + std::to_string(index) + too_much);
    } catch (const std::exception& e) {
      if (std::string(e.what()).find("bad_alloc") != std::string::npos)
        fail(path, "corrupt rawlog at object #" + std::to_string(index) + too_much);
      fail(path, "corrupt or truncated rawlog at object #" + std::to_string(index) + " (" + mrpt_message(e) + ")");
    }
    reader.object(obj);
  }
}

// Decodes the file once in a child process first. MRPT's deserialisers trust
// the counts in the file, and where an allocation sized from a corrupt count
// fails, some of them (aligned float vectors) dereference the null pointer
// instead of throwing. A crash in the child, or its error, becomes an
// InputError naming the object; only a file that decoded cleanly is decoded
// again, in this process. Returns false when the check could not run (no
// fork()).
bool trial_decode(const std::string& path, std::size_t budget, const RawlogOptions& options) {
  void* shared = ::mmap(nullptr, sizeof(Progress), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) return false;
  auto* progress = new (shared) Progress();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child: a crash is an answer here, so let it end the child quietly.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    int code = 0;
    try {
      Reader reader(path, options);
      read_objects(path, budget, reader, progress);
    } catch (const std::exception& e) {
      std::strncpy(progress->error, e.what(), sizeof progress->error - 1);
      code = 1;
    }
    ::_exit(code);
  }
  int status = 0;
  const bool waited = pid > 0 && ::waitpid(pid, &status, 0) == pid;
  const Progress result = *progress;
  ::munmap(shared, sizeof(Progress));
  if (!waited) return false;
  if (WIFSIGNALED(status))
    fail(path, "corrupt rawlog at object #" + std::to_string(result.object) + ": decoding it crashed MRPT (" +
                   ::strsignal(WTERMSIG(status)) + ")");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    throw InputError(result.error[0] ? result.error : path + ": the rawlog could not be decoded");
  return true;
}

}  // namespace

SensorLog load_rawlog(const std::string& path, const RawlogOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory, not a rawlog");
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "is not a regular file, not a rawlog");
  const std::uint64_t content_bytes = check_gzip_complete(path);
  const std::size_t budget = decoding_budget(content_bytes);
  // Once the child has decoded the file within `budget`, this process gets
  // twice that: its heap is laid out differently, and an allocation the
  // child just managed must not fail here, where MRPT would dereference the
  // null pointer (fuzz_rawlog saw that once, at the edge of the cap).
  const bool proved = trial_decode(path, budget, options);
  Reader reader(path, options);
  read_objects(path, proved ? 2 * budget : budget, reader, nullptr);
  return reader.finish();
}

void write_rawlog(const SensorLog& log, const std::string& path, const std::vector<CPose2D>& odometry_at_scans,
                  const RawlogWriteOptions& options) {
  if (odometry_at_scans.size() != log.scans.size())
    throw std::invalid_argument("write_rawlog: " + std::to_string(odometry_at_scans.size()) +
                                " odometry poses for " + std::to_string(log.scans.size()) + " scans");
  // Serialised in memory, then written by write_file, which checks every
  // write and the close (MRPT's file streams do not check the close).
  mrpt::io::CMemoryStream buffer;
  try {
    auto archive = mrpt::serialization::archiveFrom(buffer);
    for (std::size_t i = 0; i < log.scans.size(); ++i) {
      const auto& scan = log.scans[i];
      const CPose2D increment = i == 0 ? CPose2D() : odometry_at_scans[i] - odometry_at_scans[i - 1];
      CActionRobotMovement2D move;
      move.computeFromOdometry(increment, options.motion_model);
      move.timestamp = scan->timestamp;
      CActionCollection acts;
      acts.insert(move);
      CSensoryFrame sf;
      sf.insert(scan);
      if (options.odometry_observations) {
        auto odo = CObservationOdometry::Create();
        odo->sensorLabel = "ODOMETRY";
        odo->timestamp = scan->timestamp;
        odo->odometry = odometry_at_scans[i];
        sf.insert(odo);
      }
      archive << acts << sf;
    }
  } catch (const std::exception& e) {
    fail(path, "cannot serialise the rawlog (" + mrpt_message(e) + ")");
  }
  const std::string_view bytes(static_cast<const char*>(buffer.getRawBufferData()),
                               static_cast<std::size_t>(buffer.getTotalBytesCount()));
  if (options.gzip_level > 0) write_gzip_file(path, bytes, options.gzip_level);
  else write_file(path, bytes);
}

}  // namespace slam::io
