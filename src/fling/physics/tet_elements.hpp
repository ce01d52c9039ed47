// SPDX-License-Identifier: MIT
#pragma once
/// A mesh's tetrahedra in the system's node numbering, with their rest data: what every per-element term
/// (the elastic energy, both material dampings) loops over, and the one layout of their 12×12 blocks.
#include <array>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/physics/energy_term.hpp"
#include "fling/physics/neo_hookean.hpp"

namespace fling {

struct TetElements {
  /// Throws InputError naming mesh/tets[t] for a tet without positive rest volume.
  /// @param node_offset index of the mesh's node 0 in the system
  TetElements(const TetMesh& mesh, int node_offset);

  int size() const { return static_cast<int>(nodes.size()); }
  /// Tet t's corners in x (3 × 4, one column per corner).
  Eigen::Matrix<double, 3, 4> corners(const VecX& x, int t) const {
    Eigen::Matrix<double, 3, 4> X;
    for (int k = 0; k < 4; ++k) X.col(k) = x.segment<3>(3 * nodes[static_cast<size_t>(t)][k]);
    return X;
  }
  /// out += scale · f, f's column k the force on corner k.
  void scatter(int t, const Eigen::Matrix<double, 3, 4>& f, double scale, VecX& out) const {
    for (int k = 0; k < 4; ++k) out.segment<3>(3 * nodes[static_cast<size_t>(t)][k]) += scale * f.col(k);
  }
  /// Appends every tet's 12×12 block of entries, column-major, corner by corner (x0, y0, z0, x1, …): the
  /// order in which the terms write their per-tet matrices.
  void append_block_pattern(std::vector<SparseEntry>& entries) const;

  std::vector<std::array<int, 4>> nodes;  ///< system node indices
  std::vector<TetRest> rest;
};

}  // namespace fling
