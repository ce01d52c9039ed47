// SPDX-License-Identifier: MIT
#pragma once
/// The objective's partial derivatives over the whole trajectory, assembled from the terms' stencils.
/// Global stacking: X = (x_1, …, x_n) (x_0 is fixed), state x_k at rows (k−1)·#x; U = (u_0, …, u_{n−1}),
/// u_k at rows k·n_c.
#include "fling/opt/problem.hpp"

namespace fling {

struct ObjectiveDerivatives {
  VecX dO_dX;   ///< n·#x
  VecX dO_dU;   ///< n·n_c
  SpMat d2O_dX2;   ///< n·#x square
  SpMat d2O_dXdU;  ///< n·#x × n·n_c
  SpMat d2O_dU2;   ///< n·n_c square (banded: the controls' blocks couple neighbouring steps)
};

/// Gradient only (hessians = false) or gradient and Hessian blocks.
ObjectiveDerivatives objective_derivatives(const Problem& problem, const TrajectoryRef& t, bool hessians);

}  // namespace fling
