#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace slam::app {

/// Just enough JSON writing for the run summary: objects, arrays, numbers, strings.
class Json {
 public:
  Json& begin_object() { sep(); out_ += '{'; first_ = true; return *this; }
  Json& end_object() { out_ += '}'; first_ = false; return *this; }
  Json& begin_array() { sep(); out_ += '['; first_ = true; return *this; }
  Json& end_array() { out_ += ']'; first_ = false; return *this; }
  Json& key(const std::string& k) { sep(); quote(k); out_ += ':'; first_ = true; return *this; }
  Json& value(double v) {
    sep();
    if (!std::isfinite(v)) { out_ += "null"; return *this; }
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    out_ += b;
    return *this;
  }
  Json& value(const std::string& s) { sep(); quote(s); return *this; }
  Json& value(const char* s) { return value(std::string(s)); }
  Json& value(bool b) { sep(); out_ += b ? "true" : "false"; return *this; }
  template <typename T>
  Json& field(const std::string& k, const T& v) { key(k); return value(v); }
  Json& field(const std::string& k, const std::vector<double>& v) {
    key(k).begin_array();
    for (double x : v) value(x);
    return end_array();
  }
  /// Inserts an already-built JSON value (e.g. another Json's str()).
  Json& raw(const std::string& k, const std::string& json) {
    key(k);
    sep();
    out_ += json;
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  void sep() {
    if (!first_) out_ += ',';
    first_ = false;
  }
  void quote(const std::string& s) {
    out_ += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') { out_ += '\\'; out_ += c; }
      else if (static_cast<unsigned char>(c) < 0x20) { char b[8]; std::snprintf(b, sizeof b, "\\u%04x", c); out_ += b; }
      else out_ += c;
    }
    out_ += '"';
  }
  std::string out_;
  bool first_ = true;
};

}  // namespace slam::app
