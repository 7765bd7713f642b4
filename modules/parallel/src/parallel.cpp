#include "slam/parallel/parallel.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>

namespace slam::parallel {

struct Arena::Impl {
  explicit Impl(int threads) : arena(threads > 0 ? threads : tbb::task_arena::automatic) {}
  tbb::task_arena arena;
};

Arena::Arena(int threads) : impl_(std::make_unique<Impl>(threads)) { impl_->arena.initialize(); }
Arena::~Arena() = default;

int Arena::threads() const { return impl_->arena.max_concurrency(); }

void Arena::run(const std::function<void()>& fn) { impl_->arena.execute(fn); }

int current_threads() { return tbb::this_task_arena::max_concurrency(); }

void for_each(std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (n == 0) return;
  if (n == 1 || current_threads() <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { fn(i); });
}

void ordered(std::size_t n, std::size_t in_flight, const std::function<Merge(std::size_t)>& work,
             const std::atomic<bool>* stop) {
  std::size_t next = 0;
  auto source = [&](tbb::flow_control& fc) -> std::size_t {
    if (next >= n || (stop && stop->load())) {
      fc.stop();
      return 0;
    }
    return next++;
  };
  tbb::parallel_pipeline(
      std::max<std::size_t>(1, in_flight),
      tbb::make_filter<void, std::size_t>(tbb::filter_mode::serial_in_order, source) &
          tbb::make_filter<std::size_t, Merge>(tbb::filter_mode::parallel, [&](std::size_t i) { return work(i); }) &
          tbb::make_filter<Merge, void>(tbb::filter_mode::serial_in_order, [](const Merge& merge) { merge(); }));
}

}  // namespace slam::parallel
