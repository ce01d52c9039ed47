// SPDX-License-Identifier: MIT
#pragma once
// The benchmark problem: the paper's rod (Table I material, 1.6 m × 0.1 m × 0.1 m) meshed at several
// resolutions, under gravity, with its x = 0 end coupled to anchors that follow a smooth path, so every
// step needs a few Newton iterations. Shared by bench_physics and bench_step; header-only so each
// benchmark stays one translation unit (tests/support builds the same system but pulls in GoogleTest).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "fling/mesh/box_mesh.hpp"
#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/elastic_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/physics/mechanical_system.hpp"

namespace fling::bench {

/// Grid resolution of a bar (nodes along x, y, z).
struct BarSize {
  int nx, ny, nz;
  int nodes() const { return nx * ny * nz; }
  /// "17x2x2/68nodes" — used in benchmark names.
  std::string label() const {
    std::string s = std::to_string(nx);
    for (const int n : {ny, nz}) s.append("x").append(std::to_string(n));
    return s.append("/").append(std::to_string(nodes())).append("nodes");
  }
};

inline constexpr BarSize kRod68{17, 2, 2};      // the paper's rod
inline constexpr BarSize kBar1k{41, 5, 5};      // 1025 nodes
inline constexpr BarSize kBar5k{51, 10, 10};    // 5100 nodes
inline constexpr BarSize kBar10k{101, 10, 10};  // 10100 nodes

inline constexpr double kTimeStep = 0.025;  // s
inline constexpr int kRolloutSteps = 40;    // 1 s

struct ClampedBar {
  BarSize size;
  TetMesh mesh;
  std::vector<int> clamped;  ///< nodes at x = 0, anchor j for clamped[j]
  MechanicalSystem system;
  VecX x0;            ///< rest state (#nodes·3)
  VecX rest_anchors;  ///< anchors at the clamped nodes' rest positions

  explicit ClampedBar(BarSize s) : size(s), mesh(box_mesh(s.nx, s.ny, s.nz, Vec3(1.6, 0.1, 0.1))) {
    const double density = 34.722, mu = 21149, kappa = 98696, clamp_weight = 1e4;  // Table I rod
    x0.resize(3 * mesh.num_nodes());
    for (int i = 0; i < mesh.num_nodes(); ++i) {
      x0.segment<3>(3 * i) = mesh.rest.row(i).transpose();
      if (mesh.rest(i, 0) <= 1e-12) clamped.push_back(i);
    }
    system.node_mass = lumped_node_masses(mesh, density);
    system.terms.push_back(std::make_shared<ElasticEnergy>(mesh, mu, kappa));
    system.terms.push_back(std::make_shared<GravityEnergy>(system.node_mass, Vec3(0, 0, -9.81)));
    std::vector<Coupling> couplings;
    for (size_t j = 0; j < clamped.size(); ++j) couplings.push_back({clamped[j], static_cast<int>(j), clamp_weight});
    system.terms.push_back(std::make_shared<CouplingEnergy>(couplings));
    system.num_anchors = static_cast<int>(clamped.size());
    rest_anchors.resize(3 * clamped.size());
    for (size_t j = 0; j < clamped.size(); ++j) rest_anchors.segment<3>(3 * j) = x0.segment<3>(3 * clamped[j]);
  }

  /// Anchors of steps 0 … steps−1 (anchors[i] at t = (i+1)h): the clamped end rises 0.2 m and swings
  /// 0.1 m sideways along s(t) = (1 − cos(πt/T))/2 with T = 1 s, a path with zero velocity at both ends.
  std::vector<VecX> anchor_path(int steps, double h) const {
    std::vector<VecX> path(steps, rest_anchors);
    const double pi = std::acos(-1.0);
    for (int i = 0; i < steps; ++i) {
      const double s = 0.5 * (1.0 - std::cos(pi * std::min(1.0, (i + 1) * h / 1.0)));
      const Vec3 offset(0.0, 0.1 * s, 0.2 * s);
      for (size_t j = 0; j < clamped.size(); ++j) path[i].segment<3>(3 * j) += offset;
    }
    return path;
  }
};

}  // namespace fling::bench
