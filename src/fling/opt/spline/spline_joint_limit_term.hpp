// SPDX-License-Identifier: MIT
#pragma once
/// Soft joint limits on the spline: JointLimitTerm's penalty φ of the excess over the position bounds (and,
/// optionally, over the velocity limits) at the quadrature points t_q of spline_quadrature, weighted as an
/// integral over [0, T]:
///
///   value = Σ_q (ω_q/Δ) Σ_c [φ(e_c(u(t_q))) + φ(f_c(u̇(t_q)))],
///
/// u̇ the spline's exact derivative (not a difference quotient), so the value does not depend on h. With
/// knots every h, Σ_q ω_q/Δ per interval is 1: the per-step sum's magnitude for the same w.
#include <vector>

#include "fling/core/smooth_penalty.hpp"
#include "fling/opt/spline/control_spline.hpp"
#include "fling/opt/spline/spline_term.hpp"
#include "fling/robot/robot_model.hpp"

namespace fling {

class SplineJointLimitTerm : public SplineTerm {
 public:
  /// The parameters of JointLimitTerm (terms/joint_limit_term.hpp), without the step.
  SplineJointLimitTerm(const ControlSpline& spline, const ControlLimits& limits, double margin, double weight,
                       bool velocity, double transition = 0.0, double velocity_margin = 0.0);

  std::string_view name() const override { return "joint_limits"; }
  double value(const MatX& K) const override;
  void add_gradient(const MatX& K, VecX& g) const override;
  void add_hessian(const MatX& K, Triplets& H) const override;

 private:
  /// φ(|e|) with the sign of e on its first derivative.
  PenaltyValue penalty(double excess) const;
  /// Visits every (sample, joint, penalty, basis) with the penalty's value at K.
  template <class F>
  void for_each(const MatX& K, F&& f) const;

  ControlSpline spline_;
  std::vector<double> weights_;  ///< ω_q / Δ
  std::vector<SplineBasis> position_basis_, velocity_basis_;
  VecX lower_, upper_, velocity_limit_;  ///< margins applied
  double weight_;
  bool velocity_;
  double transition_;
};

}  // namespace fling
