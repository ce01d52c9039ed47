// SPDX-License-Identifier: MIT
#pragma once
/// The objective as a function of the spline's knots (docs/derivatives.md, "Control splines"):
///
///   O(K) = Σ per-step terms(rollout(U(K)), U(K)) + Σ spline terms(K),  U(K) = B K + F,
///
/// with the chain rule dO/dK = Bᵀ dO/dU + ∂(spline terms)/∂K and, for Newton, H_K = (B⊗I)ᵀ H_U (B⊗I) + ∂²(spline
/// terms)/∂K² (B constant: the map is linear, so no second-order term of the map appears).
#include <vector>

#include "fling/opt/problem.hpp"
#include "fling/opt/spline/spline_samples.hpp"

namespace fling {

/// The problem's map U = B K + F at its steps (requires problem.spline).
SplineSamples problem_step_samples(const Problem& problem);

/// U(K) (n × n_c).
MatX knot_controls(const Problem& problem, const MatX& K);

/// Σ of the spline terms' values, each one's in `per_term` if given.
double spline_terms_value(const Problem& problem, const MatX& K, std::vector<double>* per_term = nullptr);

/// Accumulates the spline terms' gradient (m·n_c) into g.
void add_spline_terms_gradient(const Problem& problem, const MatX& K, VecX& g);

/// Accumulates the spline terms' Hessian (m·n_c square) into H.
void add_spline_terms_hessian(const Problem& problem, const MatX& K, MatX& H);

/// dO/dK (flattened, m·n_c) from dO/dU (flattened, n·n_c; e.g. the adjoint's) at K.
VecX knot_gradient(const Problem& problem, const SplineSamples& map, const MatX& K, const VecX& dO_dU);

/// K flattened row by row (the ordering of dO/dK), and back.
VecX flatten_knots(const MatX& K);
MatX unflatten_knots(const VecX& k, int num_controls);

}  // namespace fling
