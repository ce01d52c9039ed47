// SPDX-License-Identifier: MIT
#pragma once
/// The paper's smoothing regularizer (Section VI: "a regularizer that penalizes high joint accelerations ...
/// approximated using finite difference"), at one control step.
#include <string_view>

#include "fling/opt/objective_term.hpp"

namespace fling {

/// a = (u_k − 2u_{k−1} + u_{k−2})/h² (rad/s² or m/s², n_c), value w/2 ‖a‖². For k < 2 it reads u_{−1} (and
/// u_{−2} = u_{−1}: at rest before t = 0), which are fixed and not in the stencil. Use one instance per step
/// k = 0…n−1, so a stagewise solver can give each to its stage.
class JointAccelerationTerm : public ObjectiveTerm {
 public:
  /// @param step   k ∈ [0, n−1]
  /// @param weight w, (objective unit)·s⁴/rad²
  JointAccelerationTerm(int step, double weight);

  std::string_view name() const override { return "joint_acceleration"; }
  Stencil stencil() const override;
  double value(const TrajectoryRef& t) const override;
  void gradient(const TrajectoryRef& t, VecX& g) const override;
  void hessian(const TrajectoryRef& t, Triplets& H) const override;

  /// a at step k (n_c).
  VecX acceleration(const TrajectoryRef& t) const;
  int step() const { return step_; }

 private:
  int step_;
  double weight_;
};

}  // namespace fling
