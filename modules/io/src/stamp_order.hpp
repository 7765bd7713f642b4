#pragma once
#include <algorithm>
#include <cstddef>

namespace slam::io::detail {

/// Counts the steps back in time of a stream of stamps, in file order, and the largest.
struct StampOrder {
  bool any = false;
  double last = 0;
  std::size_t back = 0;
  double max_back = 0;
  void add(double t) {
    if (any && t < last) {
      ++back;
      max_back = std::max(max_back, last - t);
    }
    any = true;
    last = t;
  }
};

}  // namespace slam::io::detail
