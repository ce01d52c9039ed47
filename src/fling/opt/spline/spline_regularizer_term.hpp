// SPDX-License-Identifier: MIT
#pragma once
/// The joint velocity (d = 1) or acceleration (d = 2) regularizer on the spline: the per-step terms'
/// Σ_k w/2 ‖Δ^d u_k / h^d‖² as an integral,
///
///   value = w/(2Δ) ∫₀ᵀ ‖u^(d)(t)‖² dt,
///
/// computed exactly (3-point Gauss per knot interval, spline_quadrature). The 1/Δ keeps the weight's meaning:
/// with knots every h it is the per-step sum's magnitude (w in (objective unit)·s^{2d}/rad²).
#include <string>

#include "fling/opt/spline/spline_samples.hpp"
#include "fling/opt/spline/spline_term.hpp"

namespace fling {

class SplineRegularizerTerm : public SplineTerm {
 public:
  /// @param derivative d = 1 (velocity) or 2 (acceleration)   @param weight w ≥ 0
  SplineRegularizerTerm(const ControlSpline& spline, int derivative, double weight);

  std::string_view name() const override { return name_; }
  double value(const MatX& K) const override;
  void add_gradient(const MatX& K, VecX& g) const override;
  void add_hessian(const MatX& K, Triplets& H) const override;

 private:
  ControlSpline spline_;
  SplineSamples samples_;  ///< u^(d) at the quadrature points
  VecX weights_;           ///< w ω_q / Δ
  SpMat hessian_;          ///< Bᵀ diag(weights) B (m × m), the same for every joint
  std::string name_;
};

}  // namespace fling
