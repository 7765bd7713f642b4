#pragma once
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace slam::pose_graph {

/// Runs fn(i) for i in [0, n) on up to `threads` threads (static interleaving).
template <class F>
void parallel_for(std::size_t n, int threads, F fn) {
  const std::size_t t = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, threads)));
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < t; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i = w; i < n; i += t) fn(i);
    });
  for (auto& th : pool) th.join();
}

}  // namespace slam::pose_graph
