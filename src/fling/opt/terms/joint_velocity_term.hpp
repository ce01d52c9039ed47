// SPDX-License-Identifier: MIT
#pragma once
/// A joint-velocity regularizer at one control step.
#include <string_view>

#include "fling/opt/objective_term.hpp"

namespace fling {

/// v = (u_k − u_{k−1})/h (rad/s or m/s, n_c), value w/2 ‖v‖². At k = 0 it reads the fixed u_{−1}. Use one
/// instance per step k = 0…n−1.
class JointVelocityTerm : public ObjectiveTerm {
 public:
  /// @param step   k ∈ [0, n−1]
  /// @param weight w, (objective unit)·s²/rad²
  JointVelocityTerm(int step, double weight);

  std::string_view name() const override { return "joint_velocity"; }
  Stencil stencil() const override;
  double value(const TrajectoryRef& t) const override;
  void gradient(const TrajectoryRef& t, VecX& g) const override;
  void hessian(const TrajectoryRef& t, Triplets& H) const override;

  /// v at step k (n_c).
  VecX velocity(const TrajectoryRef& t) const;
  int step() const { return step_; }

 private:
  int step_;
  double weight_;
};

}  // namespace fling
