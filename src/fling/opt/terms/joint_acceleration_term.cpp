// SPDX-License-Identifier: MIT
#include "fling/opt/terms/joint_acceleration_term.hpp"

#include <cassert>

#include "fling/opt/terms/stencil_layout.hpp"

namespace fling {

using terms_detail::add_scaled_identity;
using terms_detail::StencilLayout;

namespace {
constexpr double kCoefficients[3] = {1.0, -2.0, 1.0};  // of u_k, u_{k−1}, u_{k−2}
}

JointAccelerationTerm::JointAccelerationTerm(int step, double weight) : step_(step), weight_(weight) {
  assert(step_ >= 0);
}

Stencil JointAccelerationTerm::stencil() const {
  Stencil s;
  for (int k = step_ - 2; k <= step_; ++k)
    if (k >= 0) s.controls.push_back(k);
  return s;
}

VecX JointAccelerationTerm::acceleration(const TrajectoryRef& t) const {
  const double h2 = t.time_step * t.time_step;
  return (t.u(step_) - 2.0 * t.u(step_ - 1) + t.u(step_ - 2)) / h2;
}

double JointAccelerationTerm::value(const TrajectoryRef& t) const {
  return 0.5 * weight_ * acceleration(t).squaredNorm();
}

void JointAccelerationTerm::gradient(const TrajectoryRef& t, VecX& g) const {
  const StencilLayout layout(stencil(), t);
  g = VecX::Zero(layout.size());
  const double h2 = t.time_step * t.time_step;
  const VecX wa = weight_ * acceleration(t) / h2;
  for (int lag = 0; lag < 3; ++lag) {
    const int off = layout.control_offset(step_ - lag);
    if (off >= 0) g.segment(off, layout.control_size) = kCoefficients[lag] * wa;
  }
}

void JointAccelerationTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  const StencilLayout layout(stencil(), t);
  const double h4 = t.time_step * t.time_step * t.time_step * t.time_step;
  for (int a = 0; a < 3; ++a) {
    const int row = layout.control_offset(step_ - a);
    if (row < 0) continue;
    for (int b = 0; b < 3; ++b) {
      const int col = layout.control_offset(step_ - b);
      if (col < 0) continue;
      add_scaled_identity(H, row, col, layout.control_size, weight_ * kCoefficients[a] * kCoefficients[b] / h4);
    }
  }
}

}  // namespace fling
