// SPDX-License-Identifier: MIT
#include "fling/mesh/tet_mesh.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "fling/core/error.hpp"

namespace fling {

double tet_volume(const MatX3& x, const Tets& tets, int t) {
  const Vec3 x0 = x.row(tets(t, 0)).transpose();
  Mat3 D;
  for (int k = 0; k < 3; ++k) D.col(k) = x.row(tets(t, k + 1)).transpose() - x0;
  return D.determinant() / 6.0;
}

double tet_quality(const MatX3& x, const Tets& tets, int t) {
  double longest = 0.0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (x.row(tets(t, a)) - x.row(tets(t, b))).norm());
  if (!(longest > 0)) return 0.0;
  return 6.0 * std::sqrt(2.0) * std::abs(tet_volume(x, tets, t)) / (longest * longest * longest);
}

double worst_tet_quality(const TetMesh& mesh, int* worst) {
  double q = 1.0;
  int w = -1;
  for (int t = 0; t < mesh.num_tets(); ++t) {
    const double qt = tet_quality(mesh.rest, mesh.tets, t);
    if (w < 0 || qt < q) {
      q = qt;
      w = t;
    }
  }
  if (worst) *worst = w;
  return q;
}

void validate_tet_mesh(TetMesh& mesh, const std::string& source, bool fix_orientation) {
  const int n = mesh.num_nodes();
  FLING_CHECK(mesh.rest.allFinite(), source, "nodes", "", "node positions must be finite");
  double max_extent = 0.0;
  if (n > 0) max_extent = (mesh.rest.colwise().maxCoeff() - mesh.rest.colwise().minCoeff()).maxCoeff();
  // A tet is degenerate when its volume is negligible against the mesh's scale (relative, so units don't matter).
  const double volume_floor = 1e-14 * max_extent * max_extent * max_extent;
  for (int t = 0; t < mesh.num_tets(); ++t) {
    for (int k = 0; k < 4; ++k) {
      const int v = mesh.tets(t, k);
      FLING_CHECK(v >= 0 && v < n, source, detail::concat("tets[", t, "]"), std::to_string(v),
                  "node index out of range [0, ", n, ")");
    }
    double vol = tet_volume(mesh.rest, mesh.tets, t);
    FLING_CHECK(std::abs(vol) > volume_floor, source, detail::concat("tets[", t, "]"), detail::concat("volume ", vol),
                "tetrahedron has zero volume");
    // Flat against its own size (a sliver, needle or cap): its deformation gradient would be round-off.
    const double q = tet_quality(mesh.rest, mesh.tets, t);
    FLING_CHECK(q >= kMinTetQuality, source, detail::concat("tets[", t, "]"), detail::concat("quality ", q),
                "tetrahedron is degenerate (a sliver: volume ", std::abs(vol), ", ", q,
                " of a regular tet's with its longest edge; at least ", kMinTetQuality, " is needed)");
    if (vol < 0) {
      FLING_CHECK(fix_orientation, source, detail::concat("tets[", t, "]"), detail::concat("volume ", vol),
                  "tetrahedron is inverted (negative volume)");
      std::swap(mesh.tets(t, 2), mesh.tets(t, 3));
    }
  }
  // The same tet twice would add its mass and stiffness twice, silently.
  std::map<std::array<int, 4>, int> seen;
  for (int t = 0; t < mesh.num_tets(); ++t) {
    std::array<int, 4> key{mesh.tets(t, 0), mesh.tets(t, 1), mesh.tets(t, 2), mesh.tets(t, 3)};
    std::sort(key.begin(), key.end());
    const auto [it, inserted] = seen.emplace(key, t);
    FLING_CHECK(inserted, source, detail::concat("tets[", t, "]"),
                detail::concat("[", key[0], ", ", key[1], ", ", key[2], ", ", key[3], "]"),
                "tetrahedron listed twice (the same 4 nodes as tets[", it->second, "])");
  }
  if (mesh.boundary.rows() == 0 && mesh.num_tets() > 0) mesh.boundary = boundary_faces(mesh.tets);
}

Faces boundary_faces(const Tets& tets) {
  // Faces of a positively oriented tet (0,1,2,3), each wound so its normal points away from the opposite node.
  static constexpr int kFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> count;  // sorted face -> (count, oriented)
  for (int t = 0; t < tets.rows(); ++t) {
    for (const auto& f : kFaces) {
      std::array<int, 3> oriented{tets(t, f[0]), tets(t, f[1]), tets(t, f[2])};
      std::array<int, 3> key = oriented;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = count.try_emplace(key, 0, oriented);
      ++it->second.first;
    }
  }
  std::vector<std::array<int, 3>> faces;
  for (const auto& [key, value] : count)
    if (value.first == 1) faces.push_back(value.second);
  Faces out(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out(static_cast<Eigen::Index>(i), k) = faces[i][k];
  return out;
}

VecX lumped_node_masses(const TetMesh& mesh, double density) {
  VecX m = VecX::Zero(mesh.num_nodes());
  for (int t = 0; t < mesh.num_tets(); ++t) {
    const double quarter = 0.25 * density * std::abs(tet_volume(mesh.rest, mesh.tets, t));
    for (int k = 0; k < 4; ++k) m[mesh.tets(t, k)] += quarter;
  }
  return m;
}

}  // namespace fling
