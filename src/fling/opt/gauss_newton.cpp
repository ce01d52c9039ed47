// SPDX-License-Identifier: MIT
#include "fling/opt/gauss_newton.hpp"

namespace fling {

MatX gauss_newton_hessian(const MatX& S, const ObjectiveDerivatives& d) {
  // Only the rows of S that ∂²O/∂X² and ∂²O/∂X∂U touch contribute: Sᵀ (∂²O/∂X²) S over all n·#x rows cost
  // (n·#x)·(n·n_c)² flops for a few targets' nodes (2.3 GFlop per iteration on the one-arm cloth).
  const std::vector<int> rows = hessian_state_rows(d);
  MatX S_rows(static_cast<Eigen::Index>(rows.size()), S.cols());
  for (size_t r = 0; r < rows.size(); ++r) S_rows.row(static_cast<Eigen::Index>(r)) = S.row(rows[r]);
  return gauss_newton_hessian(S_rows, rows, d);
}

std::vector<int> hessian_state_rows(const ObjectiveDerivatives& d) {
  std::vector<char> used(static_cast<size_t>(d.d2O_dX2.rows()), 0);
  for (int c = 0; c < d.d2O_dX2.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dX2, c); it; ++it) used[it.row()] = used[it.col()] = 1;
  for (int c = 0; c < d.d2O_dXdU.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dXdU, c); it; ++it) used[it.row()] = 1;
  std::vector<int> rows;
  for (size_t r = 0; r < used.size(); ++r)
    if (used[r]) rows.push_back(static_cast<int>(r));
  return rows;
}

void restricted_objective_hessian(const std::vector<int>& rows, const ObjectiveDerivatives& d, MatX& Oxx, MatX& Oxu) {
  const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
  std::vector<int> position(static_cast<size_t>(d.d2O_dX2.rows()), -1);
  for (Eigen::Index i = 0; i < m; ++i) position[rows[i]] = static_cast<int>(i);
  Oxx = MatX::Zero(m, m);
  for (int c = 0; c < d.d2O_dX2.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dX2, c); it; ++it) Oxx(position[it.row()], position[it.col()]) += it.value();
  Oxu = MatX::Zero(m, d.d2O_dXdU.cols());
  for (int c = 0; c < d.d2O_dXdU.outerSize(); ++c)
    for (SpMat::InnerIterator it(d.d2O_dXdU, c); it; ++it) Oxu(position[it.row()], c) += it.value();
}

MatX gauss_newton_hessian(const MatX& S_rows, const std::vector<int>& rows, const ObjectiveDerivatives& d) {
  // Restrict ∂²O/∂X² and ∂²O/∂X∂U to the rows (and columns) that S_rows holds.
  MatX Oxx, Oxu;
  restricted_objective_hessian(rows, d, Oxx, Oxu);
  const MatX OS = Oxx * S_rows;
  MatX H = S_rows.transpose() * OS;
  const MatX XUtS = Oxu.transpose() * S_rows;
  H += XUtS + XUtS.transpose();
  H += d.d2O_dU2;
  return 0.5 * (H + H.transpose());
}

}  // namespace fling
