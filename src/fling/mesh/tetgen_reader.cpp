// SPDX-License-Identifier: MIT
#include "fling/mesh/tetgen_reader.hpp"

#include <array>
#include <vector>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/core/limits.hpp"
#include "fling/mesh/loader_support.hpp"

namespace fling {
namespace {

using detail::concat;
using detail::LineReader;
using detail::parse_integer;
using detail::parse_real;
using detail::shown;
using detail::split_tokens;
using Tokens = std::vector<std::string_view>;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string at(const LineReader& in, const char* part) { return concat(part, " line ", in.line_number()); }

/// The next line of `part`; throws when the file ends first.
std::string record(LineReader& in, const char* part, const std::string& expecting) {
  std::string line;
  if (!in.next(line))
    throw InputError(in.path(), at(in, part), "",
                     concat("file ends while expecting ", expecting, " (truncated file?)"));
  return line;
}

/// Header value `i`, or `fallback` when the header stops earlier (TetGen's own reader allows that).
long long header_value(const Tokens& tok, size_t i, long long fallback, const LineReader& in, const char* what) {
  if (i >= tok.size()) return fallback;
  const long long v = parse_integer(tok[i], in.path(), at(in, "header"), what);
  FLING_CHECK(v >= 0, in.path(), at(in, "header"), std::string(tok[i]), what, " must not be negative");
  return v;
}

void expect_no_more(LineReader& in, const char* part, long long declared) {
  std::string line;
  FLING_CHECK(!in.next(line), in.path(), at(in, part), shown(line), "more lines than the ", declared,
              " the header declares");
}

struct Points {
  std::vector<Vec3> x;
  long long first = 0;  // number of the first point: 0 or 1
};

Points read_node_file(std::string text, const std::string& path) {
  LineReader in(std::move(text), path, '#');
  const std::string header = record(in, "header", "the header '#points dimension #attributes #markers'");
  const Tokens head = split_tokens(header);
  FLING_CHECK(head.size() <= 4, in.path(), at(in, "header"), shown(header),
              "expected '#points dimension #attributes #boundary-markers'");
  const long long n = header_value(head, 0, 0, in, "the number of points");
  const long long dim = header_value(head, 1, 3, in, "the dimension");
  const long long attributes = header_value(head, 2, 0, in, "the number of attributes");
  check_count(attributes, kMaxCount, in.path(), at(in, "header"), std::to_string(attributes),
              "the number of attributes");  // so that the column count below cannot overflow
  const long long markers = header_value(head, 3, 0, in, "the number of boundary markers");
  FLING_CHECK(n > 0, in.path(), at(in, "header"), std::to_string(n),
              "no points (a .node file that leaves the points to a .poly file is not supported)");
  FLING_CHECK(dim == 3, in.path(), at(in, "header"), std::to_string(dim), "dimension must be 3");
  FLING_CHECK(markers <= 1, in.path(), at(in, "header"), std::to_string(markers),
              "the number of boundary markers must be 0 or 1");

  // A header count is checked before it sizes anything: it must fit an int, and the file must be able to hold
  // that many lines (so a header of 1e9 points fails here, not in an allocation).
  check_count(n, kMaxNodes, in.path(), at(in, "header"), std::to_string(n), "the number of points");
  FLING_CHECK(static_cast<std::size_t>(n) <= in.size() / 8, in.path(), at(in, "header"), std::to_string(n),
              "more points than the file's ", in.size(), " bytes can hold (truncated file or a wrong header?)");
  Points p;
  p.x.reserve(static_cast<size_t>(n));
  const size_t columns = 4 + static_cast<size_t>(attributes + markers);
  for (long long i = 0; i < n; ++i) {
    const std::string line = record(in, "nodes", concat("point ", i + 1, " of ", n));
    const Tokens tok = split_tokens(line);
    FLING_CHECK(tok.size() == columns, in.path(), at(in, "nodes"), std::to_string(tok.size()) + " values", "expected ",
                columns, " values: index x y z, ", attributes, " attributes, ", markers, " boundary markers");
    const long long number = parse_integer(tok[0], in.path(), at(in, "nodes"), "a point number");
    if (i == 0) {
      FLING_CHECK(number == 0 || number == 1, in.path(), at(in, "nodes"), std::string(tok[0]),
                  "the first point must be numbered 0 or 1");
      p.first = number;
    }
    FLING_CHECK(number == p.first + i, in.path(), at(in, "nodes"), std::string(tok[0]),
                "points must be numbered consecutively: expected ", p.first + i);
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = parse_real(tok[1 + k], in.path(), at(in, "nodes"), "a coordinate");
    for (size_t k = 4; k < 4 + static_cast<size_t>(attributes); ++k)
      parse_real(tok[k], in.path(), at(in, "nodes"), "an attribute");
    if (markers == 1) parse_integer(tok.back(), in.path(), at(in, "nodes"), "an integer boundary marker");
    p.x.push_back(x);
  }
  expect_no_more(in, "nodes", n);
  return p;
}

struct Tetrahedra {
  std::vector<std::array<int, 4>> tets;  // 0-based indices into the .node points
  std::vector<std::string> fields;       // "tetrahedra line N" of each tet
};

Tetrahedra read_ele_file(std::string text, const std::string& path, const Points& points,
                         const std::string& node_path) {
  LineReader in(std::move(text), path, '#');
  const std::string header = record(in, "header", "the header '#tetrahedra nodes-per-tetrahedron #attributes'");
  const Tokens head = split_tokens(header);
  FLING_CHECK(head.size() <= 3, in.path(), at(in, "header"), shown(header),
              "expected '#tetrahedra nodes-per-tetrahedron #attributes'");
  const long long n = header_value(head, 0, 0, in, "the number of tetrahedra");
  const long long per_tet = header_value(head, 1, 4, in, "the number of nodes per tetrahedron");
  const long long attributes = header_value(head, 2, 0, in, "the number of attributes");
  check_count(attributes, kMaxCount, in.path(), at(in, "header"), std::to_string(attributes),
              "the number of attributes");
  FLING_CHECK(per_tet != 10, in.path(), at(in, "header"), "10 nodes per tetrahedron",
              "10-node (quadratic) tetrahedra are not supported; mesh with linear tetrahedra (tetgen without -o2)");
  FLING_CHECK(per_tet == 4, in.path(), at(in, "header"), std::to_string(per_tet), "nodes per tetrahedron must be 4");
  FLING_CHECK(n > 0, in.path(), at(in, "header"), "0", "no tetrahedra");
  check_count(n, kMaxCount, in.path(), at(in, "header"), std::to_string(n), "the number of tetrahedra");
  FLING_CHECK(static_cast<std::size_t>(n) <= in.size() / 10, in.path(), at(in, "header"), std::to_string(n),
              "more tetrahedra than the file's ", in.size(), " bytes can hold (truncated file or a wrong header?)");

  const long long first = points.first;
  const long long last = first + static_cast<long long>(points.x.size()) - 1;
  const size_t columns = 5 + static_cast<size_t>(attributes);
  Tetrahedra out;
  for (long long i = 0; i < n; ++i) {
    const std::string line = record(in, "tetrahedra", concat("tetrahedron ", i + 1, " of ", n));
    const Tokens tok = split_tokens(line);
    const std::string field = at(in, "tetrahedra");
    FLING_CHECK(tok.size() == columns, path, field, std::to_string(tok.size()) + " values", "expected ", columns,
                " values: index, 4 nodes, ", attributes, " attributes");
    parse_integer(tok[0], path, field, "a tetrahedron number");
    std::array<int, 4> tet{};
    for (int k = 0; k < 4; ++k) {
      const long long v = parse_integer(tok[1 + k], path, field, "a point number");
      FLING_CHECK(v >= first && v <= last, path, field, std::to_string(v), "point number out of range [", first, ", ",
                  last, "] of ", node_path);
      tet[k] = static_cast<int>(v - first);
    }
    for (size_t k = 5; k < columns; ++k) parse_real(tok[k], path, field, "an attribute");
    out.tets.push_back(tet);
    out.fields.push_back(field);
  }
  expect_no_more(in, "tetrahedra", n);
  return out;
}

}  // namespace

TetMesh read_tetgen(const std::string& path) {
  std::string base = path;
  if (ends_with(base, ".node"))
    base.resize(base.size() - 5);
  else if (ends_with(base, ".ele"))
    base.resize(base.size() - 4);
  const std::string node_path = base + ".node";
  const std::string ele_path = base + ".ele";
  for (const std::string& file : {node_path, ele_path}) {
    const std::string problem = input_file_problem(file);
    FLING_CHECK(problem.empty(), file, "", "", "file ", problem, " (a TetGen mesh needs both ", node_path, " and ",
                ele_path, ")");
  }
  return read_tetgen_text(read_input_file(node_path, "mesh file", kMaxMeshInputBytes),
                          read_input_file(ele_path, "mesh file", kMaxMeshInputBytes), node_path, ele_path);
}

TetMesh read_tetgen_text(std::string node_text, std::string ele_text, const std::string& node_path,
                         const std::string& ele_path) {
  const Points points = read_node_file(std::move(node_text), node_path);
  Tetrahedra tetrahedra = read_ele_file(std::move(ele_text), ele_path, points, node_path);
  TetMesh mesh = detail::assemble_used_nodes(points.x, tetrahedra.tets);
  detail::validate_loaded_mesh(mesh, ele_path, tetrahedra.fields);
  return mesh;
}

}  // namespace fling
