// SPDX-License-Identifier: MIT
#include "fling/opt/spline/spline_joint_limit_term.hpp"

#include <cassert>
#include <cmath>

#include "fling/opt/spline/spline_samples.hpp"

namespace fling {
namespace {

/// The signed distance outside [lo, hi].
double excess(double x, double lo, double hi) {
  if (x > hi) return x - hi;
  if (x < lo) return x - lo;
  return 0.0;
}

}  // namespace

SplineJointLimitTerm::SplineJointLimitTerm(const ControlSpline& spline, const ControlLimits& limits, double margin,
                                           double weight, bool velocity, double transition, double velocity_margin)
    : spline_(spline),
      lower_((limits.lower.array() + margin).matrix()),
      upper_((limits.upper.array() - margin).matrix()),
      velocity_limit_(((1.0 - velocity_margin) * limits.velocity.array()).matrix()),
      weight_(weight),
      velocity_(velocity),
      transition_(transition) {
  assert(limits.lower.size() == spline.num_controls() && margin >= 0 && transition >= 0);
  assert(velocity_margin >= 0 && velocity_margin < 1 && (lower_.array() <= upper_.array()).all());
  const SplineQuadrature q = spline_quadrature(spline);
  for (size_t i = 0; i < q.times.size(); ++i) {
    weights_.push_back(q.weights[i] / spline.knot_spacing());
    position_basis_.push_back(spline.basis(q.times[i], 0));
    velocity_basis_.push_back(spline.basis(q.times[i], 1));
  }
}

PenaltyValue SplineJointLimitTerm::penalty(double e) const {
  PenaltyValue v = smooth_penalty(std::abs(e), weight_, transition_);
  if (e < 0) v.de = -v.de;
  return v;
}

template <class F>
void SplineJointLimitTerm::for_each(const MatX& K, F&& f) const {
  const int nc = spline_.num_controls();
  for (size_t q = 0; q < weights_.size(); ++q) {
    for (int kind = 0; kind < (velocity_ ? 2 : 1); ++kind) {
      const SplineBasis& b = kind == 0 ? position_basis_[q] : velocity_basis_[q];
      VecX u = VecX::Zero(nc);
      for (int r = 0; r < 4; ++r) u += b.w[r] * spline_.control_point(K, b.first + r);
      for (int c = 0; c < nc; ++c) {
        const bool bounded = kind == 0 ? std::isfinite(lower_[c]) || std::isfinite(upper_[c])
                                       : std::isfinite(velocity_limit_[c]);
        if (!bounded) continue;  // continuous joints, no velocity limit: nothing, and no entries
        const double e = kind == 0 ? excess(u[c], lower_[c], upper_[c])
                                   : excess(u[c], -velocity_limit_[c], velocity_limit_[c]);
        f(weights_[q], c, penalty(e), b);
      }
    }
  }
}

double SplineJointLimitTerm::value(const MatX& K) const {
  double sum = 0.0;
  for_each(K, [&](double w, int, const PenaltyValue& p, const SplineBasis&) { sum += w * p.e; });
  return sum;
}

void SplineJointLimitTerm::add_gradient(const MatX& K, VecX& g) const {
  assert(g.size() == spline_.num_variables());
  const int nc = spline_.num_controls();
  for_each(K, [&](double w, int c, const PenaltyValue& p, const SplineBasis& b) {
    for (int r = 0; r < 4; ++r) {
      const int j = b.first + r - ControlSpline::kFixedPoints;
      if (j >= 0) g[j * nc + c] += w * p.de * b.w[r];
    }
  });
}

void SplineJointLimitTerm::add_hessian(const MatX& K, Triplets& H) const {
  const int nc = spline_.num_controls();
  for_each(K, [&](double w, int c, const PenaltyValue& p, const SplineBasis& b) {
    for (int r = 0; r < 4; ++r) {
      const int i = b.first + r - ControlSpline::kFixedPoints;
      if (i < 0) continue;
      for (int s = 0; s < 4; ++s) {
        const int j = b.first + s - ControlSpline::kFixedPoints;
        if (j >= 0) H.emplace_back(i * nc + c, j * nc + c, w * p.d2e * b.w[r] * b.w[s]);
      }
    }
  });
}

}  // namespace fling
