// SPDX-License-Identifier: MIT
#pragma once
/// Soft joint limits at one control step: a one-sided penalty keeps each controlled joint inside
/// [lower + margin, upper − margin] and, optionally, its velocity inside (1 − velocity margin) × the URDF
/// velocity limit.
#include <string_view>

#include "fling/core/smooth_penalty.hpp"
#include "fling/opt/objective_term.hpp"
#include "fling/robot/robot_model.hpp"

namespace fling {

/// value = Σ_c φ(e_c) + Σ_c φ(f_c), φ = smooth_penalty(·, w, τ) (core/smooth_penalty.hpp), with
/// e_c = max(0, u_c − (upper_c − margin)) + max(0, (lower_c + margin) − u_c) the excess of u_k over its bounds
/// (rad or m) and, when enabled, f_c = max(0, |v_c| − (1 − m_v)·vmax_c) the excess of v = (u_k − u_{k−1})/h
/// over the velocity limit less a fraction m_v of it (rad/s or m/s). A soft penalty only pushes back once
/// crossed, so its optimum sits slightly beyond where it starts: the margins keep the URDF limit itself clear. φ's curvature rises smoothly from 0 to w over the transition τ
/// (the same number in rad and rad/s), so the term is C³ and O's Hessian does not jump where a joint
/// crosses its margin; τ = 0 is the plain w/2·e² (C¹). Infinite bounds (continuous joints, no velocity limit)
/// contribute nothing. The Hessian lists the same entries whether a bound is active or not (fixed pattern).
/// Use one instance per step k = 0…n−1.
class JointLimitTerm : public ObjectiveTerm {
 public:
  /// @param limits    bounds of the controlled joints in the order of u (controlled_limits), each n_c
  /// @param margin    rad or m, ≥ 0; requires lower + margin ≤ upper − margin for every bounded joint
  /// @param step      k ∈ [0, n−1]
  /// @param weight    w, (objective unit)/rad² (the same w for velocities, per (rad/s)²)
  /// @param velocity  also penalize the velocity limit (reads u_{k−1}; u_{−1} is fixed)
  /// @param transition τ ≥ 0, rad (rad/s for velocities): where the penalty's curvature ramps up
  /// @param velocity_margin m_v ∈ [0, 1): the fraction of each velocity limit kept free
  JointLimitTerm(const ControlLimits& limits, double margin, int step, double weight, bool velocity,
                 double transition = 0.0, double velocity_margin = 0.0);

  std::string_view name() const override { return "joint_limit"; }
  Stencil stencil() const override;
  double value(const TrajectoryRef& t) const override;
  void gradient(const TrajectoryRef& t, VecX& g) const override;
  void hessian(const TrajectoryRef& t, Triplets& H) const override;

  int step() const { return step_; }

 private:
  /// φ(|excess|) with the sign of the excess on its first derivative.
  PenaltyValue penalty(double excess) const;
  /// Signed excess over the position bounds (n_c): > 0 above, < 0 below, 0 inside.
  VecX position_excess(const VecX& u) const;
  /// Signed excess of v over ±(1 − m_v)·vmax (n_c).
  VecX velocity_excess(const VecX& v) const;

  VecX lower_, upper_;  ///< with the margin applied
  VecX velocity_limit_;  ///< with the velocity margin applied
  int step_;
  double weight_;
  bool velocity_;
  double transition_;
};

}  // namespace fling
