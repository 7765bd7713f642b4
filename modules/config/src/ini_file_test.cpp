#include "slam/config/ini_file.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "slam/io/error.hpp"

namespace slam::config {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IniFile, ValuesLoseTheirCommentsAndSpaces) {
  IniFile ini("a.ini", "[s]\nx = 3.5   ; three and a half\ny=  two words # and a comment\nz =\n");
  EXPECT_EQ(ini.text("s", "x"), "3.5");
  EXPECT_EQ(ini.text("s", "y"), "two words");
  EXPECT_EQ(ini.text("s", "z"), "");
  EXPECT_EQ(ini.text("s", "absent"), "");
  EXPECT_DOUBLE_EQ(ini.number("s", "x", "3.5"), 3.5);
  EXPECT_EQ(ini.integer("s", "n", "-12"), -12);
  EXPECT_TRUE(ini.boolean("s", "b", "Yes"));
  EXPECT_FALSE(ini.boolean("s", "b", "off"));
  ini.set("s", "x", "4");
  EXPECT_EQ(ini.text("s", "x"), "4");
}

TEST(IniFile, ErrorsNameTheFileSectionAndKey) {
  IniFile ini("a.ini", "[s]\nx = 1\n");
  EXPECT_EQ(error_of([&] { ini.number("s", "x", "1.5m"); }), "a.ini: [s] x: expected a number, got '1.5m'");
  EXPECT_EQ(error_of([&] { ini.number("s", "x", "nan"); }), "a.ini: [s] x: expected a finite number, got 'nan'");
  EXPECT_EQ(error_of([&] { ini.integer("s", "x", "2.5"); }), "a.ini: [s] x: expected an integer, got '2.5'");
  EXPECT_EQ(error_of([&] { ini.boolean("s", "x", "maybe"); }), "a.ini: [s] x: expected true or false, got 'maybe'");
  EXPECT_EQ(error_of([] { IniFile("b.ini", "[s]\nx = 1\n\n[t]\ny = 2\n[s]\nx = 3\n"); }),
            "b.ini: line 7: [s] x: key given twice");
  EXPECT_NE(error_of([] { IniFile::read("/nonexistent/c.ini"); }).find("/nonexistent/c.ini: ini file not found"),
            std::string::npos);
}

TEST(IniFile, ErrorsAboutAnOverrideNameTheSet) {
  IniFile ini("a.ini", "[s]\nx = 1\n");
  ini.set("s", "x", "fast");
  ini.set("s", "typo", "1");
  EXPECT_EQ(error_of([&] { ini.number("s", "x", "fast"); }), "--set s.x: expected a number, got 'fast'");
  ini.text("s", "x");
  EXPECT_EQ(error_of([&] { ini.check_all_read({"s"}); }), "--set s.typo: unknown key");
  EXPECT_FALSE(ini.overridden("s", "absent"));
}

TEST(IniFile, KeysAndSectionsNobodyReadAreErrors) {
  IniFile ini("a.ini", "[s]\nx = 1\ny = 2\n[other]\nz = 3\n");
  ini.text("s", "x");
  EXPECT_EQ(error_of([&] { ini.check_all_read({"s", "other"}, " (see --help)"); }),
            "a.ini: [other] z: unknown key (see --help)");
  ini.keys("other");
  EXPECT_EQ(error_of([&] { ini.check_all_read({"s", "other"}); }), "a.ini: [s] y: unknown key");
  ini.text("s", "y");
  EXPECT_EQ(error_of([&] { ini.check_all_read({"s", "other"}); }), "");
  EXPECT_EQ(error_of([&] { ini.check_all_read({"s"}); }), "a.ini: unknown section [other]");
}

}  // namespace
}  // namespace slam::config
