// SPDX-License-Identifier: MIT
#pragma once
/// Motion-capture markers on the object: points given in the rest configuration, each embedded in the tet
/// that contains it by barycentric coordinates (so it moves with the linear FEM interpolation), or a node.
/// A marker's position is linear in the state: p = Σ_a β_a x_{n_a}.
#include <array>
#include <string>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"

namespace fling {

struct Marker {
  std::string name;
  std::array<int, 4> nodes{0, 0, 0, 0};   ///< the containing tet's nodes (a node marker: its node, weight 1)
  std::array<double, 4> weights{1, 0, 0, 0};  ///< barycentric coordinates, Σ = 1
};

/// What a markers file asks for: a rest-configuration point or a node.
struct MarkerSpec {
  std::string name;
  Vec3 rest = Vec3::Zero();  ///< m
  int node = -1;             ///< ≥ 0: the marker is this node
};

/// Reads a markers CSV: header `name,x,y,z` (rest-configuration points, m) or `name,node` (node indices).
/// Throws InputError naming the file and the row for a malformed line.
std::vector<MarkerSpec> read_markers_csv(const std::string& path);

/// Embeds each marker in the mesh: the tet with the largest smallest barycentric coordinate (≥ −tolerance,
/// tolerance 1e-9 relative to the tet's size, so points on faces are inside). Throws InputError naming
/// `source` and the marker for a point outside the mesh or a node out of range.
std::vector<Marker> locate_markers(const TetMesh& mesh, const std::vector<MarkerSpec>& specs, const std::string& source);

/// Marker positions at state x (#nodes·3): #markers·3, m.
VecX marker_positions(const std::vector<Marker>& markers, const VecX& x);

}  // namespace fling
