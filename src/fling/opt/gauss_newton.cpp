// SPDX-License-Identifier: MIT
#include "fling/opt/gauss_newton.hpp"

namespace fling {

MatX gauss_newton_hessian(const MatX& S, const ObjectiveDerivatives& d) {
  const MatX XXS = d.d2O_dX2 * S;  // sparse × dense
  MatX H = S.transpose() * XXS;
  const MatX XUtS = d.d2O_dXdU.transpose() * S;  // (∂²O/∂X∂U)ᵀ S, n·n_c square
  H += XUtS + XUtS.transpose();
  H += d.d2O_dU2;
  return 0.5 * (H + H.transpose());  // exact symmetry for the Cholesky
}

}  // namespace fling
