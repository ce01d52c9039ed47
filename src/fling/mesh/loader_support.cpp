// SPDX-License-Identifier: MIT
#include "fling/mesh/loader_support.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"

namespace fling::detail {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

}  // namespace

LineReader::LineReader(const std::string& path, char comment)
    : LineReader(read_input_file(path, "mesh file", kMaxMeshInputBytes), path, comment) {}

LineReader::LineReader(std::string text, const std::string& path, char comment)
    : path_(path), size_(text.size()), in_(std::move(text)), comment_(comment) {}

bool LineReader::next(std::string& line) {
  std::string raw;
  while (std::getline(in_, raw)) {
    ++line_number_;
    std::string_view view(raw);
    if (comment_ != '\0') view = view.substr(0, view.find(comment_));
    view = trim(view);
    if (!view.empty()) {
      line.assign(view);
      return true;
    }
  }
  return false;
}

std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::string shown(std::string_view text) {
  std::string s;
  for (char c : text.substr(0, 40)) s += (c >= 32 && c < 127) ? c : '?';
  if (text.size() > 40) s += "...";
  return s;
}

long long parse_integer(std::string_view token, const std::string& file, const std::string& field,
                        std::string_view what) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  FLING_CHECK(ec == std::errc() && end == digits.data() + digits.size() && !digits.empty(), file, field, shown(token),
              "expected ", what);
  return value;
}

double parse_real(std::string_view token, const std::string& file, const std::string& field, std::string_view what) {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  FLING_CHECK(ec == std::errc() && end == digits.data() + digits.size() && !digits.empty() && std::isfinite(value),
              file, field, shown(token), "expected ", what, " (a finite number)");
  return value;
}

TetMesh assemble_used_nodes(const std::vector<Vec3>& points, const std::vector<std::array<int, 4>>& tets) {
  std::vector<int> new_index(points.size(), -1);
  for (const auto& tet : tets)
    for (int v : tet) new_index[v] = 0;
  int n = 0;
  for (int& k : new_index)
    if (k == 0) k = n++;

  TetMesh mesh;
  mesh.rest.resize(n, 3);
  for (size_t i = 0; i < points.size(); ++i)
    if (new_index[i] >= 0) mesh.rest.row(new_index[i]) = points[i].transpose();
  mesh.tets.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int k = 0; k < 4; ++k) mesh.tets(static_cast<Eigen::Index>(t), k) = new_index[tets[t][k]];
  return mesh;
}

void validate_loaded_mesh(TetMesh& mesh, const std::string& file, const std::vector<std::string>& tet_fields) {
  try {
    validate_tet_mesh(mesh, file);
  } catch (const InputError& e) {
    // validate_tet_mesh names a bad tet "tets[t]"; point at the line it came from instead.
    int t = -1;
    char close = '\0';
    if (std::sscanf(e.field().c_str(), "tets[%d%c", &t, &close) == 2 && close == ']' && t >= 0 &&
        t < static_cast<int>(tet_fields.size())) {
      // A message that names another tet ("the same 4 nodes as tets[u]") names its line too.
      std::string message = e.message();
      const size_t at = message.find("tets[");
      int u = -1;
      if (at != std::string::npos && std::sscanf(message.c_str() + at, "tets[%d%c", &u, &close) == 2 &&
          close == ']' && u >= 0 && u < static_cast<int>(tet_fields.size()))
        message.replace(at, message.find(']', at) + 1 - at, tet_fields[u]);
      throw InputError(e.file(), tet_fields[t], e.value(), message);
    }
    throw;
  }
}

}  // namespace fling::detail
