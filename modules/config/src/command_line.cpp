#include "slam/config/command_line.hpp"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

namespace slam::config {
namespace {

bool parse_finite(const std::string& s, double& v) {
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size() && std::isfinite(v) && errno != ERANGE;
}

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

}  // namespace

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::Success&) {  // an option that did its job and ends the run (slam_app --help-ini)
    return 0;
  } catch (const CLI::ParseError& e) {
    return command_line_error(app, e.what());
  }
}

int command_line_error(const CLI::App& app, const std::string& what) {
  std::cerr << app.get_name() << ": " << what << "\nRun with --help for the options.\n";
  return 2;
}

const CLI::Validator& number() {
  static const CLI::Validator v(
      [](std::string& s) {
        double d = 0;
        return parse_finite(s, d) ? std::string() : in_quotes(s) + " is not a number";
      },
      "NUMBER");
  return v;
}

const CLI::Validator& positive_number() {
  static const CLI::Validator v(
      [](std::string& s) {
        double d = 0;
        return parse_finite(s, d) && d > 0 ? std::string() : in_quotes(s) + " is not a positive number";
      },
      "NUMBER > 0");
  return v;
}

CLI::Validator whole_number(long long min) {
  return CLI::Validator(
      [min](std::string& s) {
        char* end = nullptr;
        errno = 0;
        const long long n = std::strtoll(s.c_str(), &end, 10);
        const bool ok = !s.empty() && end == s.c_str() + s.size() && errno != ERANGE && n >= min;
        return ok ? std::string() : in_quotes(s) + " is not a whole number >= " + std::to_string(min);
      },
      "INT >= " + std::to_string(min));
}

}  // namespace slam::config
