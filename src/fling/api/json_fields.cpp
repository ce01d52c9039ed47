// SPDX-License-Identifier: MIT
#include "fling/api/json_fields.hpp"

#include <vector>

namespace fling {

using nlohmann::json;

json matrix_json(const MatX& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row(static_cast<size_t>(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[static_cast<size_t>(j)] = m(i, j);
    rows.push_back(row);
  }
  return rows;
}

json vector_json(const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

MatX matrix_of(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_array()) throw InputError(file, field, "", "expected an array of rows");
  MatX m;
  for (size_t i = 0; i < j.size(); ++i) {
    std::vector<double> row;
    try {
      row = j[i].get<std::vector<double>>();
    } catch (const json::exception&) {
      throw InputError(file, field + "/" + std::to_string(i), j[i].dump().substr(0, 80), "expected a row of numbers");
    }
    if (i == 0) m.resize(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(row.size()));
    if (static_cast<Eigen::Index>(row.size()) != m.cols())
      throw InputError(file, field + "/" + std::to_string(i), std::to_string(row.size()), "rows differ in length");
    for (size_t c = 0; c < row.size(); ++c) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = row[c];
  }
  return m;
}

VecX vector_of(const json& j, const std::string& file, const std::string& field) {
  std::vector<double> v;
  try {
    v = j.get<std::vector<double>>();
  } catch (const json::exception&) {
    throw InputError(file, field, j.dump().substr(0, 80), "expected an array of numbers");
  }
  return Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace fling
