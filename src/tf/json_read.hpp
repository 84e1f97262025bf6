// SPDX-License-Identifier: MIT
#pragma once
// Private to src/tf/: strict reading of JSON values with JSON-path errors, so a bad
// document fails with "tfs[1].widgets[0].half[1]: expected a number" and a typo with
// "tfs[0].colur: unknown member" (docs/TF_FORMAT.md, "Errors").
#include <initializer_list>
#include <string>
#include <string_view>

#include "document_json.hpp"
#include "volsig/error.hpp"

namespace volsig::tf::detail {

inline std::string member_path(const std::string& path, std::string_view key) {
  if (path.empty()) return std::string(key);
  std::string out = path;
  out += '.';
  out += key;
  return out;
}
inline std::string index_path(const std::string& path, std::size_t i) {
  std::string out = path;
  out += '[';
  out += std::to_string(i);
  out += ']';
  return out;
}

inline double as_number(const json& j, const std::string& path) {
  if (!j.is_number()) throw Error({}, path, "expected a number");
  return j.get<double>();
}
// Colour and opacity channels are floats in the model (Rgba).
inline float as_float(const json& j, const std::string& path) {
  return static_cast<float>(as_number(j, path));
}
inline std::string as_string(const json& j, const std::string& path) {
  if (!j.is_string()) throw Error({}, path, "expected a string");
  return j.get<std::string>();
}
inline const json& as_array(const json& j, const std::string& path) {
  if (!j.is_array()) throw Error({}, path, "expected an array");
  return j;
}
// An array of exactly n numbers (a point [x, r, g, b], a widget centre, …); `what`
// describes it for the error ("[x, a]", "2 numbers (one per axis)").
inline const json& as_tuple(const json& j, const std::string& path, std::size_t n,
                            const std::string& what) {
  if (!j.is_array() || j.size() != n) throw Error({}, path, "expected " + what);
  return j;
}

// A JSON object being read: members by name, with the object's path for errors.
class Obj {
 public:
  Obj(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) throw Error({}, path_.empty() ? "document" : path_, "expected an object");
  }
  // Rejects the first member (in document order) not among `known`.
  void only(std::initializer_list<std::string_view> known) const {
    for (const auto& item : j_.items()) {
      bool ok = false;
      for (std::string_view k : known) ok = ok || item.key() == k;
      if (!ok) throw Error({}, at(item.key()), "unknown member");
    }
  }
  const json* find(std::string_view key) const {
    const auto it = j_.find(std::string(key));
    return it == j_.end() ? nullptr : &*it;
  }
  const json& need(std::string_view key) const {
    const json* v = find(key);
    if (v == nullptr) throw Error({}, at(key), "missing");
    return *v;
  }
  std::string at(std::string_view key) const { return member_path(path_, key); }
  const std::string& path() const { return path_; }

  double number(std::string_view key) const { return as_number(need(key), at(key)); }
  double number_or(std::string_view key, double fallback) const {
    const json* v = find(key);
    return v == nullptr ? fallback : as_number(*v, at(key));
  }
  float channel(std::string_view key) const { return as_float(need(key), at(key)); }
  std::string string(std::string_view key) const { return as_string(need(key), at(key)); }
  std::string string_or(std::string_view key, std::string fallback) const {
    const json* v = find(key);
    return v == nullptr ? fallback : as_string(*v, at(key));
  }
  const json& array(std::string_view key) const { return as_array(need(key), at(key)); }

 private:
  const json& j_;
  std::string path_;
};

}  // namespace volsig::tf::detail
