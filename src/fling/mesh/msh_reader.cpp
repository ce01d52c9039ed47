// SPDX-License-Identifier: MIT
#include "fling/mesh/msh_reader.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/mesh/loader_support.hpp"
#include "fling/mesh/msh_sections.hpp"

namespace fling {
namespace {

using detail::concat;
using detail::LineReader;
using detail::MshContent;
using detail::MshNode;
using detail::shown;

std::string describe_ignored(const std::map<long long, long long>& ignored) {
  if (ignored.empty()) return "the file has no elements";
  std::string s = "found only element types";
  for (const auto& [type, count] : ignored)
    s += concat(" ", type, " (", count, count == 1 ? " element)" : " elements)");
  return s;
}

/// Tags → contiguous indices in ascending tag order, then the mesh of the nodes that tets use.
TetMesh resolve(const MshContent& c, const std::string& path) {
  std::vector<size_t> order(c.nodes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return c.nodes[a].tag < c.nodes[b].tag; });
  std::vector<long long> tags;
  std::vector<Vec3> points;
  tags.reserve(order.size());
  points.reserve(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    const MshNode& node = c.nodes[order[i]];
    if (i > 0 && node.tag == tags.back()) {
      const MshNode& first = c.nodes[order[i - 1]];
      throw InputError(path, concat("$Nodes line ", std::max(first.line, node.line)), std::to_string(node.tag),
                       concat("duplicate node tag (also on line ", std::min(first.line, node.line), ")"));
    }
    tags.push_back(node.tag);
    points.push_back(node.x);
  }

  std::vector<std::array<int, 4>> tets(c.tets.size());
  std::vector<std::string> fields(c.tets.size());
  for (size_t t = 0; t < c.tets.size(); ++t) {
    fields[t] = concat("$Elements line ", c.tets[t].line);
    for (int k = 0; k < 4; ++k) {
      const long long tag = c.tets[t].tags[k];
      const auto it = std::lower_bound(tags.begin(), tags.end(), tag);
      FLING_CHECK(it != tags.end() && *it == tag, path, fields[t], std::to_string(tag),
                  "node tag is not defined in $Nodes");
      tets[t][k] = static_cast<int>(it - tags.begin());
    }
  }
  TetMesh mesh = detail::assemble_used_nodes(points, tets);
  detail::validate_loaded_mesh(mesh, path, fields);
  return mesh;
}

}  // namespace

TetMesh read_msh(const std::string& path) {
  return read_msh_text(read_input_file(path, "mesh file", kMaxMeshInputBytes), path);
}

TetMesh read_msh_text(std::string text, const std::string& path) {
  LineReader in(std::move(text), path, '\0');
  MshContent c;
  std::string line;
  while (in.next(line)) {
    const std::string where = concat("line ", in.line_number());
    FLING_CHECK(c.major != 0 || line == "$MeshFormat", path, where, shown(line),
                "not a Gmsh ASCII mesh: expected $MeshFormat first");
    FLING_CHECK(line[0] == '$', path, where, shown(line), "expected a section header such as $Elements");
    if (line == "$MeshFormat") {
      detail::read_msh_format(in, c);
    } else if (line == "$Nodes") {
      FLING_CHECK(!c.has_nodes, path, where, line, "second $Nodes section");
      c.has_nodes = true;
      detail::read_msh_nodes(in, c);
    } else if (line == "$Elements") {
      FLING_CHECK(!c.has_elements, path, where, line, "second $Elements section");
      c.has_elements = true;
      detail::read_msh_elements(in, c);
    } else {
      detail::skip_msh_section(in, line);  // $PhysicalNames, $Entities, $NodeData, …: not needed for a tet mesh
    }
  }
  FLING_CHECK(c.major != 0, path, "$MeshFormat", "", "missing section (empty file?)");
  FLING_CHECK(c.has_nodes, path, "$Nodes", "", "missing section");
  FLING_CHECK(c.has_elements, path, "$Elements", "", "missing section");
  FLING_CHECK(!c.tets.empty(), path, "$Elements", "",
              "no 4-node tetrahedra (element type 4): ", describe_ignored(c.ignored));
  return resolve(c, path);
}

}  // namespace fling
