// SPDX-License-Identifier: MIT
#pragma once
/// Positions of a node set at one step (Section VI: "quadratic penalties that match a specific mesh node to a
/// specified target"; the cloth's end laid on given table points).
#include <string_view>
#include <vector>

#include "fling/opt/objective_term.hpp"

namespace fling {

/// Either each node to its own point, value w/2 Σ_j ‖x_j − p_j‖², or the set's mean to one point,
/// value w/2 ‖mean_j x_j − p‖², both at state step k (x_k, t = k·h).
class NodeTargetTerm : public ObjectiveTerm {
 public:
  /// Each node to its own point.
  /// @param nodes    node indices (#m, each valid for the trajectory's states)
  /// @param step     k ∈ [0, n]; at k = 0 the state is fixed and the stencil is empty
  /// @param targets  #m × 3, m (row j for nodes[j])
  /// @param weight   w, 1/m²·(objective unit)
  static NodeTargetTerm per_node(std::vector<int> nodes, int step, MatX3 targets, double weight);
  /// The set's mean to one point. @param target m
  static NodeTargetTerm mean(std::vector<int> nodes, int step, const Vec3& target, double weight);

  std::string_view name() const override { return mean_ ? "node_mean_target" : "node_target"; }
  Stencil stencil() const override;
  double value(const TrajectoryRef& t) const override;
  void gradient(const TrajectoryRef& t, VecX& g) const override;
  void hessian(const TrajectoryRef& t, Triplets& H) const override;

  int step() const { return step_; }
  const std::vector<int>& nodes() const { return nodes_; }

 private:
  NodeTargetTerm(std::vector<int> nodes, int step, MatX3 targets, bool mean, double weight);
  /// Residuals: per node (#m × 3) or the mean's (1 × 3), m.
  MatX3 residual(const TrajectoryRef& t) const;

  std::vector<int> nodes_;
  int step_;
  MatX3 targets_;  ///< #m × 3, or 1 × 3 for the mean
  bool mean_;
  double weight_;
};

}  // namespace fling
