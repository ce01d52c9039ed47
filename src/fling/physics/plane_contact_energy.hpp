// SPDX-License-Identifier: MIT
#pragma once
/// Soft one-sided contact of nodes with a plane (table, ground), as a penalty on penetration depth
/// p = max(0, d − n·x) (n the unit normal pointing out of the solid side, d the offset, n·x = d on the plane):
///
///   e(p) = k δ² (s⁴/4 − s⁵/10), s = p/δ,              for 0 ≤ p ≤ δ,
///   e(p) = 0.15 k δ² + k δ/2 (p − δ) + k/2 (p − δ)²   for p > δ,
///
/// so e'' = k·smoothstep(p/δ) = k (3s² − 2s³) inside the transition depth δ, k beyond: the energy is C³, and
/// beyond δ exactly the quadratic penalty k/2 p² shifted. k (N/m) is the stiffness per node.
/// Why C³ and not C²: a step's solution x(u) has x'' through e''', so the optimizer's objective O(u) has a
/// continuous Hessian (what Newton's local convergence needs) only if e''' is continuous. With the former
/// cubic start (e''' = k/δ inside, 0 outside) O's Hessian jumped wherever a node crossed p = 0 or p = δ in
/// some step.
#include <vector>

#include "fling/physics/energy_term.hpp"

namespace fling {

struct ContactPlane {
  Vec3 normal = Vec3::UnitZ();  ///< unit, pointing to the free side
  double offset = 0.0;          ///< the plane is {x : normal·x = offset}, m
  double stiffness = 1e4;       ///< k, N/m per node
  double transition = 1e-3;     ///< δ, m
};

/// The penalty e(p) and its first three derivatives w.r.t. p (all continuous; e'''' is bounded).
struct PenaltyValue {
  double e, de, d2e, d3e;
};
PenaltyValue contact_penalty(double p, double stiffness, double transition);

class PlaneContactEnergy final : public EnergyTerm {
 public:
  /// @param nodes the system node indices that may touch the plane
  PlaneContactEnergy(const ContactPlane& plane, std::vector<int> nodes);

  std::string_view name() const override { return "contact"; }
  double value(const VecX& x, const VecX& anchors) const override;
  void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  void hessian_pattern(std::vector<SparseEntry>& entries) const override;
  void hessian_values(const VecX& x, const VecX& anchors, HessianMode mode, double* out) const override;
  /// Per node, e'''(p) (−n·v) n nᵀ (∂p/∂x = −n).
  void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const override;

  const ContactPlane& plane() const { return plane_; }

 private:
  double penetration(const VecX& x, int node) const { return plane_.offset - plane_.normal.dot(x.segment<3>(3 * node)); }
  ContactPlane plane_;
  std::vector<int> nodes_;
};

}  // namespace fling
