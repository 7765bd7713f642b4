#pragma once
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>

namespace slam::parallel {

/// The worker threads of a run: one TBB task arena, sized once (from the
/// ini). Everything called inside run() - for_each and ordered below, at any
/// depth - shares these threads. Without an arena they use every core.
class Arena {
 public:
  /// threads <= 0: every core.
  explicit Arena(int threads = 0);
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  int threads() const;
  /// Runs fn inside the arena. Its exception, or the first one thrown by any
  /// worker below it, reaches the caller unchanged.
  void run(const std::function<void()>& fn);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The thread count of the arena the caller runs in.
int current_threads();

/// fn(i) for every i in [0, n) on the current arena's threads. The items must
/// be independent: then the result does not depend on the thread count. The
/// first exception cancels the items not yet started and is rethrown here.
void for_each(std::size_t n, const std::function<void(std::size_t)>& fn);

/// What an item of `ordered` hands to the in-order stage.
using Merge = std::function<void()>;

/// work(i) for every i in [0, n) in parallel; each returns the step that
/// merges its result, and those steps run one at a time, in index order
/// (tbb::parallel_pipeline). At most `in_flight` items are under way, which
/// bounds memory. A set `stop` ends the run early; what was merged stays.
/// Exceptions as for for_each.
void ordered(std::size_t n, std::size_t in_flight, const std::function<Merge(std::size_t)>& work,
             const std::atomic<bool>* stop = nullptr);

}  // namespace slam::parallel
