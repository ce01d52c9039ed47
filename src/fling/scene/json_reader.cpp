// SPDX-License-Identifier: MIT
#include "fling/scene/json_reader.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "fling/core/input_file.hpp"
#include "fling/scene/json_structure.hpp"

namespace fling::scene_detail {

std::string show(const json& value) {
  // Invalid UTF-8 in a string would make dump() throw: replace it. Depth is bounded by check_json_structure.
  std::string s = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

bool fits_int(const json& v, int& out) {
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) return false;
    out = static_cast<int>(u);
    return true;
  }
  if (!v.is_number_integer()) return false;
  const auto i = v.get<std::int64_t>();
  if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) return false;
  out = static_cast<int>(i);
  return true;
}

json parse_json_file(const std::string& path, const std::string& what) {
  return parse_json_text(read_input_file(path, what, kMaxTextInputBytes), path);
}

json parse_json_text(const std::string& text, const std::string& name) {
  check_json_structure(text, name);
  try {
    return json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    // nlohmann reports the byte offset; turn it into a line number.
    size_t line = 1;
    for (size_t i = 0; i < std::min(text.size(), static_cast<size_t>(e.byte)); ++i) line += text[i] == '\n';
    throw InputError(name, "", "", "JSON syntax error at line " + std::to_string(line) + ": " + e.what());
  } catch (const json::exception& e) {  // e.g. out_of_range for a number the structure scan let through
    throw InputError(name, "", "", std::string("JSON error: ") + e.what());
  }
}


JsonObject::JsonObject(const json& value, std::string file, std::string pointer)
    : value_(value), file_(std::move(file)), pointer_(std::move(pointer)) {
  if (!value_.is_object())
    throw InputError(file_, pointer_.empty() ? "/" : pointer_, show(value_), "expected a JSON object");
}

InputError JsonObject::error(const std::string& key, const std::string& message) const {
  return InputError(file_, field(key), has(key) ? show(value_.at(key)) : "", message);
}

bool JsonObject::has(const std::string& key) const { return value_.contains(key); }

const json& JsonObject::require(const std::string& key) const {
  if (!has(key)) throw InputError(file_, field(key), "", "required field is missing");
  read_.insert(key);
  return value_.at(key);
}

const json& JsonObject::raw(const std::string& key) const { return require(key); }

JsonObject JsonObject::object(const std::string& key) const { return JsonObject(require(key), file_, field(key)); }

std::vector<JsonObject> JsonObject::array_of_objects(const std::string& key) const {
  const json& a = require(key);
  if (!a.is_array()) throw error(key, "expected an array of objects");
  std::vector<JsonObject> out;
  for (size_t i = 0; i < a.size(); ++i) out.emplace_back(a[i], file_, field(key) + "/" + std::to_string(i));
  return out;
}

double JsonObject::number(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) throw error(key, "expected a finite number");
  return v.get<double>();
}
double JsonObject::number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }

double JsonObject::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0)) throw error(key, "must be positive");
  return v;
}
double JsonObject::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

int JsonObject::integer(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_number_integer()) throw error(key, "expected an integer");
  int out = 0;
  if (!fits_int(v, out)) throw error(key, "integer out of range (at most 2147483647 in magnitude)");
  return out;
}
int JsonObject::integer(const std::string& key, int fallback) const { return has(key) ? integer(key) : fallback; }

bool JsonObject::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const json& v = require(key);
  if (!v.is_boolean()) throw error(key, "expected true or false");
  return v.get<bool>();
}

std::string JsonObject::string(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_string()) throw error(key, "expected a string");
  return v.get<std::string>();
}
std::string JsonObject::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::vector<double> JsonObject::numbers(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_array()) throw error(key, "expected an array of numbers");
  std::vector<double> out;
  for (const auto& e : v) {
    if (!e.is_number() || !std::isfinite(e.get<double>())) throw error(key, "expected an array of finite numbers");
    out.push_back(e.get<double>());
  }
  return out;
}

std::vector<int> JsonObject::integers(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_array()) throw error(key, "expected an array of integers");
  std::vector<int> out;
  for (const auto& e : v) {
    if (!e.is_number_integer()) throw error(key, "expected an array of integers");
    int i = 0;
    if (!fits_int(e, i)) throw error(key, "integer out of range (at most 2147483647 in magnitude)");
    out.push_back(i);
  }
  return out;
}

std::vector<std::string> JsonObject::strings(const std::string& key) const {
  const json& v = require(key);
  if (!v.is_array()) throw error(key, "expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string()) throw error(key, "expected an array of strings");
    out.push_back(e.get<std::string>());
  }
  return out;
}

Vec3 JsonObject::vec3(const std::string& key) const {
  const std::vector<double> v = numbers(key);
  if (v.size() != 3) throw error(key, "expected 3 numbers [x, y, z]");
  return Vec3(v[0], v[1], v[2]);
}
Vec3 JsonObject::vec3(const std::string& key, const Vec3& fallback) const { return has(key) ? vec3(key) : fallback; }

void JsonObject::finish() const {
  for (const auto& [key, v] : value_.items())
    if (!read_.count(key) && key != "comment" && key.rfind("_", 0) != 0)
      throw InputError(file_, field(key), show(v), "unknown field (a typo? see docs/scenes.md)");
}

}  // namespace fling::scene_detail
