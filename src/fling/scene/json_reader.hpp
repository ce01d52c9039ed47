// SPDX-License-Identifier: MIT
#pragma once
/// Reading a JSON object field by field with errors that name the file, the JSON pointer of the field and
/// the offending value; unknown keys are errors (a typo never becomes a silent default). Internal to scene/.
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fling/core/error.hpp"
#include "fling/core/types.hpp"

namespace fling::scene_detail {

using nlohmann::json;

class JsonObject {
 public:
  /// @param pointer JSON pointer of this object, e.g. "/object/mesh"
  JsonObject(const json& value, std::string file, std::string pointer);

  bool has(const std::string& key) const;
  const json& raw(const std::string& key) const;  ///< requires has(key); marks the key as read
  JsonObject object(const std::string& key) const;
  std::vector<JsonObject> array_of_objects(const std::string& key) const;

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const;
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  int integer(const std::string& key) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  Vec3 vec3(const std::string& key) const;
  Vec3 vec3(const std::string& key, const Vec3& fallback) const;
  std::vector<double> numbers(const std::string& key) const;
  std::vector<int> integers(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;

  /// Throws for every key present but never read.
  void finish() const;

  InputError error(const std::string& key, const std::string& message) const;
  std::string field(const std::string& key) const { return pointer_ + "/" + key; }
  const std::string& file() const { return file_; }
  const std::string& pointer() const { return pointer_; }
  const json& value() const { return value_; }

 private:
  const json& require(const std::string& key) const;
  const json& value_;
  std::string file_, pointer_;
  mutable std::set<std::string> read_;
};

/// Short rendering of a JSON value for error messages.
std::string show(const json& value);

/// Whether `v` is an integer that fits an int; then sets `out`.
bool fits_int(const json& v, int& out);

/// Parses JSON text (comments allowed) after check_json_structure; every error is an InputError naming `name`
/// and, where the parser reports one, the line.
json parse_json_text(const std::string& text, const std::string& name);

/// parse_json_text of a file read by read_input_file (a regular file of at most kMaxTextInputBytes); `what`
/// names the kind of file in its errors.
json parse_json_file(const std::string& path, const std::string& what = "JSON file");

}  // namespace fling::scene_detail
