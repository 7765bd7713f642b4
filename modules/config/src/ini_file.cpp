#include "slam/config/ini_file.hpp"

#include <mrpt/config/CConfigFileMemory.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "slam/io/error.hpp"

namespace slam::config {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

}  // namespace

IniFile IniFile::read(const std::string& path) {
  if (std::filesystem::is_directory(path)) io::fail(path, "is a directory, not an ini file");
  std::ifstream in(path);
  if (!in) io::fail(path, "ini file not found or unreadable");
  std::stringstream text;
  text << in.rdbuf();
  return IniFile(path, text.str());
}

IniFile::IniFile(const std::string& name, const std::string& text)
    : name_(name), ini_(std::make_unique<mrpt::config::CConfigFileMemory>()) {
  check_repeated_keys(text);
  try {
    ini_->setContent(text);
  } catch (const std::exception& e) {
    io::fail(name_, std::string("cannot parse the ini: ") + e.what());
  }
}

IniFile::~IniFile() = default;
IniFile::IniFile(IniFile&&) noexcept = default;

void IniFile::set(const std::string& section, const std::string& key, const std::string& value) {
  ini_->write(section, key, value);
  overridden_.insert(section + "/" + key);
}

bool IniFile::overridden(const std::string& section, const std::string& key) const {
  return overridden_.count(section + "/" + key) > 0;
}

std::string IniFile::where(const std::string& section, const std::string& key) const {
  return overridden(section, key) ? "--set " + section + "." + key : name_ + ": [" + section + "] " + key;
}

bool IniFile::has(const std::string& section, const std::string& key) const { return ini_->keyExists(section, key); }

std::vector<std::string> IniFile::sections() const {
  std::vector<std::string> s;
  ini_->getAllSections(s);
  return s;
}

std::vector<std::string> IniFile::keys(const std::string& section) {
  std::vector<std::string> k;
  if (ini_->sectionExists(section)) ini_->getAllKeys(section, k);
  std::sort(k.begin(), k.end());
  for (const auto& key : k) read_.insert(section + "/" + key);
  return k;
}

std::string IniFile::text(const std::string& section, const std::string& key) {
  read_.insert(section + "/" + key);
  if (!has(section, key)) return "";
  std::string v = ini_->read_string(section, key, "", false);
  const auto comment = v.find_first_of(";#");
  if (comment != std::string::npos) v.resize(comment);
  return trim(v);
}

void IniFile::fail(const std::string& section, const std::string& key, const std::string& what) const {
  throw io::InputError(where(section, key) + ": " + what);
}

double IniFile::number(const std::string& section, const std::string& key, const std::string& text) const {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || used != text.size()) fail(section, key, "expected a number, got '" + text + "'");
  if (!std::isfinite(v)) fail(section, key, "expected a finite number, got '" + text + "'");
  return v;
}

long long IniFile::integer(const std::string& section, const std::string& key, const std::string& text) const {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (...) {
    used = 0;
  }
  if (text.empty() || used != text.size()) fail(section, key, "expected an integer, got '" + text + "'");
  return v;
}

bool IniFile::boolean(const std::string& section, const std::string& key, const std::string& text) const {
  std::string v = text;
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  fail(section, key, "expected true or false, got '" + text + "'");
}

void IniFile::check_all_read(const std::set<std::string>& known, const std::string& hint) const {
  for (const auto& s : sections()) {
    if (s.empty()) continue;
    std::vector<std::string> k;
    ini_->getAllKeys(s, k);
    if (!known.count(s)) io::fail(name_, "unknown section [" + s + "]" + hint);
    for (const auto& key : k)
      if (!read_.count(s + "/" + key)) fail(s, key, "unknown key" + hint);
  }
}

// MRPT keeps the last of repeated keys silently; a repeat is almost always a
// copy-paste slip, so say so.
void IniFile::check_repeated_keys(const std::string& text) const {
  std::istringstream in(text);
  std::string line, section;
  std::set<std::string> seen;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line);
    if (line.empty() || line[0] == ';' || line[0] == '#' || line[0] == '@' || line.rfind("//", 0) == 0) continue;
    if (line[0] == '[') {
      section = trim(line.substr(1, line.find(']') - 1));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trim(line.substr(0, eq));
    if (!seen.insert(section + "/" + key).second)
      io::fail(name_, "line " + std::to_string(n) + ": [" + section + "] " + key + ": key given twice");
  }
}

}  // namespace slam::config
