#include "slam/parallel/parallel.hpp"

#include <gtest/gtest.h>

#include <mutex>
#include <new>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace slam::parallel {
namespace {

TEST(Arena, SizesTheThreadsOfEverythingInside) {
  Arena one(1), three(3);
  EXPECT_EQ(one.threads(), 1);
  EXPECT_EQ(three.threads(), 3);
  int inside = 0;
  three.run([&] { inside = current_threads(); });
  EXPECT_EQ(inside, 3);
  std::set<std::thread::id> ids;
  std::mutex m;
  one.run([&] {
    for_each(64, [&](std::size_t) {
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    });
  });
  EXPECT_EQ(ids.size(), 1u) << "a one-thread arena runs every item on one thread";
}

TEST(ForEach, VisitsEveryIndexOnce) {
  std::vector<int> hits(1000, 0);
  Arena(4).run([&] { for_each(hits.size(), [&](std::size_t i) { ++hits[i]; }); });
  for (int h : hits) ASSERT_EQ(h, 1);
}

TEST(ForEach, AWorkersExceptionReachesTheCaller) {
  Arena arena(3);
  try {
    arena.run([] {
      for_each(100, [](std::size_t i) {
        if (i == 57) throw std::invalid_argument("bad item 57");
      });
    });
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "bad item 57");
  }
  // Out of memory in a particle's update is a std::bad_alloc the app turns
  // into its message; it must arrive as itself, not end in std::terminate.
  EXPECT_THROW(arena.run([] { for_each(100, [](std::size_t i) { if (i == 3) throw std::bad_alloc(); }); }),
               std::bad_alloc);
}

TEST(Ordered, MergesInIndexOrderWhateverTheThreads) {
  for (int threads : {1, 2, 4}) {
    std::vector<std::size_t> merged;
    Arena(threads).run([&] {
      ordered(200, 8, [&](std::size_t i) -> Merge {
        const std::size_t square = i * i;  // the parallel part
        return [&merged, square] { merged.push_back(square); };
      });
    });
    ASSERT_EQ(merged.size(), 200u);
    for (std::size_t i = 0; i < merged.size(); ++i) ASSERT_EQ(merged[i], i * i) << threads << " threads";
  }
}

TEST(Ordered, StopsEarlyAndPropagatesErrors) {
  std::atomic<bool> stop{false};
  std::size_t merged = 0;
  Arena(2).run([&] {
    ordered(1000, 4, [&](std::size_t) -> Merge {
      return [&] {
        if (++merged == 10) stop = true;
      };
    }, &stop);
  });
  EXPECT_GE(merged, 10u);
  EXPECT_LT(merged, 1000u);
  EXPECT_THROW(Arena(2).run([] {
    ordered(50, 4, [](std::size_t i) -> Merge {
      if (i == 20) throw std::runtime_error("frame 20 is unreadable");
      return [] {};
    });
  }), std::runtime_error);
}

}  // namespace
}  // namespace slam::parallel
