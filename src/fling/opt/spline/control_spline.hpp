// SPDX-License-Identifier: MIT
#pragma once
/// The joint trajectory as a uniform cubic B-spline (docs/derivatives.md, "Control splines"): u(t) for
/// t ∈ [0, T] with knots every Δ, independent of the simulation's time step h. On knot interval
/// j (t ∈ [jΔ, (j+1)Δ], s = t/Δ − j) u(t) = Σ_{r=0..3} b_r(s) P_{j+r}, with the uniform cubic B-spline basis
/// b_0 = (1−s)³/6, b_1 = (3s³ − 6s² + 4)/6, b_2 = (−3s³ + 3s² + 3s + 1)/6, b_3 = s³/6.
///
/// The robot is at rest before t = 0 (u ≡ u_{−1}) and the spline is C² across t = 0, so u(0) = u_{−1},
/// u̇(0) = 0, ü(0) = 0: the first three control points are P_0 = P_1 = P_2 = u_{−1} (fixed). The decision
/// variables ("knots") are the m free control points P_3 … P_{m+2}, m = ⌈T/Δ⌉ the number of knot
/// intervals, stored as an m × n_c matrix K (row j = P_{j+3}) and flattened row by row like U.
#include <Eigen/Core>

#include "fling/core/types.hpp"

namespace fling {

/// The four basis weights of one evaluation: u^(d)(t) = Σ_r w[r] P_{first + r}.
struct SplineBasis {
  int first = 0;  ///< index of the first control point (0 … m−1)
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
};

class ControlSpline {
 public:
  /// Number of fixed control points at the start (position, velocity and acceleration at rest).
  static constexpr int kFixedPoints = 3;

  /// @param knot_spacing Δ > 0, s
  /// @param horizon      T > 0, s (the last knot interval may end after T)
  /// @param initial      u_{−1}, n_c (rad or m)
  /// Preconditions (asserted; the scene layer validates with InputError): Δ > 0, T > 0.
  ControlSpline(double knot_spacing, double horizon, VecX initial);

  double knot_spacing() const { return knot_spacing_; }
  double horizon() const { return horizon_; }
  const VecX& initial() const { return initial_; }
  int num_intervals() const { return num_intervals_; }       ///< m
  int num_knots() const { return num_intervals_; }           ///< free control points, = m
  int num_controls() const { return static_cast<int>(initial_.size()); }  ///< n_c
  int num_variables() const { return num_knots() * num_controls(); }

  /// The basis of the d-th derivative (d = 0, 1, 2; units 1, 1/s, 1/s²) at t; t is clamped to [0, mΔ].
  SplineBasis basis(double t, int derivative) const;

  /// u^(d)(t) for the knots K (m × n_c).
  VecX evaluate(const MatX& K, double t, int derivative) const;

  /// Control point p (0 … m+2): u_{−1} for p < 3, else K.row(p − 3).
  VecX control_point(const MatX& K, int p) const;

  /// K with every free control point at u_{−1}: the robot holds its initial configuration.
  MatX held_knots() const;

 private:
  double knot_spacing_;
  double horizon_;
  VecX initial_;
  int num_intervals_;
};

}  // namespace fling
