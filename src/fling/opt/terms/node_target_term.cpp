// SPDX-License-Identifier: MIT
#include "fling/opt/terms/node_target_term.hpp"

#include <cassert>

#include "fling/opt/terms/stencil_layout.hpp"

namespace fling {

using terms_detail::add_scaled_identity;
using terms_detail::StencilLayout;

NodeTargetTerm::NodeTargetTerm(std::vector<int> nodes, int step, MatX3 targets, bool mean, double weight)
    : nodes_(std::move(nodes)), step_(step), targets_(std::move(targets)), mean_(mean), weight_(weight) {
  assert(!nodes_.empty() && step_ >= 0);
  assert(targets_.rows() == (mean_ ? 1 : static_cast<int>(nodes_.size())));
}

NodeTargetTerm NodeTargetTerm::per_node(std::vector<int> nodes, int step, MatX3 targets, double weight) {
  return NodeTargetTerm(std::move(nodes), step, std::move(targets), false, weight);
}

NodeTargetTerm NodeTargetTerm::mean(std::vector<int> nodes, int step, const Vec3& target, double weight) {
  MatX3 p(1, 3);
  p.row(0) = target.transpose();
  return NodeTargetTerm(std::move(nodes), step, std::move(p), true, weight);
}

Stencil NodeTargetTerm::stencil() const {
  Stencil s;
  if (step_ >= 1) s.states.push_back(step_);
  return s;
}

MatX3 NodeTargetTerm::residual(const TrajectoryRef& t) const {
  const VecX& x = t.x(step_);
  const int m = static_cast<int>(nodes_.size());
  if (mean_) {
    Vec3 c = Vec3::Zero();
    for (int j : nodes_) c += x.segment<3>(3 * j);
    MatX3 r(1, 3);
    r.row(0) = (c / m - targets_.row(0).transpose()).transpose();
    return r;
  }
  MatX3 r(m, 3);
  for (int j = 0; j < m; ++j) r.row(j) = x.segment<3>(3 * nodes_[j]).transpose() - targets_.row(j);
  return r;
}

double NodeTargetTerm::value(const TrajectoryRef& t) const {
  return 0.5 * weight_ * residual(t).squaredNorm();
}

void NodeTargetTerm::gradient(const TrajectoryRef& t, VecX& g) const {
  const StencilLayout layout(stencil(), t);
  g = VecX::Zero(layout.size());
  const int off = layout.state_offset(step_);
  if (off < 0) return;
  const MatX3 r = residual(t);
  const int m = static_cast<int>(nodes_.size());
  for (int j = 0; j < m; ++j) {
    // ∂/∂x_j of w/2‖mean − p‖² is w·r/m; repeated node indices accumulate.
    const Vec3 gj = mean_ ? Vec3(weight_ * r.row(0).transpose() / m) : Vec3(weight_ * r.row(j).transpose());
    g.segment<3>(off + 3 * nodes_[j]) += gj;
  }
}

void NodeTargetTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  const StencilLayout layout(stencil(), t);
  const int off = layout.state_offset(step_);
  if (off < 0) return;
  const int m = static_cast<int>(nodes_.size());
  if (!mean_) {
    for (int j : nodes_) add_scaled_identity(H, off + 3 * j, off + 3 * j, 3, weight_);
    return;
  }
  const double s = weight_ / (static_cast<double>(m) * m);
  for (int i : nodes_)
    for (int j : nodes_) add_scaled_identity(H, off + 3 * i, off + 3 * j, 3, s);
}

}  // namespace fling
