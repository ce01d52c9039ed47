// SPDX-License-Identifier: MIT
#include "fling/opt/terms/node_velocity_term.hpp"

#include <algorithm>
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

NodeVelocityTerm::NodeVelocityTerm(std::vector<int> nodes, int step, const Vec3& vector, bool maximize, double weight,
                                   std::vector<double> stencil)
    : nodes_(std::move(nodes)), step_(step), vector_(vector), maximize_(maximize), weight_(weight), b_(std::move(stencil)) {
  assert(!nodes_.empty() && step_ >= 1 && b_.size() >= 2);
}

NodeVelocityTerm NodeVelocityTerm::towards(std::vector<int> nodes, int step, const Vec3& target, double weight,
                                           std::vector<double> stencil) {
  return NodeVelocityTerm(std::move(nodes), step, target, false, weight, std::move(stencil));
}

NodeVelocityTerm NodeVelocityTerm::maximize(std::vector<int> nodes, int step, const Vec3& direction, double weight,
                                            std::vector<double> stencil) {
  assert(direction.norm() > 0);
  return NodeVelocityTerm(std::move(nodes), step, direction.normalized(), true, weight, std::move(stencil));
}

Stencil NodeVelocityTerm::stencil() const {
  Stencil s;
  for (int l = static_cast<int>(b_.size()) - 1; l >= 0; --l)
    if (step_ - l >= 1) s.states.push_back(step_ - l);
  return s;
}

Vec3 NodeVelocityTerm::velocity(const TrajectoryRef& t) const {
  // Below x_{−1} the object is at rest (x_{−2} = x_{−1}).
  Vec3 v = b_[0] * mean_of(t.x(step_), nodes_);
  for (size_t l = 1; l < b_.size(); ++l) v += b_[l] * mean_of(t.x(std::max(step_ - static_cast<int>(l), -1)), nodes_);
  return v / t.time_step;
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
  // ∂v/∂(x_{k−l})_j = b_l I/(m h).
  const Vec3 gj = value_gradient(t) / (static_cast<double>(nodes_.size()) * t.time_step);
  for (size_t l = 0; l < b_.size(); ++l) {
    const int offset = layout.state_offset(step_ - static_cast<int>(l));
    if (offset < 0) continue;  // fixed
    for (int j : nodes_) g.segment<3>(offset + 3 * j) += b_[l] * gj;
  }
}

void NodeVelocityTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  if (maximize_) return;  // linear in x
  const StencilLayout layout(stencil(), t);
  const double m = static_cast<double>(nodes_.size());
  const double s = weight_ / (m * m * t.time_step * t.time_step);
  const int p = static_cast<int>(b_.size());
  std::vector<int> offset(static_cast<size_t>(p));
  for (int l = 0; l < p; ++l) offset[l] = layout.state_offset(step_ - l);
  // s b_l b_m I per node pair: the diagonal lag blocks first, then each off-diagonal pair (l, m), (m, l).
  for (int i : nodes_) {
    for (int j : nodes_) {
      for (int l = 0; l < p; ++l)
        if (offset[l] >= 0) add_scaled_identity(H, offset[l] + 3 * i, offset[l] + 3 * j, 3, s * (b_[l] * b_[l]));
      for (int l = 0; l < p; ++l)
        for (int q = l + 1; q < p; ++q) {
          if (offset[l] < 0 || offset[q] < 0) continue;  // a fixed state
          add_scaled_identity(H, offset[l] + 3 * i, offset[q] + 3 * j, 3, s * (b_[l] * b_[q]));
          add_scaled_identity(H, offset[q] + 3 * i, offset[l] + 3 * j, 3, s * (b_[q] * b_[l]));
        }
    }
  }
}

}  // namespace fling
