// SPDX-License-Identifier: MIT
#pragma once
/// The spline's values (or a derivative) at a fixed set of times as a sparse linear map of the knots:
/// row q of  u^(d)(t_q) = B_q K + f_q u_{−1}ᵀ  has at most 4 nonzeros in B (the local support of a cubic
/// B-spline), f the weight of the fixed start points. For the simulation's steps (t_q = (q+1)h) this is the
/// map U = B K + F of docs/derivatives.md; the chain rule through it is pull_gradient / pull_hessian.
#include <vector>

#include "fling/opt/spline/control_spline.hpp"

namespace fling {

struct SplineSamples {
  std::vector<double> times;  ///< t_q, s
  int derivative = 0;         ///< d
  SpMat B;                    ///< #times × m, ≤ 4 nonzeros per row
  VecX fixed;                 ///< #times: Σ of the weights of P_0, P_1, P_2 (all u_{−1})
  int num_controls = 0;       ///< n_c

  int num_samples() const { return static_cast<int>(times.size()); }
};

/// The map for u^(d) at `times` (any order, clamped to [0, mΔ]).
SplineSamples spline_samples(const ControlSpline& spline, const std::vector<double>& times, int derivative);

/// The simulation's per-step controls: u_i = u(t_{i+1}), t_{i+1} = (i+1)h, i = 0…n−1 (objective_term.hpp).
SplineSamples step_samples(const ControlSpline& spline, double time_step, int num_steps);

/// u^(d)(t_q) for every sample (#times × n_c).
MatX sample(const SplineSamples& s, const ControlSpline& spline, const MatX& K);

/// B ⊗ I_{n_c}: the Jacobian of the flattened samples (row-major, like flatten(U)) with respect to the
/// flattened knots.
SpMat flattened_jacobian(const SplineSamples& s);

/// The chain rule for a gradient: dO/dK = Bᵀ dO/dU. @param dO_dU flattened, #times·n_c; returns m·n_c.
VecX pull_gradient(const SplineSamples& s, const VecX& dO_dU);

/// The chain rule for a Hessian of the samples: (B⊗I)ᵀ H (B⊗I), m·n_c square. @param H #times·n_c square.
MatX pull_hessian(const SplineSamples& s, const MatX& H);

/// The knots whose samples are closest to U in least squares (#times × n_c): an initial guess from per-step
/// controls. Requires B of full column rank (every knot seen by a sample: Δ ≥ h).
MatX fit_knots(const SplineSamples& s, const ControlSpline& spline, const MatX& U);

/// Gauss–Legendre quadrature over [0, T] split at the knots, 3 points per piece: exact for polynomials of
/// degree ≤ 5, so ∫‖ü‖² dt (piecewise quadratic) and ∫‖u̇‖² dt (piecewise quartic) are exact.
struct SplineQuadrature {
  std::vector<double> times;    ///< s
  std::vector<double> weights;  ///< s, Σ = T
};
SplineQuadrature spline_quadrature(const ControlSpline& spline);

}  // namespace fling
