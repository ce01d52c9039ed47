// SPDX-License-Identifier: MIT
#include "support/energy_cases.hpp"

#include <random>

#include "fling/mesh/box_mesh.hpp"
#include "fling/physics/cable_energy.hpp"
#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/elastic_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/physics/plane_contact_energy.hpp"

namespace fling::testing {
namespace {

std::mt19937 gen(12345);
double uni(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); }
VecX uni_vec(int n, double lo, double hi) {
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = uni(lo, hi);
  return v;
}

VecX flatten(const MatX3& rows) {
  VecX x(rows.size());
  for (int i = 0; i < rows.rows(); ++i) x.segment<3>(3 * i) = rows.row(i).transpose();
  return x;
}

/// Rest positions mapped by a random affine map near `stretch`·rotation, plus per-node noise.
VecX deform(const TetMesh& mesh, double stretch, double noise) {
  const Mat3 A = stretch * Mat3::Identity() + 0.15 * Mat3::Random();
  VecX x = flatten(mesh.rest);
  for (int i = 0; i < mesh.num_nodes(); ++i) x.segment<3>(3 * i) = A * x.segment<3>(3 * i) + Vec3(0.1, -0.2, 0.3);
  return x + noise * uni_vec(static_cast<int>(x.size()), -1, 1);
}

}  // namespace

std::vector<EnergyCase> all_energy_cases() {
  gen.seed(12345);
  std::vector<EnergyCase> cases;
  const double mu = 21149, kappa = 98696;  // the paper's rod (Table I)

  {
    const TetMesh box = box_mesh(3, 2, 2, Vec3(0.2, 0.05, 0.05));
    cases.push_back({"elastic_stretched", std::make_shared<ElasticEnergy>(box, mu, kappa), deform(box, 1.2, 2e-3), VecX()});
    cases.push_back({"elastic_compressed", std::make_shared<ElasticEnergy>(box, mu, kappa), deform(box, 0.7, 1e-3), VecX()});
  }
  {
    // A near-flat but valid tet (height 1e-3 of its width), deformed.
    TetMesh flat;
    flat.rest.resize(4, 3);
    flat.rest << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1e-3;
    flat.tets.resize(1, 4);
    flat.tets << 0, 1, 2, 3;
    VecX x = flatten(flat.rest);
    x += 1e-5 * uni_vec(12, -1, 1);
    cases.push_back({"elastic_near_flat", std::make_shared<ElasticEnergy>(flat, 1.0, 5.0), x, VecX(), 1e-9});
  }
  {
    VecX masses = uni_vec(5, 0.1, 1.0);
    cases.push_back({"gravity", std::make_shared<GravityEnergy>(masses, Vec3(0.3, -0.1, -9.81)), uni_vec(15, -1, 1), VecX()});
  }
  {
    // Nodes spread over the three regions of the penalty (free, cubic transition, quadratic), none within
    // the finite-difference step of a switch.
    ContactPlane plane;
    plane.normal = Vec3(0.2, -0.1, 1.0).normalized();
    plane.offset = 0.05;
    plane.stiffness = 3e3;
    plane.transition = 1e-2;
    const double depths[] = {-0.02, -1e-4, 1e-4, 0.004, 0.0095, 0.0105, 0.03};
    VecX x(3 * std::size(depths));
    std::vector<int> nodes;
    for (size_t i = 0; i < std::size(depths); ++i) {
      Vec3 tangent = Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1));
      tangent -= tangent.dot(plane.normal) * plane.normal;
      x.segment<3>(3 * i) = (plane.offset - depths[i]) * plane.normal + tangent;
      nodes.push_back(static_cast<int>(i));
    }
    cases.push_back({"contact_all_regions", std::make_shared<PlaneContactEnergy>(plane, nodes), x, VecX()});
  }
  {
    std::vector<Coupling> c = {{0, 1, 50.0}, {2, 0, 1e3}, {3, 1, 7.0}};
    cases.push_back({"coupling", std::make_shared<CouplingEnergy>(c), uni_vec(12, -1, 1), uni_vec(6, -1, 1)});
  }
  {
    // Cables: taut, slack, and just either side of the rest length.
    std::vector<Cable> cables;
    VecX x(12), a(12);
    const double stretch[] = {0.05, -0.1, 1e-4, -1e-4};
    for (int i = 0; i < 4; ++i) {
      const Vec3 dir = Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized();
      const double L = uni(0.2, 0.5);
      a.segment<3>(3 * i) = uni_vec(3, -1, 1);
      x.segment<3>(3 * i) = a.segment<3>(3 * i) + (L + stretch[i]) * dir;
      cables.push_back({i, i, L, uni(1e2, 1e4)});
    }
    cases.push_back({"cable_taut_slack_switching", std::make_shared<CableEnergy>(cables), x, a});
  }
  {
    // Smooth (C³) cables: stretches inside the transition δ = 0.02, beyond it, and slack.
    std::vector<Cable> cables;
    VecX x(12), a(12);
    const double stretch[] = {0.005, 0.013, 0.05, -0.01};
    for (int i = 0; i < 4; ++i) {
      const Vec3 dir = Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized();
      const double L = uni(0.2, 0.5);
      a.segment<3>(3 * i) = uni_vec(3, -1, 1);
      x.segment<3>(3 * i) = a.segment<3>(3 * i) + (L + stretch[i]) * dir;
      cables.push_back({i, i, L, uni(1e2, 1e4), 0.02});
    }
    cases.push_back({"cable_smooth_transition", std::make_shared<CableEnergy>(cables), x, a});
  }
  {
    // Cables sharing an anchor and a node (their contributions add up), all taut.
    const std::vector<Cable> cables = {{0, 0, 0.3, 2e3}, {1, 0, 0.25, 5e2}, {2, 0, 0.4, 1e3}, {2, 1, 0.2, 3e3}};
    auto direction = [] { return Vec3(uni(-1, 1), uni(-1, 1), uni(-1, 1)).normalized(); };
    VecX a(6), x(9);
    a.head<3>() = uni_vec(3, -1, 1);
    for (int i = 0; i < 3; ++i) x.segment<3>(3 * i) = a.head<3>() + 0.6 * direction();
    a.tail<3>() = x.segment<3>(6) + 0.35 * direction();
    cases.push_back({"cable_shared_anchor_and_node", std::make_shared<CableEnergy>(cables), x, a});
  }
  return cases;
}

MatX dense_hessian(const EnergyTerm& term, const VecX& x, const VecX& anchors, HessianMode mode) {
  std::vector<SparseEntry> pattern;
  term.hessian_pattern(pattern);
  std::vector<double> values(pattern.size());
  term.hessian_values(x, anchors, mode, values.data());
  MatX H = MatX::Zero(x.size(), x.size());
  for (size_t e = 0; e < pattern.size(); ++e) H(pattern[e].row, pattern[e].col) += values[e];
  return H;
}

MatX dense_hessian_directional(const EnergyTerm& term, const VecX& x, const VecX& anchors, const VecX& v) {
  std::vector<SparseEntry> pattern;
  term.hessian_pattern(pattern);
  std::vector<double> values(pattern.size());
  term.hessian_directional_values(x, anchors, v, values.data());
  MatX T = MatX::Zero(x.size(), x.size());
  for (size_t e = 0; e < pattern.size(); ++e) T(pattern[e].row, pattern[e].col) += values[e];
  return T;
}

MatX dense_anchor_jacobian(const EnergyTerm& term, const VecX& x, const VecX& anchors) {
  std::vector<SparseEntry> pattern;
  term.anchor_jacobian_pattern(pattern);
  std::vector<double> values(pattern.size());
  term.anchor_jacobian_values(x, anchors, values.data());
  MatX A = MatX::Zero(x.size(), anchors.size());
  for (size_t e = 0; e < pattern.size(); ++e) A(pattern[e].row, pattern[e].col) += values[e];
  return A;
}

}  // namespace fling::testing
