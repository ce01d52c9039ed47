// SPDX-License-Identifier: MIT
#pragma once
#include <vector>

#include "fling/opt/objective_derivatives.hpp"

namespace fling {

/// The Gauss–Newton Hessian of the reduced objective (Eq. 11):
///   H = Sᵀ ∂²O/∂X² S + Sᵀ ∂²O/∂X∂U + (∂²O/∂X∂U)ᵀ S + ∂²O/∂U²,
/// dropping the tensor terms of Eq. 10 (those weighted by the adjoint λ). n·n_c square, symmetric.
MatX gauss_newton_hessian(const MatX& S, const ObjectiveDerivatives& d);

/// The state rows that ∂²O/∂X² or ∂²O/∂X∂U touch (ascending): only these rows of S enter Eq. 11.
std::vector<int> hessian_state_rows(const ObjectiveDerivatives& d);

/// Eq. 11 from the rows of S that matter (`S_rows` = the rows `rows` of S, e.g. from sensitivity_rows):
/// the same matrix as gauss_newton_hessian, without forming S.
MatX gauss_newton_hessian(const MatX& S_rows, const std::vector<int>& rows, const ObjectiveDerivatives& d);

/// ∂²O/∂X² restricted to `rows` (|rows| square) and ∂²O/∂X∂U to those rows (|rows| × n·n_c), dense.
void restricted_objective_hessian(const std::vector<int>& rows, const ObjectiveDerivatives& d, MatX& Oxx, MatX& Oxu);

}  // namespace fling
