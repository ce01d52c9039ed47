// SPDX-License-Identifier: MIT
#pragma once
/// Soft one-sided contact of nodes with a plane (table, ground), as a penalty on penetration depth
/// p = max(0, d − n·x) (n the unit normal pointing out of the solid side, d the offset, n·x = d on the plane):
///
/// e(p) = smooth_penalty(p, k, δ) (core/smooth_penalty.hpp): curvature k·smoothstep(p/δ) over the transition
/// depth δ, then the quadratic penalty k/2 p² shifted; C³. k (N/m) is the stiffness per node. With the former
/// C² cubic start (e''' = k/δ inside, 0 outside) the optimizer's O(u) had a Hessian that jumped wherever a
/// node crossed p = 0 or p = δ in some step.
#include <vector>

#include "fling/core/smooth_penalty.hpp"
#include "fling/physics/energy_term.hpp"

namespace fling {

struct ContactPlane {
  Vec3 normal = Vec3::UnitZ();  ///< unit, pointing to the free side
  double offset = 0.0;          ///< the plane is {x : normal·x = offset}, m
  double stiffness = 1e4;       ///< k, N/m per node
  double transition = 1e-3;     ///< δ, m
};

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
