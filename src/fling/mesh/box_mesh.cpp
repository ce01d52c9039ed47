// SPDX-License-Identifier: MIT
#include "fling/mesh/box_mesh.hpp"

#include <cstdint>

#include "fling/core/error.hpp"
#include "fling/core/limits.hpp"

namespace fling {

TetMesh box_mesh(int nx, int ny, int nz, const Vec3& size, const Vec3& origin) {
  FLING_CHECK(nx >= 2 && ny >= 2 && nz >= 2, "", "mesh/nodes", detail::concat("[", nx, ", ", ny, ", ", nz, "]"),
              "a box needs at least 2 nodes along each axis");
  FLING_CHECK((size.array() > 0).all(), "", "mesh/size", detail::concat("[", size.transpose(), "]"),
              "box size must be positive");
  const std::string shown = detail::concat("[", nx, ", ", ny, ", ", nz, "]");
  check_count(std::int64_t{nx} * ny * nz, kMaxNodes, "", "mesh/nodes", shown, "the number of nodes");
  check_count(6 * std::int64_t{nx - 1} * (ny - 1) * (nz - 1), kMaxCount, "", "mesh/nodes", shown,
              "the number of tets (6 per cell)");
  TetMesh mesh;
  mesh.rest.resize(nx * ny * nz, 3);
  auto id = [&](int i, int j, int k) { return i + nx * (j + ny * k); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        mesh.rest.row(id(i, j, k)) =
            (origin + Vec3(size.x() * i / (nx - 1), size.y() * j / (ny - 1), size.z() * k / (nz - 1))).transpose();

  // Kuhn split: the six monotone lattice paths from corner 000 to corner 111, one tet per path.
  static constexpr int kPaths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const int cells = (nx - 1) * (ny - 1) * (nz - 1);
  mesh.tets.resize(6 * cells, 4);
  int t = 0;
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i)
        for (const auto& path : kPaths) {
          int c[3] = {i, j, k};
          int v[4];
          v[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[path[s]];
            v[s + 1] = id(c[0], c[1], c[2]);
          }
          for (int s = 0; s < 4; ++s) mesh.tets(t, s) = v[s];
          ++t;
        }
  validate_tet_mesh(mesh, "box mesh");  // orients the odd-permutation paths positively, builds the boundary
  return mesh;
}

}  // namespace fling
