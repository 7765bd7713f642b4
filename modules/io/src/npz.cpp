#include "slam/io/npz.hpp"

#include <zip.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "slam/io/atomic_file.hpp"
#include "slam/io/error.hpp"

namespace slam::io {
namespace {

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};
using ZipPtr = std::unique_ptr<zip_t, ZipCloser>;

std::string zip_error_text(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

}  // namespace

NpzFile NpzFile::read(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail(path, "file not found");
  if (std::filesystem::is_directory(status)) fail(path, "is a directory, not a .npz file");
  int err = 0;
  ZipPtr z(zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &err));
  if (!z) fail(path, "not a readable .npz (zip) archive: " + zip_error_text(err));
  NpzFile out;
  out.path_ = path;
  const zip_int64_t n = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(z.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME) ||
        !(st.valid & ZIP_STAT_SIZE) || !(st.valid & ZIP_STAT_COMP_SIZE))
      fail(path, "cannot read entry " + std::to_string(i) + " of the archive");
    std::string name = st.name;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    // A zip bomb, or a corrupt directory: a declared size beyond deflate's
    // reach is a lie and must not size a buffer.
    if (st.size > kMaxDeflateRatio * st.comp_size + 64)
      fail(path, "entry '" + name + "' declares " + std::to_string(st.size) + " bytes from " +
                     std::to_string(st.comp_size) + " compressed (more than " + std::to_string(kMaxDeflateRatio) +
                     ":1): corrupt archive");
    zip_file_t* f = zip_fopen_index(z.get(), static_cast<zip_uint64_t>(i), 0);
    if (!f) fail(path, "cannot open entry '" + name + "': " + zip_strerror(z.get()));
    // Read in bounded chunks, so memory follows the data actually there, not
    // the size the directory claims; reading past that size detects a mismatch.
    std::vector<std::uint8_t> buf;
    bool bad = false;
    for (;;) {
      const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(1 << 20, st.size + 1));
      const std::size_t used = buf.size();
      buf.resize(used + chunk);
      const zip_int64_t got = zip_fread(f, buf.data() + used, chunk);
      if (got < 0) {
        bad = true;
        break;
      }
      buf.resize(used + static_cast<std::size_t>(got));
      if (got == 0 || buf.size() > st.size) break;
    }
    const int close_err = zip_fclose(f);  // checks the CRC
    if (bad || buf.size() != st.size || close_err != 0) fail(path, "entry '" + name + "' is corrupt or truncated");
    buf.shrink_to_fit();
    // An entry we cannot read (a string or object array, say) fails only
    // when a caller asks for it: unused keys must not reject the file.
    try {
      out.arrays_.emplace(name, parse_npy(buf.data(), buf.size(), path + ": key '" + name + "'"));
    } catch (const InputError& e) {
      out.unreadable_.emplace(name, e.what());
    }
  }
  return out;
}

const NpyArray& NpzFile::at(const std::string& key) const {
  auto it = arrays_.find(key);
  if (it == arrays_.end()) {
    const auto bad = unreadable_.find(key);
    if (bad != unreadable_.end()) throw InputError(bad->second);
    std::string have;
    for (const auto& k : keys()) have += (have.empty() ? "" : ", ") + k;
    fail(path_, "missing key '" + key + "' (has: " + (have.empty() ? "nothing" : have) + ")");
  }
  return it->second;
}

std::vector<std::string> NpzFile::keys() const {
  std::vector<std::string> k;
  for (const auto& [name, a] : arrays_) k.push_back(name);
  for (const auto& [name, e] : unreadable_) k.push_back(name);
  std::sort(k.begin(), k.end());
  return k;
}

std::vector<double> NpzFile::vector(const std::string& key) const {
  const NpyArray& a = at(key);
  std::size_t non_unit = 0;
  for (auto d : a.shape) non_unit += d != 1;
  if (a.shape.empty() || a.shape.size() > 2 || non_unit > 1)
    fail(path_, "key '" + key + "': expected a 1-d array, got " + std::to_string(a.shape.size()) + "-d");
  return a.as_double();
}

double NpzFile::scalar(const std::string& key) const {
  const NpyArray& a = at(key);
  if (a.size() != 1) fail(path_, "key '" + key + "': expected a scalar, got " + std::to_string(a.size()) + " elements");
  return a.as_double()[0];
}

std::vector<double> NpzFile::matrix(const std::string& key, std::size_t rows, std::size_t* cols) const {
  const NpyArray& a = at(key);
  if (a.shape.size() != 2 || a.shape[0] != rows) {
    std::string s = "(";
    for (std::size_t i = 0; i < a.shape.size(); ++i) s += (i ? "," : "") + std::to_string(a.shape[i]);
    fail(path_, "key '" + key + "': expected shape (" + std::to_string(rows) + ", N), got " + s + ")");
  }
  if (cols) *cols = a.shape[1];
  return a.as_double();
}

void write_npz(const std::string& path, const std::map<std::string, NpyArray>& arrays, bool compress) {
  AtomicFile out(path);
  int err = 0;
  zip_t* z = zip_open(out.temp_path().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
  if (!z) fail(path, "cannot create archive: " + zip_error_text(err));
  ZipPtr guard(z);
  // libzip reads source buffers at zip_close, so keep them alive until then.
  std::vector<std::vector<std::uint8_t>> payloads;
  payloads.reserve(arrays.size());
  for (const auto& [key, array] : arrays) {
    payloads.push_back(serialize_npy(array));
    auto& bytes = payloads.back();
    zip_source_t* src = zip_source_buffer(z, bytes.data(), bytes.size(), 0);
    if (!src) fail(path, "cannot add entry '" + key + "'");
    const zip_int64_t idx = zip_file_add(z, (key + ".npy").c_str(), src, ZIP_FL_OVERWRITE);
    if (idx < 0) {
      zip_source_free(src);
      fail(path, "cannot add entry '" + key + "': " + zip_strerror(z));
    }
    const auto uidx = static_cast<zip_uint64_t>(idx);
    zip_set_file_compression(z, uidx, compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
    zip_file_set_mtime(z, uidx, 315532800 + 86400, 0);  // fixed stamp: 1980-01-02, reproducible bytes
  }
  if (zip_close(guard.get()) != 0) fail(path, std::string("cannot write archive: ") + zip_strerror(guard.get()));
  guard.release();
  out.commit();
}

}  // namespace slam::io
