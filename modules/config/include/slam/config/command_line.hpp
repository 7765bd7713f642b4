#pragma once
#include <optional>
#include <string>

// CLI11 stays out of this header: only the programs' main files include it.
namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace slam::config {

/// Parses argv into `app` the one way every program of the project does.
/// Returns nullopt to go on, or the exit code to return: 0 after --help (the
/// help on stdout); 2 on a bad command line (on stderr: "<program>: <problem>"
/// naming the option, then a pointer to --help).
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

/// A problem found after parsing (options that need each other, say), told
/// the same way: prints "<program>: <what>" and the --help pointer on stderr
/// and returns 2, the exit code of a bad command line.
int command_line_error(const CLI::App& app, const std::string& what);

/// Checks an option's text before CLI11 converts it: a finite number, else
/// "--x: 'abc' is not a number".
const CLI::Validator& number();
/// A finite number > 0, else "--x: 'abc' is not a positive number".
const CLI::Validator& positive_number();
/// A whole number >= `min`, else "--x: 'abc' is not a whole number >= min".
CLI::Validator whole_number(long long min);

}  // namespace slam::config
