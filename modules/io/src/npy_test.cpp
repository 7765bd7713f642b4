#include "slam/io/npy.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "slam/io/error.hpp"

using slam::io::InputError;
using slam::io::NpyArray;
using slam::io::parse_npy;

namespace {

std::vector<std::uint8_t> npy(const std::string& header, const std::vector<std::uint8_t>& data, int major = 1) {
  std::vector<std::uint8_t> out = {0x93, 'N', 'U', 'M', 'P', 'Y', static_cast<std::uint8_t>(major), 0};
  const std::size_t n = header.size();
  out.push_back(n & 0xff);
  out.push_back((n >> 8) & 0xff);
  if (major > 1) {
    out.push_back((n >> 16) & 0xff);
    out.push_back((n >> 24) & 0xff);
  }
  out.insert(out.end(), header.begin(), header.end());
  out.insert(out.end(), data.begin(), data.end());
  return out;
}

NpyArray parse(const std::vector<std::uint8_t>& b) { return parse_npy(b.data(), b.size(), "test.npy"); }

}  // namespace

TEST(Npy, RoundTripsEveryWrittenDtype) {
  const auto a = NpyArray::from_int16({1, -2, 3, 4, 5, -6}, {2, 3});
  const auto bytes = slam::io::serialize_npy(a);
  EXPECT_EQ(bytes.size() % 64, 12u);  // 64-byte aligned header, then 12 data bytes
  const auto b = parse(bytes);
  EXPECT_EQ(b.dtype, NpyArray::DType::I16);
  EXPECT_EQ(b.shape, (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(b.as_int64(), (std::vector<std::int64_t>{1, -2, 3, 4, 5, -6}));
  const auto s = parse(slam::io::serialize_npy(NpyArray::scalar(2.5)));
  EXPECT_TRUE(s.shape.empty());
  EXPECT_DOUBLE_EQ(s.as_double().at(0), 2.5);
}

TEST(Npy, ReadsBigEndianAndFortranOrder) {
  // >i4, shape (2,3) Fortran: column-major storage of [[1,2,3],[4,5,6]] = 1 4 2 5 3 6.
  std::vector<std::uint8_t> data;
  for (int v : {1, 4, 2, 5, 3, 6}) {
    data.insert(data.end(), {0, 0, 0, static_cast<std::uint8_t>(v)});
  }
  const auto a = parse(npy("{'descr': '>i4', 'fortran_order': True, 'shape': (2, 3), }\n", data));
  EXPECT_EQ(a.as_int64(), (std::vector<std::int64_t>{1, 2, 3, 4, 5, 6}));
}

TEST(Npy, ReadsVersions2And3) {
  std::vector<std::uint8_t> data(8);
  const double v = -1.25;
  std::memcpy(data.data(), &v, 8);
  for (int major : {2, 3}) {
    const auto a = parse(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (), }\n", data, major));
    EXPECT_DOUBLE_EQ(a.as_double().at(0), v);
  }
}

TEST(Npy, ReadsBoolAndUnsigned) {
  const auto b = parse(npy("{'descr': '|b1', 'fortran_order': False, 'shape': (3,), }", {1, 0, 1}));
  EXPECT_EQ(b.as_int64(), (std::vector<std::int64_t>{1, 0, 1}));
  const auto u = parse(npy("{'descr': '<u2', 'fortran_order': False, 'shape': (1,), }", {0xff, 0xff}));
  EXPECT_EQ(u.as_int64().at(0), 65535);
}

TEST(Npy, RejectsBadInput) {
  const std::string ok = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }";
  EXPECT_THROW(parse({1, 2, 3}), InputError);
  EXPECT_THROW(parse(npy(ok, std::vector<std::uint8_t>(15))), InputError);  // truncated
  EXPECT_THROW(parse(npy(ok, std::vector<std::uint8_t>(17))), InputError);  // trailing
  EXPECT_THROW(parse(npy("{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }", std::vector<std::uint8_t>(16))),
               InputError);
  EXPECT_THROW(parse(npy("{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (1,), }",
                         std::vector<std::uint8_t>(8))),
               InputError);
  EXPECT_THROW(parse(npy("{'descr': '<f8', 'shape': (1,), }", std::vector<std::uint8_t>(8))), InputError);
  EXPECT_THROW(parse(npy("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999,), }", {})),
               InputError);
  EXPECT_THROW(parse(npy(ok, std::vector<std::uint8_t>(16), 7)), InputError);
  try {
    parse(npy(ok, std::vector<std::uint8_t>(3)));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.npy"), std::string::npos) << e.what();
  }
}
