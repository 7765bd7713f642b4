#include "slam/io/npz.hpp"

#include <gtest/gtest.h>
#include <zip.h>

#include <cstring>

#include <filesystem>
#include <fstream>

#include "slam/io/error.hpp"
#include "test_support.hpp"

using slam::io::InputError;
using slam::io::NpyArray;
using slam::io::NpzFile;
namespace fs = std::filesystem;

namespace {

std::map<std::string, NpyArray> sample_arrays() {
  return {{"counts", NpyArray::from_int16({1, 2, 3, 4, 5, 6, 7, 8}, {4, 2})},
          {"time_stamps", NpyArray::from_double({0.5, 1.5}, {2})},
          {"angle_min", NpyArray::scalar(-2.356)},
          {"ranges", NpyArray::from_float({1.f, 2.f, 3.f}, {3, 1})}};
}

}  // namespace

TEST(Npz, WritesAndReadsBackStoredAndDeflated) {
  const auto dir = slam::test::temp_dir("npz");
  for (bool compress : {false, true}) {
    const std::string path = dir + (compress ? "/d.npz" : "/s.npz");
    slam::io::write_npz(path, sample_arrays(), compress);
    const auto f = NpzFile::read(path);
    EXPECT_EQ(f.keys().size(), 4u);
    std::size_t cols = 0;
    EXPECT_EQ(f.matrix("counts", 4, &cols), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(cols, 2u);
    EXPECT_DOUBLE_EQ(f.scalar("angle_min"), -2.356);
    EXPECT_EQ(f.vector("time_stamps"), (std::vector<double>{0.5, 1.5}));
    EXPECT_THROW(f.at("nope"), InputError);
    EXPECT_THROW(f.matrix("counts", 3, &cols), InputError);
    EXPECT_THROW(f.vector("counts"), InputError);
    EXPECT_THROW(f.scalar("time_stamps"), InputError);
  }
}

TEST(Npz, SameArraysGiveSameBytes) {
  const auto dir = slam::test::temp_dir("npz");
  slam::io::write_npz(dir + "/a.npz", sample_arrays(), true);
  slam::io::write_npz(dir + "/b.npz", sample_arrays(), true);
  std::ifstream a(dir + "/a.npz", std::ios::binary), b(dir + "/b.npz", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
}

TEST(Npz, RejectsMissingTruncatedAndCorruptFiles) {
  const auto dir = slam::test::temp_dir("npz");
  EXPECT_THROW(NpzFile::read(dir + "/absent.npz"), InputError);
  slam::test::write_file(dir + "/junk.npz", "this is not a zip file at all");
  EXPECT_THROW(NpzFile::read(dir + "/junk.npz"), InputError);
  slam::io::write_npz(dir + "/full.npz", sample_arrays(), true);
  std::ifstream in(dir + "/full.npz", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  slam::test::write_file(dir + "/half.npz", bytes.substr(0, bytes.size() / 2));
  try {
    NpzFile::read(dir + "/half.npz");
    FAIL() << "truncated zip accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("half.npz"), std::string::npos) << e.what();
  }
  // Flip bytes inside the first deflated entry's payload: CRC or inflate must fail.
  std::string corrupt = bytes;
  for (std::size_t i = 60; i < 90 && i < corrupt.size(); ++i) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5a);
  slam::test::write_file(dir + "/corrupt.npz", corrupt);
  EXPECT_THROW(NpzFile::read(dir + "/corrupt.npz"), InputError);
}

TEST(Npz, InteroperatesWithNumpy) {
  const std::string why = slam::test::ensure_numpy();
  if (!why.empty()) GTEST_SKIP() << why;
  const auto dir = slam::test::temp_dir("npz");
  // numpy reads what we write, unchanged.
  slam::io::write_npz(dir + "/ours.npz", sample_arrays(), true);
  std::string out;
  ASSERT_EQ(slam::test::run("python3 -c \"import numpy as np; d=np.load('" + dir + "/ours.npz'); "
                            "assert d['counts'].dtype==np.int16 and d['counts'].shape==(4,2); "
                            "assert d['counts'][3,1]==8; assert d['angle_min'].shape==(); "
                            "assert d['ranges'].dtype==np.float32 and d['ranges'].shape==(3,1); "
                            "print('ok')\"",
                            &out),
            0)
      << out;
  // We read what numpy writes: every dtype, both byte orders, Fortran order, 0-d, zip64 (np.savez_compressed).
  const std::string script = dir + "/make.py";
  slam::test::write_file(script, R"(import numpy as np, sys
d = {}
for t in ['?', 'i1', 'i2', 'i4', 'i8', 'u1', 'u2', 'u4', 'u8', 'f4', 'f8']:
    for order in ['<', '>']:
        dt = np.dtype(t).newbyteorder(order) if np.dtype(t).itemsize > 1 else np.dtype(t)
        d[t.replace('?', 'b') + ('le' if order == '<' else 'be')] = np.asfortranarray(np.arange(6).reshape(2, 3) % 2 if t == '?' else np.arange(6).reshape(2, 3)).astype(dt)
d['scalar'] = np.float64(3.25)
np.savez_compressed(sys.argv[1] + '/np_c.npz', **d)
np.savez(sys.argv[1] + '/np_s.npz', **d)
)");
  ASSERT_EQ(slam::test::run("python3 " + script + " " + dir, &out), 0) << out;
  for (const char* name : {"/np_c.npz", "/np_s.npz"}) {
    const auto f = NpzFile::read(dir + name);
    EXPECT_DOUBLE_EQ(f.scalar("scalar"), 3.25);
    for (const auto& key : f.keys()) {
      if (key == "scalar") continue;
      const auto& a = f.at(key);
      ASSERT_EQ(a.shape, (std::vector<std::size_t>{2, 3})) << key;
      const auto v = a.as_double();
      for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(v[i], key[0] == 'b' ? double(i % 2) : double(i)) << key;
    }
  }
}

TEST(Npz, EntryDeclaringMoreThanItsDataCanHoldIsRefused) {
  const auto dir = slam::test::temp_dir("npz");
  const std::string path = dir + "/bomb.npz";
  slam::io::write_npz(path, sample_arrays(), true);
  std::ifstream in(path, std::ios::binary);
  std::string zip((std::istreambuf_iterator<char>(in)), {});
  // Declare 3.75 GiB for "counts.npy" in its local header and central directory.
  std::size_t patched = 0;
  for (std::size_t p = 0; (p = zip.find("PK", p)) != std::string::npos; p += 2) {
    const bool local = zip.compare(p, 4, "PK\x03\x04") == 0, central = zip.compare(p, 4, "PK\x01\x02") == 0;
    if ((!local && !central) || zip.compare(p + (local ? 30 : 46), 10, "counts.npy") != 0) continue;
    const std::uint32_t size = 0xF0000000u;
    std::memcpy(&zip[p + (local ? 22 : 24)], &size, 4);
    ++patched;
  }
  ASSERT_EQ(patched, 2u);
  slam::test::write_file(path, zip);
  try {
    NpzFile::read(path);
    FAIL() << "read a zip bomb";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bomb.npz: entry 'counts' declares 4026531840 bytes from"), std::string::npos)
        << e.what();
  }
}

TEST(Npz, AnUnreadableEntryFailsOnlyWhenUsed) {
  const auto dir = slam::test::temp_dir("npz");
  const std::string path = dir + "/s.npz";
  slam::io::write_npz(path, sample_arrays(), false);
  // Append a string array (dtype '<U2') as one more entry.
  std::string header = "{'descr': '<U2', 'fortran_order': False, 'shape': (1,), }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::string npy = std::string("\x93NUMPY\x01\x00", 8) + char(header.size()) + char(0) + header +
                    std::string("h\0\0\0i\0\0\0", 8);
  int err = 0;
  zip_t* z = zip_open(path.c_str(), 0, &err);
  ASSERT_NE(z, nullptr);
  zip_source_t* src = zip_source_buffer(z, npy.data(), npy.size(), 0);
  ASSERT_GE(zip_file_add(z, "name.npy", src, ZIP_FL_OVERWRITE), 0);
  ASSERT_EQ(zip_close(z), 0);
  const auto f = NpzFile::read(path);
  EXPECT_EQ(f.keys().size(), 5u);
  EXPECT_EQ(f.vector("time_stamps"), (std::vector<double>{0.5, 1.5}));
  try {
    f.at("name");
    FAIL() << "read a string array";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.npz: key 'name': unsupported dtype '<U2'"), std::string::npos) << e.what();
  }
}
