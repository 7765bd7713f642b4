#include "slam/config/option_table.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <ostream>
#include <set>
#include <sstream>

#include "slam/io/error.hpp"

namespace slam::config {
namespace {

std::string to_text(const OptionTable::Target& t) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) return *p ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return *p;
        else {
          std::ostringstream s;
          s << *p;
          return s.str();
        }
      },
      t);
}

std::string choice_list(const std::vector<std::string>& choices, const char* sep) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : sep) + c;
  return list;
}

}  // namespace

void OptionTable::Section::path(const std::string& key, std::string& field, const std::string& help, bool required) {
  Entry e(name_, key, help, &field);
  e.kind = Kind::Path;
  e.required = required;
  table_.bind(std::move(e));
}

void OptionTable::Section::choice(const std::string& key, std::string& field, std::vector<std::string> choices,
                                  const std::string& help) {
  Entry e(name_, key, help, &field);
  e.choices = std::move(choices);
  table_.bind(std::move(e));
}

OptionTable::Section OptionTable::section(const std::string& name, const std::string& help) {
  section_help_.emplace_back(name, help);
  return Section(*this, name);
}

void OptionTable::bind(Entry e) {
  e.default_text = to_text(e.target);
  entries_.push_back(std::move(e));
}

void OptionTable::load(IniFile& ini, const std::string& base_dir, const std::vector<std::string>& cwd_keys,
                       const std::string& hint) const {
  std::set<std::string> sections;
  for (const auto& e : entries_) {
    sections.insert(e.section);
    load_entry(ini, e, base_dir, cwd_keys);
  }
  ini.check_all_read(sections, hint);
}

void OptionTable::load_entry(IniFile& ini, const Entry& e, const std::string& base_dir,
                             const std::vector<std::string>& cwd_keys) const {
  const std::string raw = ini.text(e.section, e.key);
  if (raw.empty()) {
    // "--set slam.particles=" asks for something; keeping the default silently would not be it.
    if (ini.overridden(e.section, e.key))
      throw io::InputError(ini.where(e.section, e.key) + "=: empty value (leave the --set out to keep the default " +
                           (e.default_text.empty() ? std::string("\"\"") : e.default_text) + ")");
    if (e.required) ini.fail(e.section, e.key, "required key is missing");
    return;
  }
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          *p = ini.boolean(e.section, e.key, raw);
        } else if constexpr (std::is_same_v<T, double>) {
          *p = ini.number(e.section, e.key, raw);
        } else if constexpr (std::is_same_v<T, int>) {
          const long long v = ini.integer(e.section, e.key, raw);
          if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
            ini.fail(e.section, e.key, "'" + raw + "' is out of range");
          *p = static_cast<int>(v);
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          if (raw[0] == '-') ini.fail(e.section, e.key, "'" + raw + "' is out of range");
          std::size_t used = 0;
          try {
            *p = std::stoull(raw, &used);
          } catch (...) {
            used = 0;
          }
          if (used != raw.size()) ini.integer(e.section, e.key, raw);  // says what is wrong
        } else {
          if (!e.choices.empty() && std::find(e.choices.begin(), e.choices.end(), raw) == e.choices.end())
            ini.fail(e.section, e.key, "'" + raw + "' is not one of: " + choice_list(e.choices, ", "));
          *p = raw;
          if (e.kind != Kind::Path || std::filesystem::path(raw).is_absolute()) return;
          const bool from_cli = std::find(cwd_keys.begin(), cwd_keys.end(), e.section + "." + e.key) != cwd_keys.end();
          const auto base = from_cli ? std::filesystem::current_path() : std::filesystem::path(base_dir);
          *p = (base / raw).lexically_normal().string();
        }
      },
      e.target);
}

void OptionTable::print_help(std::ostream& out) const {
  std::string current;
  for (const auto& e : entries_) {
    if (e.section != current) {
      current = e.section;
      out << "\n[" << current << "]";
      for (const auto& [s, h] : section_help_)
        if (s == current) out << "  " << h;
      out << "\n";
    }
    const std::string def = e.required ? "(required)" : e.default_text.empty() ? "\"\"" : e.default_text;
    out << "  " << e.key << " = " << def << "\n      " << e.help;
    if (!e.choices.empty()) out << " One of: " << choice_list(e.choices, " ") << ".";
    out << "\n";
  }
}

void OptionTable::print_ini(std::ostream& out, const std::string& program) const {
  out << "; Every " << program << " ini key with its default value and meaning (generated by\n"
      << "; `" << program << " --help-ini`; a test keeps this file in step with the program).\n"
      << "; Keys left out of a run's ini keep these defaults.\n";
  std::string current;
  for (const auto& e : entries_) {
    if (e.section != current) {
      current = e.section;
      out << "\n[" << current << "]\n";
      for (const auto& [s, h] : section_help_)
        if (s == current) out << "; " << h << "\n";
    }
    out << "; " << e.help;
    if (!e.choices.empty()) out << " One of: " << choice_list(e.choices, " ") << ".";
    out << "\n";
    if (e.required) out << ";" << e.key << " =   (required)\n";
    else out << e.key << " = " << e.default_text << "\n";
  }
}

}  // namespace slam::config
