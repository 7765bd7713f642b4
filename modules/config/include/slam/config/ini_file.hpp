#pragma once
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace mrpt::config {
class CConfigFileMemory;
}

namespace slam::config {

/// The one strict reader of the project's ini files (MRPT's dialect, parsed
/// by MRPT): ';' or '#' start a comment, after a value too; a key given twice
/// in a section, a value that does not parse in full, and a key or section
/// nobody read are errors. Every error is an io::InputError naming the file,
/// the section and the key (or the --set that gave the key).
class IniFile {
 public:
  /// Reads a file; errors name it.
  static IniFile read(const std::string& path);
  /// From text; `name` labels the errors.
  IniFile(const std::string& name, const std::string& text);
  ~IniFile();
  IniFile(IniFile&&) noexcept;

  const std::string& name() const { return name_; }
  /// Sets a value (a command-line override, "--set section.key=value"):
  /// errors about that key name the --set, not the file.
  void set(const std::string& section, const std::string& key, const std::string& value);
  bool overridden(const std::string& section, const std::string& key) const;
  /// "<file>: [section] key", or "--set section.key" for an override.
  std::string where(const std::string& section, const std::string& key) const;

  bool has(const std::string& section, const std::string& key) const;
  std::vector<std::string> sections() const;
  /// The section's keys, sorted; they count as read.
  std::vector<std::string> keys(const std::string& section);
  /// The value without its comment, trimmed ("" when absent); the key counts as read.
  std::string text(const std::string& section, const std::string& key);

  [[noreturn]] void fail(const std::string& section, const std::string& key, const std::string& what) const;
  /// `text` as one finite number, integer or boolean (true/false, 1/0, yes/no, on/off).
  double number(const std::string& section, const std::string& key, const std::string& text) const;
  long long integer(const std::string& section, const std::string& key, const std::string& text) const;
  bool boolean(const std::string& section, const std::string& key, const std::string& text) const;
  /// Every section must be in `known` and each of its keys read; `hint` ends the message.
  void check_all_read(const std::set<std::string>& known, const std::string& hint = "") const;

 private:
  void check_repeated_keys(const std::string& text) const;
  std::string name_;
  std::unique_ptr<mrpt::config::CConfigFileMemory> ini_;
  std::set<std::string> read_;        // "section/key"
  std::set<std::string> overridden_;  // "section/key"
};

}  // namespace slam::config
