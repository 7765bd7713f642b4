#include "option_table.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace slam::app {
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

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

}  // namespace

void OptionTable::add(const std::string& section, const std::string& key, Target target, const std::string& help) {
  entries_.push_back({section, key, help, target, Kind::Value, false, {}, to_text(target)});
}

void OptionTable::add_path(const std::string& section, const std::string& key, std::string* target,
                           const std::string& help, bool required) {
  entries_.push_back({section, key, help, target, Kind::Path, required, {}, *target});
}

void OptionTable::add_choice(const std::string& section, const std::string& key, std::string* target,
                             std::vector<std::string> choices, const std::string& help) {
  entries_.push_back({section, key, help, target, Kind::Value, false, std::move(choices), *target});
}

void OptionTable::describe_section(const std::string& section, const std::string& help) {
  section_help_.emplace_back(section, help);
}

void OptionTable::load(const mrpt::config::CConfigFileBase& ini, const std::string& ini_name,
                       const std::string& base_dir, const std::vector<std::string>& cwd_keys) const {
  // A key given with --set is blamed on --set, not on the ini file.
  auto from_cli = [&](const std::string& s, const std::string& k) {
    return std::find(cwd_keys.begin(), cwd_keys.end(), s + "." + k) != cwd_keys.end();
  };
  auto where = [&](const std::string& s, const std::string& k) {
    return from_cli(s, k) ? "--set " + s + "." + k : ini_name + ": [" + s + "] " + k;
  };
  std::vector<std::string> sections;
  ini.getAllSections(sections);
  for (const auto& s : sections) {
    std::vector<std::string> keys;
    ini.getAllKeys(s, keys);
    for (const auto& k : keys) {
      const bool known = std::any_of(entries_.begin(), entries_.end(),
                                     [&](const Entry& e) { return e.section == s && e.key == k; });
      if (!known) throw std::runtime_error(where(s, k) + ": unknown key (see slam_app --help)");
    }
  }
  for (const auto& e : entries_) {
    const std::string raw = trim(ini.read_string(e.section, e.key, "", false));
    if (raw.empty()) {
      // "--set slam.particles=" asks for something; keeping the default silently would not be it.
      if (from_cli(e.section, e.key))
        throw std::runtime_error(where(e.section, e.key) + "=: empty value (leave the --set out to keep the default " +
                                 (e.default_text.empty() ? std::string("\"\"") : e.default_text) + ")");
      if (e.required) throw std::runtime_error(where(e.section, e.key) + ": required key is missing");
      continue;
    }
    const std::string w = where(e.section, e.key);
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, bool>) {
            std::string v = raw;
            std::transform(v.begin(), v.end(), v.begin(), ::tolower);
            if (v == "true" || v == "1" || v == "yes" || v == "on") *p = true;
            else if (v == "false" || v == "0" || v == "no" || v == "off") *p = false;
            else throw std::runtime_error(w + ": expected true or false, got '" + raw + "'");
          } else if constexpr (std::is_same_v<T, std::string>) {
            if (!e.choices.empty() && std::find(e.choices.begin(), e.choices.end(), raw) == e.choices.end()) {
              std::string list;
              for (const auto& c : e.choices) list += (list.empty() ? "" : ", ") + c;
              throw std::runtime_error(w + ": '" + raw + "' is not one of: " + list);
            }
            *p = raw;
            if (e.kind == Kind::Path) {
              const std::filesystem::path path(raw);
              if (path.is_relative())
                *p = (from_cli(e.section, e.key) ? std::filesystem::current_path() / path
                                                 : std::filesystem::path(base_dir) / path)
                         .lexically_normal()
                         .string();
            }
          } else {
            std::istringstream ss(raw);
            T v{};
            ss >> v;
            std::string rest;
            if (ss.fail() || (ss >> rest)) throw std::runtime_error(w + ": expected a number, got '" + raw + "'");
            if constexpr (std::is_floating_point_v<T>) {
              if (!std::isfinite(v)) throw std::runtime_error(w + ": expected a finite number, got '" + raw + "'");
            }
            *p = v;
          }
        },
        e.target);
  }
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
    std::string def = e.required ? "(required)" : e.default_text.empty() ? "\"\"" : e.default_text;
    out << "  " << e.key << " = " << def << "\n      " << e.help;
    if (!e.choices.empty()) {
      out << " One of:";
      for (const auto& c : e.choices) out << " " << c;
      out << ".";
    }
    out << "\n";
  }
}

void OptionTable::print_ini(std::ostream& out) const {
  out << "; Every slam_app ini key with its default value and meaning (generated by\n"
         "; `slam_app --help-ini`; a test keeps this file in step with the program).\n"
         "; Keys left out of a run's ini keep these defaults.\n";
  std::string current;
  for (const auto& e : entries_) {
    if (e.section != current) {
      current = e.section;
      out << "\n[" << current << "]\n";
      for (const auto& [s, h] : section_help_)
        if (s == current) out << "; " << h << "\n";
    }
    out << "; " << e.help;
    if (!e.choices.empty()) {
      out << " One of:";
      for (const auto& c : e.choices) out << " " << c;
      out << ".";
    }
    out << "\n";
    if (e.required) out << ";" << e.key << " =   (required)\n";
    else out << e.key << " = " << e.default_text << "\n";
  }
}

}  // namespace slam::app
