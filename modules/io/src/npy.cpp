#include "slam/io/npy.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

using DType = NpyArray::DType;

bool host_is_little() {
  const std::uint16_t probe = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

struct DescrInfo {
  DType type;
  bool swap;
};

DescrInfo parse_descr(const std::string& d, const std::string& what) {
  if (d.size() < 3) fail(what, "unsupported dtype descriptor '" + d + "'");
  const char order = d[0];
  const std::string code = d.substr(1);
  bool little;
  if (order == '<') little = true;
  else if (order == '>') little = false;
  else if (order == '|' || order == '=') little = host_is_little();
  else fail(what, "unsupported dtype descriptor '" + d + "'");
  static const std::pair<const char*, DType> table[] = {
      {"b1", DType::Bool}, {"i1", DType::I8},  {"i2", DType::I16}, {"i4", DType::I32},
      {"i8", DType::I64},  {"u1", DType::U8},  {"u2", DType::U16}, {"u4", DType::U32},
      {"u8", DType::U64},  {"f4", DType::F32}, {"f8", DType::F64}};
  for (const auto& [name, type] : table) {
    if (code == name) return {type, little != host_is_little() && dtype_size(type) > 1};
  }
  fail(what, "unsupported dtype '" + d + "' (bool, int8-64, uint8-64, float32/64 are read)");
}

// Minimal reader for the Python dict literal of a .npy header.
class HeaderParser {
 public:
  HeaderParser(std::string text, std::string what) : s_(std::move(text)), what_(std::move(what)) {}

  std::string value_text(const std::string& key) {
    const std::string quoted1 = "'" + key + "'";
    const std::string quoted2 = "\"" + key + "\"";
    std::size_t p = s_.find(quoted1);
    std::size_t len = quoted1.size();
    if (p == std::string::npos) {
      p = s_.find(quoted2);
      len = quoted2.size();
    }
    if (p == std::string::npos) fail(what_, "npy header lacks '" + key + "': " + s_);
    p = s_.find(':', p + len);
    if (p == std::string::npos) fail(what_, "malformed npy header: " + s_);
    ++p;
    while (p < s_.size() && std::isspace(static_cast<unsigned char>(s_[p]))) ++p;
    if (p >= s_.size()) fail(what_, "malformed npy header: " + s_);
    std::size_t end;
    if (s_[p] == '(') {
      end = s_.find(')', p);
      if (end == std::string::npos) fail(what_, "malformed shape in npy header: " + s_);
      ++end;
    } else if (s_[p] == '\'' || s_[p] == '"') {
      end = s_.find(s_[p], p + 1);
      if (end == std::string::npos) fail(what_, "malformed npy header: " + s_);
      ++end;
    } else {
      end = s_.find_first_of(",}", p);
      if (end == std::string::npos) end = s_.size();
    }
    std::string v = s_.substr(p, end - p);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.pop_back();
    return v;
  }

 private:
  std::string s_;
  std::string what_;
};

std::vector<std::size_t> parse_shape(const std::string& t, const std::string& what) {
  if (t.size() < 2 || t.front() != '(' || t.back() != ')') fail(what, "malformed shape '" + t + "'");
  std::vector<std::size_t> shape;
  std::size_t i = 1;
  while (i < t.size() - 1) {
    while (i < t.size() - 1 && (std::isspace(static_cast<unsigned char>(t[i])) || t[i] == ',')) ++i;
    if (i >= t.size() - 1) break;
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) fail(what, "malformed shape '" + t + "'");
    std::size_t v = 0;
    while (i < t.size() - 1 && std::isdigit(static_cast<unsigned char>(t[i]))) {
      const std::size_t digit = static_cast<std::size_t>(t[i] - '0');
      if (v > (std::numeric_limits<std::size_t>::max() - digit) / 10) fail(what, "shape too large '" + t + "'");
      v = v * 10 + digit;
      ++i;
    }
    shape.push_back(v);
  }
  return shape;
}

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename Out>
std::vector<Out> convert(const NpyArray& a) {
  const std::size_t n = a.size();
  std::vector<Out> out(n);
  const std::uint8_t* p = a.bytes.data();
  const std::size_t es = dtype_size(a.dtype);
  for (std::size_t i = 0; i < n; ++i, p += es) {
    switch (a.dtype) {
      case DType::Bool: out[i] = static_cast<Out>(*p != 0); break;
      case DType::I8: out[i] = static_cast<Out>(load<std::int8_t>(p)); break;
      case DType::I16: out[i] = static_cast<Out>(load<std::int16_t>(p)); break;
      case DType::I32: out[i] = static_cast<Out>(load<std::int32_t>(p)); break;
      case DType::I64: out[i] = static_cast<Out>(load<std::int64_t>(p)); break;
      case DType::U8: out[i] = static_cast<Out>(load<std::uint8_t>(p)); break;
      case DType::U16: out[i] = static_cast<Out>(load<std::uint16_t>(p)); break;
      case DType::U32: out[i] = static_cast<Out>(load<std::uint32_t>(p)); break;
      case DType::U64: out[i] = static_cast<Out>(load<std::uint64_t>(p)); break;
      case DType::F32: out[i] = static_cast<Out>(load<float>(p)); break;
      case DType::F64: out[i] = static_cast<Out>(load<double>(p)); break;
    }
  }
  return out;
}

template <typename T>
NpyArray make(DType t, const std::vector<T>& v, std::vector<std::size_t> shape) {
  NpyArray a;
  a.dtype = t;
  a.shape = std::move(shape);
  if (a.size() != v.size()) throw std::invalid_argument("NpyArray: shape does not match element count");
  a.bytes.resize(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(a.bytes.data(), v.data(), a.bytes.size());
  return a;
}

}  // namespace

std::size_t dtype_size(DType t) {
  switch (t) {
    case DType::Bool: case DType::I8: case DType::U8: return 1;
    case DType::I16: case DType::U16: return 2;
    case DType::I32: case DType::U32: case DType::F32: return 4;
    case DType::I64: case DType::U64: case DType::F64: return 8;
  }
  return 1;
}

std::string dtype_name(DType t) {
  switch (t) {
    case DType::Bool: return "bool";
    case DType::I8: return "int8";
    case DType::I16: return "int16";
    case DType::I32: return "int32";
    case DType::I64: return "int64";
    case DType::U8: return "uint8";
    case DType::U16: return "uint16";
    case DType::U32: return "uint32";
    case DType::U64: return "uint64";
    case DType::F32: return "float32";
    case DType::F64: return "float64";
  }
  return "?";
}

static std::string descr_code(DType t) {
  switch (t) {
    case DType::Bool: return "|b1";
    case DType::I8: return "|i1";
    case DType::U8: return "|u1";
    case DType::I16: return "<i2";
    case DType::I32: return "<i4";
    case DType::I64: return "<i8";
    case DType::U16: return "<u2";
    case DType::U32: return "<u4";
    case DType::U64: return "<u8";
    case DType::F32: return "<f4";
    case DType::F64: return "<f8";
  }
  return "";
}

std::size_t NpyArray::size() const {
  std::size_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

bool NpyArray::is_integer() const { return !is_float(); }

std::vector<double> NpyArray::as_double() const { return convert<double>(*this); }

std::vector<std::int64_t> NpyArray::as_int64() const {
  if (!is_integer()) throw std::logic_error("NpyArray::as_int64 on a float array");
  return convert<std::int64_t>(*this);
}

NpyArray NpyArray::from_double(const std::vector<double>& v, std::vector<std::size_t> shape) {
  return make(DType::F64, v, std::move(shape));
}
NpyArray NpyArray::from_float(const std::vector<float>& v, std::vector<std::size_t> shape) {
  return make(DType::F32, v, std::move(shape));
}
NpyArray NpyArray::from_int16(const std::vector<std::int16_t>& v, std::vector<std::size_t> shape) {
  return make(DType::I16, v, std::move(shape));
}
NpyArray NpyArray::scalar(double v) { return make(DType::F64, std::vector<double>{v}, {}); }

namespace {

/// The header's length field (format versions 1, 2 and 3); returns where the header starts.
std::size_t header_length(const std::uint8_t* data, std::size_t size, const std::string& what, std::size_t& header_len) {
  const int major = data[6];
  if (major == 1) {
    header_len = static_cast<std::size_t>(data[8]) | (static_cast<std::size_t>(data[9]) << 8);
    return 10;
  }
  if (major == 2 || major == 3) {
    if (size < 12) fail(what, "truncated .npy header");
    header_len = static_cast<std::size_t>(data[8]) | (static_cast<std::size_t>(data[9]) << 8) |
                 (static_cast<std::size_t>(data[10]) << 16) | (static_cast<std::size_t>(data[11]) << 24);
    return 12;
  }
  fail(what, "unsupported .npy format version " + std::to_string(major) + "." + std::to_string(data[7]));
}

/// Reorders column-major (Fortran) storage of `n` elements of `es` bytes into row-major.
void to_row_major(NpyArray& a, std::size_t n, std::size_t es) {
  std::vector<std::uint8_t> c_order(n * es);
  const std::size_t nd = a.shape.size();
  std::vector<std::size_t> idx(nd, 0);
  for (std::size_t lin = 0; lin < n; ++lin) {
    std::size_t f = 0, stride = 1;
    for (std::size_t k = 0; k < nd; ++k) {
      f += idx[k] * stride;
      stride *= a.shape[k];
    }
    std::memcpy(&c_order[lin * es], &a.bytes[f * es], es);
    for (std::size_t k = nd; k-- > 0;) {
      if (++idx[k] < a.shape[k]) break;
      idx[k] = 0;
    }
  }
  a.bytes.swap(c_order);
}

}  // namespace

NpyArray parse_npy(const std::uint8_t* data, std::size_t size, const std::string& what) {
  static const char magic[] = "\x93NUMPY";
  if (size < 10 || std::memcmp(data, magic, 6) != 0) fail(what, "not a .npy array (bad magic)");
  std::size_t header_len;
  std::size_t offset = header_length(data, size, what, header_len);
  if (header_len > size - offset) fail(what, "truncated .npy header");
  HeaderParser header(std::string(reinterpret_cast<const char*>(data + offset), header_len), what);
  offset += header_len;

  std::string descr = header.value_text("descr");
  if (descr.size() < 2 || (descr.front() != '\'' && descr.front() != '"'))
    fail(what, "unsupported dtype " + descr + " (structured arrays are not read)");
  descr = descr.substr(1, descr.size() - 2);
  const DescrInfo info = parse_descr(descr, what);
  const std::string fortran = header.value_text("fortran_order");
  if (fortran != "True" && fortran != "False") fail(what, "malformed fortran_order '" + fortran + "'");

  NpyArray a;
  a.dtype = info.type;
  a.shape = parse_shape(header.value_text("shape"), what);
  const std::size_t es = dtype_size(a.dtype);
  std::size_t n = 1;
  for (auto d : a.shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / es / d) fail(what, "array too large");
    n *= d;
  }
  const std::size_t nbytes = n * es;
  if (size - offset < nbytes)
    fail(what, "truncated data: " + std::to_string(size - offset) + " bytes for " + std::to_string(nbytes) +
                   " expected by shape");
  if (size - offset > nbytes) fail(what, "trailing bytes after array data");
  a.bytes.assign(data + offset, data + offset + nbytes);

  if (info.swap) {
    for (std::size_t i = 0; i < n; ++i) std::reverse(a.bytes.begin() + i * es, a.bytes.begin() + (i + 1) * es);
  }
  if (fortran == "True" && a.shape.size() > 1) to_row_major(a, n, es);
  return a;
}

std::vector<std::uint8_t> serialize_npy(const NpyArray& a) {
  if (!host_is_little()) throw std::runtime_error("serialize_npy: big-endian hosts are not supported");
  std::string shape = "(";
  for (std::size_t i = 0; i < a.shape.size(); ++i) {
    shape += std::to_string(a.shape[i]);
    if (a.shape.size() == 1 || i + 1 < a.shape.size()) shape += ",";
    if (i + 1 < a.shape.size()) shape += " ";
  }
  shape += ")";
  std::string header = "{'descr': '" + descr_code(a.dtype) + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Pad with spaces so the data starts on a 64-byte boundary, newline-terminated.
  const bool v2 = header.size() + 11 > 65535;
  const std::size_t prefix = v2 ? 12 : 10;
  const std::size_t total = ((prefix + header.size() + 1 + 63) / 64) * 64;
  header.append(total - prefix - header.size() - 1, ' ');
  header.push_back('\n');
  // Assemble with memcpy into a pre-sized buffer (GCC 12 misreports vector::insert here).
  const std::size_t hl = header.size();
  std::vector<std::uint8_t> out(prefix + hl + a.bytes.size());
  std::memcpy(out.data(), "\x93NUMPY", 6);
  out[6] = v2 ? 2 : 1;
  out[7] = 0;
  for (std::size_t i = 0; i < prefix - 8; ++i) out[8 + i] = static_cast<std::uint8_t>((hl >> (8 * i)) & 0xff);
  std::memcpy(out.data() + prefix, header.data(), hl);
  if (!a.bytes.empty()) std::memcpy(out.data() + prefix + hl, a.bytes.data(), a.bytes.size());
  return out;
}

}  // namespace slam::io
