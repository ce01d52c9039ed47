// SPDX-License-Identifier: MIT
#pragma once
/// A linear tetrahedral mesh: a plain struct, algorithms are free functions on it (libigl style).
#include <Eigen/Core>
#include <string>

#include "fling/core/types.hpp"

namespace fling {

using Tets = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;
using Faces = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TetMesh {
  MatX3 rest;      ///< #nodes×3 rest positions, m
  Tets tets;       ///< #tets×4 node indices, positively oriented (det[x1−x0, x2−x0, x3−x0] > 0)
  Faces boundary;  ///< #faces×3 boundary triangles, outward-facing (for drawing)

  int num_nodes() const { return static_cast<int>(rest.rows()); }
  int num_tets() const { return static_cast<int>(tets.rows()); }
};

/// Signed volume of tet t at positions `x` (#nodes×3); positive when the tet is positively oriented.
double tet_volume(const MatX3& x, const Tets& tets, int t);

/// Shape quality of tet t at positions `x`: 6√2·|volume| / (longest edge)³, 1 for the regular tet, towards 0 for
/// flat ones (slivers, needles, caps).
double tet_quality(const MatX3& x, const Tets& tets, int t);

/// The smallest tet_quality of the mesh's rest shape (1 without tets); its tet in `*worst` when given.
double worst_tet_quality(const TetMesh& mesh, int* worst = nullptr);

/// Below this quality a tet is rejected as degenerate: flat to within ~1e-6 of its size, its deformation
/// gradient is dominated by round-off. Poor tets above it are accepted (a mesh generator's output may have
/// some); `fling check` warns below kPoorTetQuality.
inline constexpr double kMinTetQuality = 1e-6;
inline constexpr double kPoorTetQuality = 1e-2;

/// Checks indices, volumes, degenerate (kMinTetQuality) and repeated tets; throws InputError naming `source`
/// and the first bad tet. Tets with negative volume are reordered to positive orientation when
/// `fix_orientation` (file loaders do this; zero-volume tets are always an error).
void validate_tet_mesh(TetMesh& mesh, const std::string& source, bool fix_orientation = true);

/// Triangles that belong to exactly one tet, oriented outwards.
Faces boundary_faces(const Tets& tets);

/// Lumped mass per node (#nodes): each tet gives a quarter of density × volume to each of its nodes. kg.
VecX lumped_node_masses(const TetMesh& mesh, double density);

}  // namespace fling
