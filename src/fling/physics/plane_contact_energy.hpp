// SPDX-License-Identifier: MIT
#pragma once
/// Soft one-sided contact of nodes with a plane (table, ground), as a penalty on penetration depth
/// p = max(0, d − n·x) (n the unit normal pointing out of the solid side, d the offset, n·x = d on the plane):
///
///   e(p) = k p³ / (6δ)                         for 0 ≤ p ≤ δ,
///   e(p) = k δ²/6 + k δ/2 (p − δ) + k/2 (p − δ)²   for p > δ,
///
/// so e'' = k·min(p/δ, 1): the energy is C² (continuous Hessian) and, beyond the transition depth δ, exactly
/// the quadratic penalty k/2 p² shifted. k (N/m) is the stiffness per node; δ (m) the transition depth.
#include <vector>

#include "fling/physics/energy_term.hpp"

namespace fling {

struct ContactPlane {
  Vec3 normal = Vec3::UnitZ();  ///< unit, pointing to the free side
  double offset = 0.0;          ///< the plane is {x : normal·x = offset}, m
  double stiffness = 1e4;       ///< k, N/m per node
  double transition = 1e-3;     ///< δ, m
};

/// The penalty e(p) and its first three derivatives w.r.t. p (e''' = k/δ inside the transition, else 0;
/// it jumps at p = 0 and p = δ, where e is only C²).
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
