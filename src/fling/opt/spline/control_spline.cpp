// SPDX-License-Identifier: MIT
#include "fling/opt/spline/control_spline.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fling {

ControlSpline::ControlSpline(double knot_spacing, double horizon, VecX initial)
    : knot_spacing_(knot_spacing), horizon_(horizon), initial_(std::move(initial)) {
  assert(knot_spacing_ > 0 && horizon_ > 0);
  // ⌈T/Δ⌉, with T/Δ that is an integer up to round-off counted as that integer.
  num_intervals_ = std::max(1, static_cast<int>(std::ceil(horizon_ / knot_spacing_ - 1e-9)));
}

SplineBasis ControlSpline::basis(double t, int derivative) const {
  assert(derivative >= 0 && derivative <= 2);
  const double x = std::clamp(t / knot_spacing_, 0.0, static_cast<double>(num_intervals_));
  const int j = std::min(static_cast<int>(std::floor(x)), num_intervals_ - 1);
  const double s = x - j;
  SplineBasis b;
  b.first = j;
  if (derivative == 0) {
    const double r = 1.0 - s;
    b.w << r * r * r / 6.0, (3 * s * s * s - 6 * s * s + 4) / 6.0, (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6.0,
        s * s * s / 6.0;
  } else if (derivative == 1) {
    const double r = 1.0 - s;
    b.w << -r * r / 2.0, (3 * s * s - 4 * s) / 2.0, (-3 * s * s + 2 * s + 1) / 2.0, s * s / 2.0;
    b.w /= knot_spacing_;
  } else {
    b.w << 1.0 - s, 3 * s - 2, 1 - 3 * s, s;
    b.w /= knot_spacing_ * knot_spacing_;
  }
  return b;
}

VecX ControlSpline::control_point(const MatX& K, int p) const {
  assert(K.rows() == num_knots() && K.cols() == num_controls() && p >= 0 && p < num_knots() + kFixedPoints);
  return p < kFixedPoints ? initial_ : VecX(K.row(p - kFixedPoints).transpose());
}

VecX ControlSpline::evaluate(const MatX& K, double t, int derivative) const {
  const SplineBasis b = basis(t, derivative);
  VecX u = VecX::Zero(num_controls());
  for (int r = 0; r < 4; ++r) u += b.w[r] * control_point(K, b.first + r);
  return u;
}

MatX ControlSpline::held_knots() const { return initial_.transpose().replicate(num_knots(), 1); }

}  // namespace fling
