#include "slam/io/json_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

TEST(JsonFile, CompactOrderedNullForNanAndReplacedBadUtf8) {
  const slam::io::Json j = {{"b", 2}, {"a", std::nan("")}, {"path", std::string("x\xff")}};
  EXPECT_EQ(slam::io::json_text(j), "{\"b\":2,\"a\":null,\"path\":\"x\xef\xbf\xbd\"}\n");
  const auto back = slam::io::Json::parse(slam::io::json_text({{"n", 3}}));
  EXPECT_TRUE(back["n"].is_number_integer());
}
