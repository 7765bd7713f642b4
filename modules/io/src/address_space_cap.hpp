#pragma once
#include <sys/resource.h>

#include <cstddef>

namespace slam::io {

/// While alive, caps the process's address space at its current size plus
/// `budget` bytes (never raising a limit already set), so that a decoder
/// which sizes its allocations from corrupt data (MRPT's deserialisers read
/// a count, then resize to it) gets std::bad_alloc instead of exhausting the
/// machine. The cap is process-wide: hold it only where one thread does the
/// allocating (loading, before any worker starts). A no-op under
/// AddressSanitizer, which reserves terabytes of address space up front.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(std::size_t budget);
  ~AddressSpaceCap();
  AddressSpaceCap(const AddressSpaceCap&) = delete;
  AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;

  /// The cap in bytes above the size at construction (0 when inactive).
  std::size_t budget() const { return active_ ? budget_ : 0; }

 private:
  rlimit saved_{};
  std::size_t budget_ = 0;
  bool active_ = false;
};

}  // namespace slam::io
