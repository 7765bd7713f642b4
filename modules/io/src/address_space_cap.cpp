#include "address_space_cap.hpp"

#include <unistd.h>

#include <cstdio>

#if defined(__SANITIZE_ADDRESS__)
#define SLAM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLAM_ASAN 1
#endif
#endif

namespace slam::io {
namespace {

// Current virtual size of the process, bytes (0 if unknown).
std::size_t address_space_in_use() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long pages = 0;
  const bool ok = std::fscanf(f, "%lu", &pages) == 1;
  std::fclose(f);
  return ok ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

}  // namespace

AddressSpaceCap::AddressSpaceCap(std::size_t budget) : budget_(budget) {
#ifndef SLAM_ASAN
  const std::size_t used = address_space_in_use();
  if (used == 0 || ::getrlimit(RLIMIT_AS, &saved_) != 0) return;
  const rlim_t cap = static_cast<rlim_t>(used + budget);
  if (saved_.rlim_cur != RLIM_INFINITY && saved_.rlim_cur <= cap) return;  // a tighter limit is already set
  rlimit lowered = saved_;
  lowered.rlim_cur = cap;
  active_ = ::setrlimit(RLIMIT_AS, &lowered) == 0;
#endif
}

AddressSpaceCap::~AddressSpaceCap() {
  if (active_) ::setrlimit(RLIMIT_AS, &saved_);
}

}  // namespace slam::io
