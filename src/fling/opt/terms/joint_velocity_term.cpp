// SPDX-License-Identifier: MIT
#include "fling/opt/terms/joint_velocity_term.hpp"

#include <cassert>

#include "fling/opt/terms/stencil_layout.hpp"

namespace fling {

using terms_detail::add_scaled_identity;
using terms_detail::StencilLayout;

JointVelocityTerm::JointVelocityTerm(int step, double weight) : step_(step), weight_(weight) { assert(step_ >= 0); }

Stencil JointVelocityTerm::stencil() const {
  Stencil s;
  if (step_ >= 1) s.controls.push_back(step_ - 1);
  s.controls.push_back(step_);
  return s;
}

VecX JointVelocityTerm::velocity(const TrajectoryRef& t) const {
  return (t.u(step_) - t.u(step_ - 1)) / t.time_step;
}

double JointVelocityTerm::value(const TrajectoryRef& t) const { return 0.5 * weight_ * velocity(t).squaredNorm(); }

void JointVelocityTerm::gradient(const TrajectoryRef& t, VecX& g) const {
  const StencilLayout layout(stencil(), t);
  g = VecX::Zero(layout.size());
  const VecX wv = weight_ * velocity(t) / t.time_step;
  g.segment(layout.control_offset(step_), layout.control_size) = wv;
  const int before = layout.control_offset(step_ - 1);
  if (before >= 0) g.segment(before, layout.control_size) = -wv;
}

void JointVelocityTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  const StencilLayout layout(stencil(), t);
  const int n = layout.control_size;
  const double s = weight_ / (t.time_step * t.time_step);
  const int now = layout.control_offset(step_);
  const int before = layout.control_offset(step_ - 1);
  add_scaled_identity(H, now, now, n, s);
  if (before < 0) return;
  add_scaled_identity(H, before, before, n, s);
  add_scaled_identity(H, now, before, n, -s);
  add_scaled_identity(H, before, now, n, -s);
}

}  // namespace fling
