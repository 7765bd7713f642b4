#include "slam/io/png_decoder.hpp"

#include <libdeflate.h>
#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "slam/io/error.hpp"

namespace slam::io {
namespace {

struct Buffers {
  std::vector<std::uint8_t> file, idat, raw, zero;
  struct Free {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
  };
  std::unique_ptr<libdeflate_decompressor, Free> inflater{libdeflate_alloc_decompressor()};
};

Buffers& buffers() {
  thread_local Buffers b;
  return b;
}

// Frames are well below this; anything larger is left to the io readers.
constexpr long kMaxFileBytes = 256L << 20;

bool read_file(const std::string& path, std::vector<std::uint8_t>& data) {
  struct stat st {};
  // Not a regular file (a directory named like a frame, a device): the io
  // readers give the error message.
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0 || st.st_size > kMaxFileBytes)
    return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  bool ok = std::fseek(f, 0, SEEK_END) == 0;
  const long size = ok ? std::ftell(f) : -1;
  ok = ok && size > 0 && size <= kMaxFileBytes && std::fseek(f, 0, SEEK_SET) == 0;
  if (ok) {
    data.resize(static_cast<std::size_t>(size));
    ok = std::fread(data.data(), 1, data.size(), f) == data.size();
  }
  std::fclose(f);
  return ok;
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}

int paeth(int a, int b, int c) {
  const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
  const int ab = pa <= pb ? a : b, best = pa <= pb ? pa : pb;
  return best <= pc ? ab : c;
}

/// Unfilters the rows of `data` (each a filter byte and `row` bytes) in place,
/// packing them to `row` bytes each. BPP: bytes per pixel. `zero`: `row` zeros.
template <std::size_t BPP>
bool unfilter(std::uint8_t* data, std::size_t row, std::uint32_t h, const std::uint8_t* zero) {
  const std::uint8_t* prev = zero;
  for (std::uint32_t y = 0; y < h; ++y) {
    const std::uint8_t filter = data[(row + 1) * y];
    std::uint8_t* cur = data + row * y;
    std::memmove(cur, data + (row + 1) * y + 1, row);
    switch (filter) {
      case 0:
        break;
      case 1:
        for (std::size_t i = BPP; i < row; ++i) cur[i] = static_cast<std::uint8_t>(cur[i] + cur[i - BPP]);
        break;
      case 2:
        for (std::size_t i = 0; i < row; ++i) cur[i] = static_cast<std::uint8_t>(cur[i] + prev[i]);
        break;
      case 3:
        for (std::size_t i = 0; i < BPP; ++i) cur[i] = static_cast<std::uint8_t>(cur[i] + (prev[i] >> 1));
        for (std::size_t i = BPP; i < row; ++i)
          cur[i] = static_cast<std::uint8_t>(cur[i] + ((cur[i - BPP] + prev[i]) >> 1));
        break;
      case 4:
        for (std::size_t i = 0; i < BPP; ++i) cur[i] = static_cast<std::uint8_t>(cur[i] + prev[i]);  // paeth(0, b, 0) = b
        for (std::size_t i = BPP; i < row; ++i)
          cur[i] = static_cast<std::uint8_t>(cur[i] + paeth(cur[i - BPP], prev[i], prev[i - BPP]));
        break;
      default:
        return false;
    }
    prev = cur;
  }
  return true;
}

/// Decodes a non-interlaced PNG of the given bit depth and colour type into
/// b.raw (unfiltered rows, no filter bytes). False for anything else.
bool decode(const std::string& path, int want_depth, int want_color, int channels, Buffers& b, int& width,
            int& height) {
  if (!b.inflater || !read_file(path, b.file)) return false;
  static const std::uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  const auto& f = b.file;
  if (f.size() < 8 || std::memcmp(f.data(), sig, 8) != 0) return false;
  b.idat.clear();
  bool header = false, end = false;
  std::uint32_t w = 0, h = 0;
  for (std::size_t pos = 8; !end;) {
    if (pos + 12 > f.size()) return false;
    const std::uint32_t len = be32(&f[pos]);
    if (len > f.size() - pos - 12) return false;
    const std::uint8_t* type = &f[pos + 4];
    const std::uint8_t* body = type + 4;
    if (libdeflate_crc32(0, type, len + 4) != be32(body + len)) return false;
    const auto is = [&](const char* t) { return std::memcmp(type, t, 4) == 0; };
    if (!header) {
      if (!is("IHDR") || len != 13) return false;
      w = be32(body);
      h = be32(body + 4);
      // bit depth, colour type, compression, filter, interlace
      if (body[8] != want_depth || body[9] != want_color || body[10] != 0 || body[11] != 0 || body[12] != 0)
        return false;
      if (w == 0 || h == 0 || w > 16384 || h > 16384) return false;
      header = true;
    } else if (is("IDAT")) {
      b.idat.insert(b.idat.end(), body, body + len);
    } else if (is("IEND")) {
      end = true;
    } else if (is("tRNS") || is("eXIf") || !(type[0] & 0x20)) {
      return false;  // transparency, orientation or an unknown critical chunk: leave it to OpenCV
    }
    pos += 12 + len;
  }
  const std::size_t bpp = static_cast<std::size_t>(channels) * (want_depth / 8);
  const std::size_t row = bpp * w;
  // A header declaring more pixels than its data can inflate to is corrupt,
  // and must not size the buffer.
  if ((row + 1) * h > io::kMaxDeflateRatio * b.idat.size() + 1024) return false;
  b.raw.resize((row + 1) * h);
  if (libdeflate_zlib_decompress(b.inflater.get(), b.idat.data(), b.idat.size(), b.raw.data(), b.raw.size(),
                                 nullptr) != LIBDEFLATE_SUCCESS)
    return false;
  b.zero.assign(row, 0);
  if (bpp == 2 ? !unfilter<2>(b.raw.data(), row, h, b.zero.data()) : !unfilter<3>(b.raw.data(), row, h, b.zero.data()))
    return false;
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  return true;
}

}  // namespace

bool fast_read_depth_png(const std::string& path, io::DepthImage16& out) {
  auto& b = buffers();
  int w = 0, h = 0;
  if (!decode(path, 16, 0, 1, b, w, h)) return false;
  out.width = w;
  out.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  out.pixels.resize(n);
  const std::uint8_t* s = b.raw.data();
  for (std::size_t i = 0; i < n; ++i) out.pixels[i] = static_cast<std::uint16_t>((s[2 * i] << 8) | s[2 * i + 1]);
  return true;
}

bool fast_read_color_png(const std::string& path, io::ColorImage& out) {
  auto& b = buffers();
  int w = 0, h = 0;
  if (!decode(path, 8, 2, 3, b, w, h)) return false;
  out.width = w;
  out.height = h;
  const std::size_t n = static_cast<std::size_t>(w) * h * 3;
  out.rgb.assign(b.raw.begin(), b.raw.begin() + static_cast<std::ptrdiff_t>(n));
  return true;
}

void read_depth_frame(const std::string& path, io::DepthImage16& out) {
  if (!fast_read_depth_png(path, out)) out = io::read_depth_png(path);
}

void read_color_frame(const std::string& path, io::ColorImage& out) {
  if (!fast_read_color_png(path, out)) out = io::read_color_png(path);
}

}  // namespace slam::io
