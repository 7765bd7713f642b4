#include "slam/config/option_table.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "slam/io/error.hpp"

namespace slam::config {
namespace {

// A plain options struct with its keys declared beside it, as the modules do.
struct Demo {
  double rate = 2.5;
  int count = 3;
  std::uint64_t seed = 1;
  bool on = true;
  std::string mode = "fast";
  std::string data;
};
template <class Keys>
void declare_options(Keys& k, Demo& o) {
  k.add("rate", o.rate, "Samples per second.");
  k.add("count", o.count, "How many.");
  k.add("seed", o.seed, "Random seed.");
  k.add("on", o.on, "Switch.");
  k.choice("mode", o.mode, {"fast", "slow"}, "Speed.");
  k.path("data", o.data, "Input folder.", true);
}

OptionTable table_of(Demo& d) {
  OptionTable t;
  auto s = t.section("demo", "A demo section.");
  declare_options(s, d);
  return t;
}

std::string load(Demo& d, const std::string& text, std::vector<std::string> cwd_keys = {}) {
  IniFile ini("x.ini", text);
  try {
    table_of(d).load(ini, "/base", cwd_keys, " (see --help)");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OptionTable, ReadsValuesKeepsDefaultsAndResolvesPaths) {
  Demo d;
  EXPECT_EQ(load(d, "[demo]\ncount = 7\nseed = 18446744073709551615\non = no\nmode = slow\ndata = in/set\n"), "");
  EXPECT_DOUBLE_EQ(d.rate, 2.5);
  EXPECT_EQ(d.count, 7);
  EXPECT_EQ(d.seed, 18446744073709551615ull);
  EXPECT_FALSE(d.on);
  EXPECT_EQ(d.mode, "slow");
  EXPECT_EQ(d.data, "/base/in/set");
  Demo cli;
  EXPECT_EQ(load(cli, "[demo]\ndata = in\n", {"demo.data"}), "");
  EXPECT_EQ(cli.data, (std::filesystem::current_path() / "in").lexically_normal().string());
}

TEST(OptionTable, ErrorsNameTheKey) {
  Demo d;
  EXPECT_EQ(load(d, "[demo]\ndata = a\nbogus = 1\n"), "x.ini: [demo] bogus: unknown key (see --help)");
  EXPECT_EQ(load(d, "[demo]\ncount = 3\n"), "x.ini: [demo] data: required key is missing");
  EXPECT_EQ(load(d, "[demo]\ndata = a\ncount = three\n"), "x.ini: [demo] count: expected an integer, got 'three'");
  EXPECT_EQ(load(d, "[demo]\ndata = a\ncount = 9999999999\n"), "x.ini: [demo] count: '9999999999' is out of range");
  EXPECT_EQ(load(d, "[demo]\ndata = a\nseed = -1\n"), "x.ini: [demo] seed: '-1' is out of range");
  EXPECT_EQ(load(d, "[demo]\ndata = a\nmode = xml\n"), "x.ini: [demo] mode: 'xml' is not one of: fast, slow");
  EXPECT_EQ(load(d, "[nosuch]\nkey = 1\n[demo]\ndata = a\n"), "x.ini: unknown section [nosuch] (see --help)");
}

TEST(OptionTable, AnEmptyOverrideIsAnError) {
  Demo d;
  IniFile ini("x.ini", "[demo]\ndata = a\n");
  ini.set("demo", "count", "");
  std::string error;
  try {
    table_of(d).load(ini, "/base", {"demo.count"});
  } catch (const io::InputError& e) {
    error = e.what();
  }
  EXPECT_EQ(error, "--set demo.count=: empty value (leave the --set out to keep the default " + std::to_string(d.count) +
                       ")");
}

TEST(OptionTable, HelpAndReferenceIniComeFromTheDeclarations) {
  Demo d;
  const OptionTable t = table_of(d);
  std::ostringstream help, ini;
  t.print_help(help);
  t.print_ini(ini, "demo_app");
  EXPECT_NE(help.str().find("[demo]  A demo section.\n  rate = 2.5\n      Samples per second.\n"), std::string::npos)
      << help.str();
  EXPECT_NE(help.str().find("  mode = fast\n      Speed. One of: fast slow.\n"), std::string::npos);
  EXPECT_NE(help.str().find("  data = (required)\n"), std::string::npos);
  EXPECT_NE(ini.str().find("`demo_app --help-ini`"), std::string::npos);
  EXPECT_NE(ini.str().find("; Samples per second.\nrate = 2.5\n"), std::string::npos) << ini.str();
  EXPECT_NE(ini.str().find(";data =   (required)\n"), std::string::npos);
  // The reference ini loads back into the defaults.
  IniFile back("ref.ini", ini.str() + "data = x\n");
  Demo again;
  table_of(again).load(back, "/", {});
  EXPECT_DOUBLE_EQ(again.rate, 2.5);
  EXPECT_EQ(again.mode, "fast");
}

}  // namespace
}  // namespace slam::config
