// SPDX-License-Identifier: MIT
#pragma once
/// Reading and writing the numbers of fling's own JSON files (checkpoints, corrector states, measurements):
/// matrices as arrays of rows, vectors as arrays, every field read with an InputError naming the file and the
/// field's JSON pointer when it is missing or malformed. Doubles round-trip bit for bit.
#include <nlohmann/json.hpp>
#include <string>

#include "fling/core/error.hpp"
#include "fling/core/types.hpp"

namespace fling {

nlohmann::json matrix_json(const MatX& m);
nlohmann::json vector_json(const VecX& v);
/// An array of equally long rows of numbers.
MatX matrix_of(const nlohmann::json& j, const std::string& file, const std::string& field);
/// An array of numbers.
VecX vector_of(const nlohmann::json& j, const std::string& file, const std::string& field);

/// j[key] as T; InputError naming the file and the field `where/key` otherwise.
template <class T>
T get(const nlohmann::json& j, const std::string& key, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, where + "/" + key, "", "missing");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, where + "/" + key, j.at(key).dump().substr(0, 80), std::string("malformed: ") + e.what());
  }
}

}  // namespace fling
