// SPDX-License-Identifier: MIT
#pragma once
#include "fling/opt/objective_derivatives.hpp"

namespace fling {

/// The Gauss–Newton Hessian of the reduced objective (Eq. 11):
///   H = Sᵀ ∂²O/∂X² S + Sᵀ ∂²O/∂X∂U + (∂²O/∂X∂U)ᵀ S + ∂²O/∂U²,
/// dropping the tensor terms of Eq. 10 (those weighted by the adjoint λ). n·n_c square, symmetric.
MatX gauss_newton_hessian(const MatX& S, const ObjectiveDerivatives& d);

}  // namespace fling
