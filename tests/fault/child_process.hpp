#pragma once
#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace slam::fault {

/// A program run as a child process under resource limits, as a user's
/// shell, a scheduler or a full disk would run it.
struct ChildRun {
  std::vector<std::string> argv;  ///< argv[0] is the executable's path
  /// RLIMIT_AS: a safety net for the machine (the suite asserts the measured
  /// peak RSS separately); 0 = unlimited.
  std::uint64_t address_space = std::uint64_t{3} << 30;
  /// RLIMIT_FSIZE: the largest file the child may write (a full disk, without
  /// root); 0 = unlimited. SIGXFSZ is ignored, so writes fail with EFBIG.
  std::uint64_t file_size = 0;
  double timeout_s = 300;  ///< then SIGKILL, and timed_out is set
  /// Called about every 10 ms while the child runs, with its pid and the
  /// seconds since the start (to send it signals); returns false to stop polling.
  std::function<bool(pid_t, double)> poll;
};

struct ChildResult {
  int exit_code = -1;    ///< -1 when a signal ended it
  int term_signal = 0;   ///< the signal that ended it, 0 if it exited
  bool timed_out = false;
  std::string output;    ///< stdout and stderr, interleaved
  double peak_rss_mib = 0;  ///< ru_maxrss of the child
  double seconds = 0;
};

ChildResult run_child(const ChildRun& run);

/// "exit 1" / "signal 6 (Aborted)" for messages.
std::string describe(const ChildResult& r);

}  // namespace slam::fault
