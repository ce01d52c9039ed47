// SPDX-License-Identifier: MIT
#include "fling/opt/terms/node_velocity_term.hpp"

#include <cassert>

#include "fling/opt/terms/stencil_layout.hpp"

namespace fling {

using terms_detail::add_scaled_identity;
using terms_detail::StencilLayout;

namespace {

Vec3 mean_of(const VecX& x, const std::vector<int>& nodes) {
  Vec3 c = Vec3::Zero();
  for (int j : nodes) c += x.segment<3>(3 * j);
  return c / static_cast<double>(nodes.size());
}

}  // namespace

NodeVelocityTerm::NodeVelocityTerm(std::vector<int> nodes, int step, const Vec3& vector, bool maximize, double weight)
    : nodes_(std::move(nodes)), step_(step), vector_(vector), maximize_(maximize), weight_(weight) {
  assert(!nodes_.empty() && step_ >= 1);
}

NodeVelocityTerm NodeVelocityTerm::towards(std::vector<int> nodes, int step, const Vec3& target, double weight) {
  return NodeVelocityTerm(std::move(nodes), step, target, false, weight);
}

NodeVelocityTerm NodeVelocityTerm::maximize(std::vector<int> nodes, int step, const Vec3& direction, double weight) {
  assert(direction.norm() > 0);
  return NodeVelocityTerm(std::move(nodes), step, direction.normalized(), true, weight);
}

Stencil NodeVelocityTerm::stencil() const {
  Stencil s;
  if (step_ - 1 >= 1) s.states.push_back(step_ - 1);
  s.states.push_back(step_);
  return s;
}

Vec3 NodeVelocityTerm::velocity(const TrajectoryRef& t) const {
  return (mean_of(t.x(step_), nodes_) - mean_of(t.x(step_ - 1), nodes_)) / t.time_step;
}

double NodeVelocityTerm::value(const TrajectoryRef& t) const {
  const Vec3 v = velocity(t);
  if (maximize_) return -weight_ * vector_.dot(v);
  return 0.5 * weight_ * (v - vector_).squaredNorm();
}

Vec3 NodeVelocityTerm::value_gradient(const TrajectoryRef& t) const {
  if (maximize_) return -weight_ * vector_;
  return weight_ * (velocity(t) - vector_);
}

void NodeVelocityTerm::gradient(const TrajectoryRef& t, VecX& g) const {
  const StencilLayout layout(stencil(), t);
  g = VecX::Zero(layout.size());
  // ∂v/∂(x_k)_j = I/(m h), ∂v/∂(x_{k−1})_j = −I/(m h).
  const Vec3 gj = value_gradient(t) / (static_cast<double>(nodes_.size()) * t.time_step);
  const int now = layout.state_offset(step_);
  const int before = layout.state_offset(step_ - 1);
  for (int j : nodes_) {
    g.segment<3>(now + 3 * j) += gj;
    if (before >= 0) g.segment<3>(before + 3 * j) -= gj;
  }
}

void NodeVelocityTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  if (maximize_) return;  // linear in x
  const StencilLayout layout(stencil(), t);
  const double m = static_cast<double>(nodes_.size());
  const double s = weight_ / (m * m * t.time_step * t.time_step);
  const int now = layout.state_offset(step_);
  const int before = layout.state_offset(step_ - 1);
  for (int i : nodes_) {
    for (int j : nodes_) {
      add_scaled_identity(H, now + 3 * i, now + 3 * j, 3, s);
      if (before < 0) continue;  // x_{k−1} = x_0 is fixed
      add_scaled_identity(H, before + 3 * i, before + 3 * j, 3, s);
      add_scaled_identity(H, now + 3 * i, before + 3 * j, 3, -s);
      add_scaled_identity(H, before + 3 * i, now + 3 * j, 3, -s);
    }
  }
}

}  // namespace fling
