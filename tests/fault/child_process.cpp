#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>

namespace slam::fault {

ChildResult run_child(const ChildRun& run) {
  ChildResult r;
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    r.output = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  std::vector<char*> argv;
  for (const auto& a : run.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::dup2(pipe_fds[1], STDOUT_FILENO);
    ::dup2(pipe_fds[1], STDERR_FILENO);
    if (run.address_space) {
      const rlimit as{run.address_space, run.address_space};
      ::setrlimit(RLIMIT_AS, &as);
    }
    if (run.file_size) {
      const rlimit fs{run.file_size, run.file_size};
      ::setrlimit(RLIMIT_FSIZE, &fs);
      ::signal(SIGXFSZ, SIG_IGN);  // kept across exec: writes fail with EFBIG instead
    }
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  if (pid < 0) {
    ::close(pipe_fds[0]);
    r.output = std::string("fork: ") + std::strerror(errno);
    return r;
  }
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  bool polling = static_cast<bool>(run.poll), open = true;
  int status = 0;
  rusage usage{};
  for (;;) {
    if (open) {
      pollfd p{pipe_fds[0], POLLIN, 0};
      if (::poll(&p, 1, 10) > 0) {
        char buf[4096];
        const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
        if (n > 0) r.output.append(buf, static_cast<std::size_t>(n));
        else if (n == 0 || errno != EINTR) open = false;
      }
    } else {
      ::usleep(10000);
    }
    const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (polling) polling = run.poll(pid, elapsed());
    if (!r.timed_out && elapsed() > run.timeout_s) {
      r.timed_out = true;
      ::kill(pid, SIGKILL);
    }
  }
  // Whatever the child wrote last.
  for (char buf[4096]; open;) {
    const ssize_t n = ::read(pipe_fds[0], buf, sizeof buf);
    if (n <= 0) break;
    r.output.append(buf, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  r.seconds = elapsed();
  r.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.term_signal = WTERMSIG(status);
  return r;
}

std::string describe(const ChildResult& r) {
  if (r.timed_out) return "timed out after " + std::to_string(r.seconds) + " s";
  if (r.term_signal) return "signal " + std::to_string(r.term_signal) + " (" + ::strsignal(r.term_signal) + ")";
  return "exit " + std::to_string(r.exit_code);
}

}  // namespace slam::fault
