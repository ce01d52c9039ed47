// SPDX-License-Identifier: MIT
#include "fling/ident/markers.hpp"

#include <Eigen/LU>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {

std::vector<MarkerSpec> read_markers_csv(const std::string& path) {
  const std::string text = read_input_file(path, "markers file", kMaxTextInputBytes);
  const std::vector<CsvLine> lines = csv_lines(text);
  FLING_CHECK(!lines.empty(), path, "", "", "no markers in the file");
  const std::vector<std::string_view> header = csv_fields(lines.front().text);
  const bool points = header == std::vector<std::string_view>{"name", "x", "y", "z"};
  const bool nodes = header == std::vector<std::string_view>{"name", "node"};
  FLING_CHECK(points || nodes, path, "header", std::string(lines.front().text),
              "expected the header name,x,y,z or name,node");
  std::vector<MarkerSpec> out;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::string line(lines[k].text);
    const std::vector<std::string_view> cells = csv_fields(lines[k].text);
    const std::string item = detail::concat("line ", lines[k].number);
    FLING_CHECK(cells.size() == header.size(), path, item, shown_token(line), "expected ", header.size(), " cells");
    MarkerSpec m;
    m.name = std::string(cells[0]);
    FLING_CHECK(!m.name.empty(), path, item, line, "a marker needs a name");
    for (const MarkerSpec& other : out) FLING_CHECK(other.name != m.name, path, item, m.name, "marker named twice");
    if (points) {
      for (int c = 0; c < 3; ++c) m.rest[c] = csv_number(cells[1 + c], path, item + " (" + m.name + ")");
    } else {
      const double node = csv_number(cells[1], path, item + " (" + m.name + ")");
      FLING_CHECK(node >= 0 && node == std::floor(node), path, item + " (" + m.name + ")", std::string(cells[1]),
                  "a node index must be a non-negative integer");
      m.node = static_cast<int>(node);
    }
    out.push_back(m);
  }
  FLING_CHECK(!out.empty(), path, "", "", "no markers in the file");
  return out;
}

std::vector<Marker> locate_markers(const TetMesh& mesh, const std::vector<MarkerSpec>& specs, const std::string& source) {
  std::vector<Marker> out;
  for (const MarkerSpec& s : specs) {
    Marker m;
    m.name = s.name;
    if (s.node >= 0) {
      FLING_CHECK(s.node < mesh.num_nodes(), source, "marker " + s.name, std::to_string(s.node),
                  "node index out of range [0, ", mesh.num_nodes(), ")");
      m.nodes = {s.node, s.node, s.node, s.node};
      m.weights = {1, 0, 0, 0};
      out.push_back(m);
      continue;
    }
    double best = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < mesh.num_tets(); ++t) {
      const Vec3 x0 = mesh.rest.row(mesh.tets(t, 0)).transpose();
      Mat3 E;
      for (int k = 0; k < 3; ++k) E.col(k) = mesh.rest.row(mesh.tets(t, k + 1)).transpose() - x0;
      const Vec3 l = E.partialPivLu().solve(s.rest - x0);
      const double l0 = 1.0 - l.sum();
      const double smallest = std::min(l0, l.minCoeff());
      if (smallest > best) {
        best = smallest;
        for (int k = 0; k < 4; ++k) m.nodes[k] = mesh.tets(t, k);
        m.weights = {l0, l[0], l[1], l[2]};
      }
    }
    FLING_CHECK(best >= -1e-9, source, "marker " + s.name,
                detail::concat("(", s.rest.x(), ", ", s.rest.y(), ", ", s.rest.z(), ")"),
                "outside the object's rest mesh (markers are given in the rest configuration)");
    out.push_back(m);
  }
  return out;
}

VecX marker_positions(const std::vector<Marker>& markers, const VecX& x) {
  VecX p = VecX::Zero(3 * static_cast<Eigen::Index>(markers.size()));
  for (size_t j = 0; j < markers.size(); ++j)
    for (int a = 0; a < 4; ++a)
      if (markers[j].weights[a] != 0.0) p.segment<3>(3 * j) += markers[j].weights[a] * x.segment<3>(3 * markers[j].nodes[a]);
  return p;
}

}  // namespace fling
