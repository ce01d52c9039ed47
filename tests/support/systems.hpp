// SPDX-License-Identifier: MIT
#pragma once
/// Small mechanical systems built directly in C++ for the solver and validation tests.
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/physics/mechanical_system.hpp"

namespace fling::testing {

VecX flatten(const MatX3& rows);

struct ElasticBodySpec {
  double density = 34.722, mu = 21149, kappa = 98696;  // the paper's rod (Table I)
  Vec3 gravity = Vec3(0, 0, -9.81);
  std::vector<int> clamped;    ///< nodes coupled to fixed anchors at their rest positions
  double clamp_weight = 1e4;   ///< w of Eq. 3, N/m
};

/// Elastic + gravity (+ coupling of `clamped` nodes to anchors at their rest positions, anchor j for the
/// j-th clamped node). The anchors vector to use is `rest_anchors(mesh, spec)`.
MechanicalSystem elastic_body(const TetMesh& mesh, const ElasticBodySpec& spec);
VecX rest_anchors(const TetMesh& mesh, const ElasticBodySpec& spec);

/// Nodes with rest x-coordinate ≤ min x + tolerance (one end of a bar along x).
std::vector<int> nodes_at_min_x(const TetMesh& mesh);

/// max over the common steps k of ‖a[k] − b[k]‖∞: how far two rollouts' states part.
double largest_state_difference(const std::vector<VecX>& a, const std::vector<VecX>& b);

}  // namespace fling::testing
