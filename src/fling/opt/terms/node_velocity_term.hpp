// SPDX-License-Identifier: MIT
#pragma once
/// The velocity of a node set's mean at one step, v = Σ_l b_l c_{k−l} / h with c_k = mean_j (x_k)_j (Section
/// VI: the whip's tip "hits a predefined target with maximum speed"). The stencil b is the backward
/// difference (1, −1) by default (per-step scenes: first order in h), or the scheme's own velocity
/// (BdfScheme::b; BDF2: (3/2, −2, 1/2), second order) for spline scenes (docs/derivatives.md, "Velocities").
#include <string_view>
#include <vector>

#include "fling/opt/objective_term.hpp"

namespace fling {

/// Towards a target velocity, value w/2 ‖v − v*‖², or maximized along a unit direction d, value −w d·v
/// (linear in the states: its Hessian is zero). Reads x_k … x_{k−p} (p + 1 = #b); the stencil lists only the
/// x_{k−l} with k − l ≥ 1 (x_0 and the history before it are fixed; below x_{−1} the object is at rest).
class NodeVelocityTerm : public ObjectiveTerm {
 public:
  /// @param nodes  node indices (#m ≥ 1)
  /// @param step   k ∈ [1, n]
  /// @param target v*, m/s
  /// @param weight w, (objective unit)·s²/m²
  /// @param stencil b_0 … b_p, Σ b_l = 0 (default the backward difference (1, −1))
  static NodeVelocityTerm towards(std::vector<int> nodes, int step, const Vec3& target, double weight,
                                  std::vector<double> stencil = backward_difference());
  /// @param direction d (normalized here; must be non-zero)
  /// @param weight    w, (objective unit)·s/m
  static NodeVelocityTerm maximize(std::vector<int> nodes, int step, const Vec3& direction, double weight,
                                   std::vector<double> stencil = backward_difference());
  static std::vector<double> backward_difference() { return {1.0, -1.0}; }

  std::string_view name() const override { return maximize_ ? "node_velocity_maximize" : "node_velocity"; }
  Stencil stencil() const override;
  double value(const TrajectoryRef& t) const override;
  void gradient(const TrajectoryRef& t, VecX& g) const override;
  void hessian(const TrajectoryRef& t, Triplets& H) const override;

  /// v of the set's mean at step k, m/s.
  Vec3 velocity(const TrajectoryRef& t) const;
  int step() const { return step_; }

 private:
  NodeVelocityTerm(std::vector<int> nodes, int step, const Vec3& vector, bool maximize, double weight,
                   std::vector<double> stencil);
  /// ∂value/∂v, (objective unit)·s/m.
  Vec3 value_gradient(const TrajectoryRef& t) const;

  std::vector<int> nodes_;
  int step_;
  Vec3 vector_;  ///< v* or d
  bool maximize_;
  double weight_;
  std::vector<double> b_;  ///< b_0 … b_p
};

}  // namespace fling
