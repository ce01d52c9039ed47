// SPDX-License-Identifier: MIT
#pragma once
/// A unilateral cable from an anchor point a to a node x (the paper's pendulum): no force when slack,
/// quadratic in the stretch beyond the rest length L:  E = k/2 · max(0, ‖x − a‖ − L)².
/// C¹ in x and a; the Hessian jumps at ‖x − a‖ = L (from 0 to k n nᵀ), the third derivative from 0 to
/// O(k/L).
#include <vector>

#include "fling/physics/energy_term.hpp"

namespace fling {

struct Cable {
  int node;
  int anchor;
  double rest_length;  ///< L, m (> 0)
  double stiffness;    ///< k, N/m
};

class CableEnergy final : public EnergyTerm {
 public:
  explicit CableEnergy(std::vector<Cable> cables);

  std::string_view name() const override { return "cable"; }
  double value(const VecX& x, const VecX& anchors) const override;
  void add_gradient(const VecX& x, const VecX& anchors, VecX& g) const override;
  void hessian_pattern(std::vector<SparseEntry>& entries) const override;
  void hessian_values(const VecX& x, const VecX& anchors, HessianMode mode, double* out) const override;
  /// With r = x − a, d = ‖r‖, n = r/d and w = v_node, a taut cable's block is
  /// (k L / d²) [(w·n) I + w nᵀ + n wᵀ − 3 (w·n) n nᵀ] (the same tensor as below, contracted with w); slack: 0.
  void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const override;
  void anchor_jacobian_pattern(std::vector<SparseEntry>& entries) const override;
  void anchor_jacobian_values(const VecX& x, const VecX& anchors, double* out) const override;
  /// With r = x − a, d = ‖r‖, n = r/d and φ = λ_nodeᵀ ∂E/∂x, taut cables add
  /// T = (k L / d²) [λ nᵀ + n λᵀ + (λ·n)(I − 3 n nᵀ)] = ∂²φ/∂r² to d2_aa(anchor, anchor) and −T to
  /// d2_xa(node, anchor) (since ∂r/∂a = −I); slack cables add nothing.
  void add_anchor_second_contractions(const VecX& x, const VecX& anchors, const VecX& lambda, MatX& d2_aa,
                                      MatX& d2_xa) const override;

  const std::vector<Cable>& cables() const { return cables_; }

 private:
  /// ∂²E/∂x² of one cable (3×3); ∂(∂E/∂x)/∂a is its negative.
  Mat3 block(const Cable& c, const VecX& x, const VecX& a) const;
  std::vector<Cable> cables_;
};

}  // namespace fling
