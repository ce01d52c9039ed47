// SPDX-License-Identifier: MIT
#include "fling/opt/gauss_newton.hpp"

#include <Eigen/QR>
#include <numeric>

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

namespace {

int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

ObjectiveCurvature objective_curvature(const ObjectiveDerivatives& d) {
  ObjectiveCurvature c;
  c.rows = hessian_state_rows(d);
  const Eigen::Index m = static_cast<Eigen::Index>(c.rows.size());
  MatX Oxx, Oxu;
  restricted_objective_hessian(c.rows, d, Oxx, Oxu);
  // Connected components of the rows: two rows are coupled when a column of [Oxx Oxu] has both.
  std::vector<int> parent(static_cast<size_t>(m));
  std::iota(parent.begin(), parent.end(), 0);
  const auto join_column = [&](const MatX& A, Eigen::Index col) {
    int first = -1;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (A(i, col) == 0.0) continue;
      if (first < 0) first = find_root(parent, static_cast<int>(i));
      else parent[find_root(parent, static_cast<int>(i))] = first = find_root(parent, first);
    }
  };
  for (Eigen::Index col = 0; col < m; ++col) join_column(Oxx, col);
  for (Eigen::Index col = 0; col < Oxu.cols(); ++col) join_column(Oxu, col);
  std::vector<std::vector<int>> components;  // rows (local indices, ascending), by first row
  std::vector<int> component_of(static_cast<size_t>(m), -1);
  for (int i = 0; i < m; ++i) {
    const int root = find_root(parent, i);
    if (component_of[root] < 0) {
      component_of[root] = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[component_of[root]].push_back(i);
  }
  // Each component's basis, side by side in Q (block diagonal up to the rows' order).
  constexpr Eigen::Index kLargestDenseBlock = 2000;
  std::vector<std::pair<const std::vector<int>*, MatX>> blocks;
  Eigen::Index r = 0;
  for (const std::vector<int>& rows : components) {
    const Eigen::Index mc = static_cast<Eigen::Index>(rows.size());
    MatX Q;
    if (mc == 1 || mc > kLargestDenseBlock) {
      Q = MatX::Identity(mc, mc);
    } else {
      std::vector<Eigen::Index> cols;  // the component's columns of Oxu
      for (Eigen::Index col = 0; col < Oxu.cols(); ++col)
        for (int i : rows)
          if (Oxu(i, col) != 0.0) {
            cols.push_back(col);
            break;
          }
      MatX A(mc, mc + static_cast<Eigen::Index>(cols.size()));
      for (Eigen::Index a = 0; a < mc; ++a) {
        for (Eigen::Index b = 0; b < mc; ++b) A(a, b) = Oxx(rows[a], rows[b]);
        for (size_t b = 0; b < cols.size(); ++b) A(a, mc + static_cast<Eigen::Index>(b)) = Oxu(rows[a], cols[b]);
      }
      const Eigen::ColPivHouseholderQR<MatX> qr(A);
      const Eigen::Index rank = qr.rank();
      Q = MatX(qr.householderQ()).leftCols(rank);
    }
    r += Q.cols();
    blocks.emplace_back(&rows, std::move(Q));
  }
  c.basis = MatX::Zero(m, r);
  Eigen::Index col = 0;
  for (const auto& [rows, Q] : blocks) {
    for (Eigen::Index a = 0; a < Q.rows(); ++a) c.basis.row((*rows)[a]).segment(col, Q.cols()) = Q.row(a);
    col += Q.cols();
  }
  c.Oxx = c.basis.transpose() * Oxx * c.basis;
  c.Oxu = c.basis.transpose() * Oxu;
  return c;
}

MatX gauss_newton_hessian(const MatX& P, const ObjectiveCurvature& c, const ObjectiveDerivatives& d) {
  const MatX OP = c.Oxx * P;
  MatX H = P.transpose() * OP;
  const MatX XUtP = c.Oxu.transpose() * P;
  H += XUtP + XUtP.transpose();
  H += d.d2O_dU2;
  return 0.5 * (H + H.transpose());
}

}  // namespace fling
