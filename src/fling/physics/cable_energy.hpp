// SPDX-License-Identifier: MIT
#pragma once
/// A unilateral cable from an anchor point a to a node x (the paper's pendulum): no force when slack, a
/// one-sided penalty of the stretch s = ‖x − a‖ − L beyond the rest length L:  E = φ(s),
/// φ = smooth_penalty(·, k, δ) (core/smooth_penalty.hpp): the curvature rises smoothly from 0 to k over the
/// transition stretch δ, then E is k/2 s² shifted. C³ for δ > 0; δ = 0 is the plain k/2 · max(0, s)², C¹
/// (its Hessian jumps from 0 to k n nᵀ when the cable goes taut, and so does the optimizer's O(u)).
#include <vector>

#include "fling/core/smooth_penalty.hpp"
#include "fling/physics/energy_term.hpp"

namespace fling {

struct Cable {
  int node;
  int anchor;
  double rest_length;  ///< L, m (> 0)
  double stiffness;    ///< k, N/m
  double transition = 0.0;  ///< δ, m (0: the plain quadratic)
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
  /// φ''' (w·n) n nᵀ + (φ''/d − φ'/d²) [(w·n) I + w nᵀ + n wᵀ − 3 (w·n) n nᵀ] (the tensor below, contracted
  /// with w; for φ = k/2 s² the second factor is k L / d²); slack: 0.
  void hessian_directional_values(const VecX& x, const VecX& anchors, const VecX& v, double* out) const override;
  void anchor_jacobian_pattern(std::vector<SparseEntry>& entries) const override;
  void anchor_jacobian_values(const VecX& x, const VecX& anchors, double* out) const override;
  /// With r = x − a and ψ = λ_nodeᵀ ∂E/∂x, taut cables add T = ∂²ψ/∂r² (the contraction above with w = λ) to
  /// d2_aa(anchor, anchor) and −T to d2_xa(node, anchor) (since ∂r/∂a = −I); slack cables add nothing.
  void add_anchor_second_contractions(const VecX& x, const VecX& anchors, const VecX& lambda, MatX& d2_aa,
                                      MatX& d2_xa) const override;

  const std::vector<Cable>& cables() const { return cables_; }

 private:
  /// ∂²E/∂x² of one cable (3×3); ∂(∂E/∂x)/∂a is its negative.
  Mat3 block(const Cable& c, const VecX& x, const VecX& a) const;
  static PenaltyValue penalty(const Cable& c, double stretch);
  std::vector<Cable> cables_;
};

}  // namespace fling
