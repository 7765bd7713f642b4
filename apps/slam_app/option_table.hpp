#pragma once
#include <mrpt/config/CConfigFileBase.h>

#include <iosfwd>
#include <string>
#include <variant>
#include <vector>

namespace slam::app {

/// Binds ini keys to fields of the plain option structs, so options are read
/// in one place, checked (unknown keys, missing required keys, bad values),
/// and listed by --help with their defaults.
class OptionTable {
 public:
  using Target = std::variant<double*, int*, bool*, std::string*>;
  enum class Kind { Value, Path };

  struct Entry {
    std::string section, key, help;
    Target target;
    Kind kind = Kind::Value;
    bool required = false;
    std::vector<std::string> choices;  ///< allowed values for strings, empty = any
    std::string default_text;          ///< value at bind time, for --help
  };

  void add(const std::string& section, const std::string& key, Target target, const std::string& help);
  void add_path(const std::string& section, const std::string& key, std::string* target, const std::string& help,
                bool required = false);
  void add_choice(const std::string& section, const std::string& key, std::string* target,
                  std::vector<std::string> choices, const std::string& help);
  void describe_section(const std::string& section, const std::string& help);

  /// Reads every bound key present in `ini`. Keys present in `ini` but not
  /// bound are errors, as are missing required keys and unparsable values.
  /// Relative paths resolve against `base_dir` (the ini file's folder), except
  /// keys listed in `cwd_keys` ("section.key", given on the command line),
  /// which resolve against the working directory. Throws std::runtime_error
  /// whose message names `ini_name`, the section and the key, or "--set
  /// section.key" for a key given there (an empty --set value is an error).
  void load(const mrpt::config::CConfigFileBase& ini, const std::string& ini_name, const std::string& base_dir,
            const std::vector<std::string>& cwd_keys) const;

  void print_help(std::ostream& out) const;
  /// Every key as a commented ini file with its default (config/reference.ini).
  void print_ini(std::ostream& out) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
  std::vector<std::pair<std::string, std::string>> section_help_;
};

}  // namespace slam::app
