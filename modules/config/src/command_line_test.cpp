#include "slam/config/command_line.hpp"

#include <CLI/CLI.hpp>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

struct Parsed {
  std::optional<int> code;
  double x = 0;
  int n = 1;
  std::string out, err;
};

// A tool with a number --x and a whole number --n >= 1, given `args`.
Parsed parse(std::vector<std::string> args) {
  Parsed p;
  CLI::App app{"a test tool", "tool"};
  app.add_option("--x", p.x, "a number")->check(slam::config::number());
  app.add_option("--n", p.n, "a count")->check(slam::config::whole_number(1));
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  p.code = slam::config::parse_command_line(app, static_cast<int>(argv.size()), argv.data());
  p.out = testing::internal::GetCapturedStdout();
  p.err = testing::internal::GetCapturedStderr();
  return p;
}

}  // namespace

TEST(CommandLine, GoesOnWithGoodArguments) {
  const auto p = parse({"--x", "-1.5e-3", "--n", "4"});
  EXPECT_FALSE(p.code.has_value()) << p.err;
  EXPECT_EQ(p.x, -1.5e-3);
  EXPECT_EQ(p.n, 4);
}

TEST(CommandLine, HelpGoesToStdoutWithExitZero) {
  const auto p = parse({"--help"});
  ASSERT_TRUE(p.code.has_value());
  EXPECT_EQ(*p.code, 0);
  EXPECT_NE(p.out.find("--x"), std::string::npos) << p.out;
  EXPECT_TRUE(p.err.empty()) << p.err;
}

TEST(CommandLine, BadArgumentsNameTheOptionAndExitTwo) {
  for (const auto& [args, message] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--x", "abc"}, "tool: --x: 'abc' is not a number"},
           {{"--x", "inf"}, "tool: --x: 'inf' is not a number"},
           {{"--n", "0"}, "tool: --n: '0' is not a whole number >= 1"},
           {{"--n", "2.5"}, "tool: --n: '2.5' is not a whole number >= 1"},
           {{"--bogus"}, "tool: "},
           {{"--x"}, "tool: "}}) {
    const auto p = parse(args);
    ASSERT_TRUE(p.code.has_value()) << args[0];
    EXPECT_EQ(*p.code, 2) << args[0];
    EXPECT_NE(p.err.find(message), std::string::npos) << p.err;
    EXPECT_NE(p.err.find("--help"), std::string::npos) << p.err;
  }
}
