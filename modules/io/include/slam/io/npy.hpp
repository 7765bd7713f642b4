#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace slam::io {

/// A NumPy array held in native byte order and C (row-major) order.
/// Parsing converts big-endian and Fortran-ordered inputs on the way in.
struct NpyArray {
  enum class DType { Bool, I8, I16, I32, I64, U8, U16, U32, U64, F32, F64 };

  DType dtype = DType::F64;
  std::vector<std::size_t> shape;  ///< empty for a 0-d array (a scalar)
  std::vector<std::uint8_t> bytes;  ///< element data, native order, C order

  std::size_t size() const;  ///< number of elements (1 for 0-d)
  std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
  /// Elements converted to double, C order.
  std::vector<double> as_double() const;
  /// Elements converted to int64, C order (integer and bool dtypes only).
  std::vector<std::int64_t> as_int64() const;
  bool is_integer() const;
  bool is_float() const { return dtype == DType::F32 || dtype == DType::F64; }

  static NpyArray from_double(const std::vector<double>& v, std::vector<std::size_t> shape);
  static NpyArray from_float(const std::vector<float>& v, std::vector<std::size_t> shape);
  static NpyArray from_int16(const std::vector<std::int16_t>& v, std::vector<std::size_t> shape);
  static NpyArray scalar(double v);
};

std::size_t dtype_size(NpyArray::DType t);
/// NumPy's name for the dtype, e.g. "float64", "int16".
std::string dtype_name(NpyArray::DType t);

/// Parses a complete `.npy` file image (format 1.0, 2.0 or 3.0).
/// `what` names the source in error messages (e.g. "Encoders20.npz:counts").
NpyArray parse_npy(const std::uint8_t* data, std::size_t size, const std::string& what);
/// Serialises as `.npy` format 1.0 (2.0 when the header needs it), little-endian, C order.
std::vector<std::uint8_t> serialize_npy(const NpyArray& a);

}  // namespace slam::io
