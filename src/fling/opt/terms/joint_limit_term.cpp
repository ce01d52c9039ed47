// SPDX-License-Identifier: MIT
#include "fling/opt/terms/joint_limit_term.hpp"

#include <cassert>
#include <cmath>

#include "fling/opt/terms/stencil_layout.hpp"

namespace fling {

using terms_detail::StencilLayout;

namespace {

/// max(0, x − hi) − max(0, lo − x): the signed distance outside [lo, hi].
double excess(double x, double lo, double hi) {
  if (x > hi) return x - hi;
  if (x < lo) return x - lo;
  return 0.0;
}

}  // namespace

JointLimitTerm::JointLimitTerm(const ControlLimits& limits, double margin, int step, double weight, bool velocity,
                               double transition, double velocity_margin)
    : lower_((limits.lower.array() + margin).matrix()),
      upper_((limits.upper.array() - margin).matrix()),
      velocity_limit_(((1.0 - velocity_margin) * limits.velocity.array()).matrix()),  // ∞ stays ∞
      step_(step),
      weight_(weight),
      velocity_(velocity),
      transition_(transition) {
  assert(step_ >= 0 && margin >= 0 && transition >= 0 && velocity_margin >= 0 && velocity_margin < 1);
  assert((lower_.array() <= upper_.array()).all());
}

Stencil JointLimitTerm::stencil() const {
  Stencil s;
  if (velocity_ && step_ >= 1) s.controls.push_back(step_ - 1);
  s.controls.push_back(step_);
  return s;
}

VecX JointLimitTerm::position_excess(const VecX& u) const {
  VecX e(u.size());
  for (int c = 0; c < u.size(); ++c) e[c] = excess(u[c], lower_[c], upper_[c]);  // ±inf bounds: never active
  return e;
}

VecX JointLimitTerm::velocity_excess(const VecX& v) const {
  VecX f(v.size());
  for (int c = 0; c < v.size(); ++c) f[c] = excess(v[c], -velocity_limit_[c], velocity_limit_[c]);
  return f;
}

PenaltyValue JointLimitTerm::penalty(double excess) const {
  PenaltyValue v = smooth_penalty(std::abs(excess), weight_, transition_);
  if (excess < 0) v.de = -v.de;  // φ(|e|): odd first derivative, even second
  return v;
}

double JointLimitTerm::value(const TrajectoryRef& t) const {
  double sum = 0.0;
  for (double e : position_excess(t.u(step_))) sum += penalty(e).e;
  if (velocity_)
    for (double f : velocity_excess((t.u(step_) - t.u(step_ - 1)) / t.time_step)) sum += penalty(f).e;
  return sum;
}

void JointLimitTerm::gradient(const TrajectoryRef& t, VecX& g) const {
  const StencilLayout layout(stencil(), t);
  const int n = layout.control_size;
  g = VecX::Zero(layout.size());
  const int now = layout.control_offset(step_);
  const VecX e = position_excess(t.u(step_));
  for (int c = 0; c < n; ++c) g[now + c] = penalty(e[c]).de;
  if (!velocity_) return;
  const VecX f = velocity_excess((t.u(step_) - t.u(step_ - 1)) / t.time_step);
  const int before = layout.control_offset(step_ - 1);
  for (int c = 0; c < n; ++c) {
    const double df = penalty(f[c]).de / t.time_step;
    g[now + c] += df;
    if (before >= 0) g[before + c] -= df;
  }
}

void JointLimitTerm::hessian(const TrajectoryRef& t, Triplets& H) const {
  const StencilLayout layout(stencil(), t);
  const int n = layout.control_size;
  const int now = layout.control_offset(step_);
  const VecX e = position_excess(t.u(step_));
  for (int c = 0; c < n; ++c) H.emplace_back(now + c, now + c, penalty(e[c]).d2e);
  if (!velocity_) return;
  const VecX f = velocity_excess((t.u(step_) - t.u(step_ - 1)) / t.time_step);
  const int before = layout.control_offset(step_ - 1);
  for (int c = 0; c < n; ++c) {
    if (!std::isfinite(velocity_limit_[c])) continue;
    const double a = penalty(f[c]).d2e / (t.time_step * t.time_step);
    H.emplace_back(now + c, now + c, a);
    if (before < 0) continue;
    H.emplace_back(before + c, before + c, a);
    H.emplace_back(now + c, before + c, -a);
    H.emplace_back(before + c, now + c, -a);
  }
}

}  // namespace fling
