// libFuzzer target: slam::io::parse_npy on raw bytes. Only InputError may
// escape the parser; a parsed array must survive serialize -> parse.
#include <cstdint>
#include <cstdlib>

#include "slam/io/error.hpp"
#include "slam/io/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using slam::io::NpyArray;
  NpyArray a;
  try {
    a = slam::io::parse_npy(data, size, "fuzz.npy");
  } catch (const slam::io::InputError&) {
    return 0;
  }
  if (a.bytes.size() != a.size() * slam::io::dtype_size(a.dtype)) std::abort();
  const auto values = a.as_double();
  if (values.size() != a.size()) std::abort();
  if (a.is_integer() && a.as_int64().size() != a.size()) std::abort();
  const auto again = slam::io::serialize_npy(a);
  const NpyArray b = slam::io::parse_npy(again.data(), again.size(), "fuzz.npy (re-serialised)");
  if (b.dtype != a.dtype || b.shape != a.shape || b.bytes != a.bytes) std::abort();
  return 0;
}
