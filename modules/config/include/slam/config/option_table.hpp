#pragma once
#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "slam/config/ini_file.hpp"

namespace slam::config {

/// Binds ini keys to the fields of plain option structs. Each struct
/// declares its keys once, beside itself, in a `declare_options(keys, o)`
/// template: key, field (whose initialiser is the default) and one line of
/// doc. That one declaration gives the ini binding (load), --help and
/// config/reference.ini (print_help, print_ini).
class OptionTable {
 public:
  using Target = std::variant<double*, int*, std::uint64_t*, bool*, std::string*>;
  enum class Kind { Value, Path };

  struct Entry {
    Entry(std::string s, std::string k, std::string h, Target t)
        : section(std::move(s)), key(std::move(k)), help(std::move(h)), target(t) {}
    std::string section, key, help;
    Target target;
    Kind kind = Kind::Value;
    bool required = false;
    std::vector<std::string> choices;  ///< allowed values of a string, empty = any
    std::string default_text;          ///< the value when bound, for --help
  };

  /// What declare_options templates call: the keys of one ini section.
  class Section {
   public:
    Section(OptionTable& table, std::string name) : table_(table), name_(std::move(name)) {}
    template <class T>
    void add(const std::string& key, T& field, const std::string& help) {
      table_.bind(Entry(name_, key, help, &field));
    }
    /// A file or folder: relative paths resolve against the ini's folder.
    void path(const std::string& key, std::string& field, const std::string& help, bool required = false);
    void choice(const std::string& key, std::string& field, std::vector<std::string> choices, const std::string& help);

   private:
    OptionTable& table_;
    std::string name_;
  };

  /// Starts a section; its keys follow in the order they are added.
  Section section(const std::string& name, const std::string& help);
  /// A section holding the keys an options struct declares (its declare_options).
  template <class Options>
  void add_section(const std::string& name, const std::string& help, Options& options) {
    Section s = section(name, help);
    declare_options(s, options);
  }

  /// Reads every bound key present in `ini`; unknown sections and keys,
  /// missing required keys and values that do not parse are errors
  /// (io::InputError naming the file, section and key). Relative paths
  /// resolve against `base_dir` (the ini file's folder), except keys listed
  /// in `cwd_keys` ("section.key", given on the command line), which resolve
  /// against the working directory.
  void load(IniFile& ini, const std::string& base_dir, const std::vector<std::string>& cwd_keys,
            const std::string& hint = "") const;

  void print_help(std::ostream& out) const;
  /// Every key as a commented ini file with its default (config/reference.ini).
  void print_ini(std::ostream& out, const std::string& program) const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  void bind(Entry e);
  void load_entry(IniFile& ini, const Entry& e, const std::string& base_dir,
                  const std::vector<std::string>& cwd_keys) const;
  std::vector<Entry> entries_;
  std::vector<std::pair<std::string, std::string>> section_help_;
};

}  // namespace slam::config
