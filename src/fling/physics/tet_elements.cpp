// SPDX-License-Identifier: MIT
#include "fling/physics/tet_elements.hpp"

#include "fling/core/error.hpp"

namespace fling {

TetElements::TetElements(const TetMesh& mesh, int node_offset) {
  nodes.resize(static_cast<size_t>(mesh.num_tets()));
  rest.resize(static_cast<size_t>(mesh.num_tets()));
  for (int t = 0; t < mesh.num_tets(); ++t) {
    Vec3 c[4];
    for (int k = 0; k < 4; ++k) {
      nodes[static_cast<size_t>(t)][k] = mesh.tets(t, k) + node_offset;
      c[k] = mesh.rest.row(mesh.tets(t, k)).transpose();
    }
    TetRest& r = rest[static_cast<size_t>(t)];
    r = make_tet_rest(c[0], c[1], c[2], c[3]);
    FLING_CHECK(r.volume > 0, "", detail::concat("mesh/tets[", t, "]"), detail::concat("volume ", r.volume),
                "tetrahedron must have positive rest volume");
  }
}

void TetElements::append_block_pattern(std::vector<SparseEntry>& entries) const {
  entries.reserve(entries.size() + 144 * nodes.size());
  for (const auto& tet : nodes)
    for (int b = 0; b < 4; ++b)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) entries.push_back({3 * tet[a] + i, 3 * tet[b] + j});
}

}  // namespace fling
