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

/// What Eq. 11 needs of the objective's curvature, in a basis Q of the range of [∂²O/∂X², ∂²O/∂X∂U] on its
/// rows: ∂²O/∂X² = Q Oxx Qᵀ and ∂²O/∂X∂U = Q Oxu there, so Eq. 11 reads S only through Qᵀ S_rows
/// (sensitivity_combinations: r adjoint right-hand sides instead of |rows|). A node set's mean (target,
/// velocity) has rank 3 on its 3·#nodes rows: the whip's tip terms of a 10×10-node face are 600 rows, rank 6.
/// Q is block diagonal over the connected components of the rows (rows coupled through a common column),
/// each block from a column-pivoted QR (directions below round-off of the block's largest pivot dropped);
/// blocks too large for a dense QR (over 2000 rows) keep all their rows.
struct ObjectiveCurvature {
  std::vector<int> rows;  ///< hessian_state_rows(d)
  MatX basis;             ///< Q, |rows| × r, orthonormal columns (r ≤ |rows|)
  MatX Oxx;               ///< Qᵀ ∂²O/∂X² Q, r × r
  MatX Oxu;               ///< Qᵀ ∂²O/∂X∂U, r × n·n_c
};
ObjectiveCurvature objective_curvature(const ObjectiveDerivatives& d);

/// Eq. 11 from P = Qᵀ S_rows (r × n·n_c; sensitivity_combinations(…, c.rows, c.basis)): the same matrix
/// as gauss_newton_hessian(S, d) up to round-off.
MatX gauss_newton_hessian(const MatX& P, const ObjectiveCurvature& c, const ObjectiveDerivatives& d);

/// ∂²O/∂X² restricted to `rows` (|rows| square) and ∂²O/∂X∂U to those rows (|rows| × n·n_c), dense.
void restricted_objective_hessian(const std::vector<int>& rows, const ObjectiveDerivatives& d, MatX& Oxx, MatX& Oxu);

}  // namespace fling
