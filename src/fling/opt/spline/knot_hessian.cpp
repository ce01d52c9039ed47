// SPDX-License-Identifier: MIT
#include "fling/opt/spline/knot_hessian.hpp"

#include <algorithm>
#include <cassert>

#include "fling/core/error.hpp"
#include "fling/core/sparse_dense_product.hpp"
#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"

namespace fling {
namespace {

using RowSpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// H_GN,K from sensitivities already in the knots' columns (SK_rows, |rows| × m·n_c, or Qᵀ S_K at the rows)
/// and the objective's curvature on them (Oxx, Oxu: restricted_objective_hessian's, or ObjectiveCurvature's).
MatX gauss_newton_from_knot_rows(const SplineSamples& map, const MatX& SK_rows, const MatX& Oxx, const MatX& Oxu,
                                 const ObjectiveDerivatives& d) {
  const SpMat J = flattened_jacobian(map);  // B⊗I, n·n_c × m·n_c
  const MatX OS = Oxx * SK_rows;
  MatX H = SK_rows.transpose() * OS;
  const MatX OxuJ = Oxu * J;
  const MatX XUtS = OxuJ.transpose() * SK_rows;
  H += XUtS + XUtS.transpose();
  const SpMat UUJ = d.d2O_dU2 * J;
  H += SpMat(J.transpose() * UUJ);
  return 0.5 * (H + H.transpose());
}

}  // namespace

MatX knot_gauss_newton_hessian(const SplineSamples& map, const MatX& S_rows, const std::vector<int>& rows,
                               const ObjectiveDerivatives& d) {
  const MatX SK_rows = S_rows * flattened_jacobian(map);  // dense × sparse, linear in n
  MatX Oxx, Oxu;
  restricted_objective_hessian(rows, d, Oxx, Oxu);
  return gauss_newton_from_knot_rows(map, SK_rows, Oxx, Oxu, d);
}

MatX knot_gauss_newton_hessian(const SplineSamples& map, const MatX& P, const ObjectiveCurvature& c,
                               const ObjectiveDerivatives& d) {
  const MatX PK = P * flattened_jacobian(map);
  return gauss_newton_from_knot_rows(map, PK, c.Oxx, c.Oxu, d);
}

KnotHessians knot_newton_hessians(const Problem& problem, Trajectory& traj, const MatX& U,
                                  const TrajectoryLinearization& lin, const ObjectiveDerivatives& d,
                                  const std::vector<VecX>& lambdas, const SplineSamples& map) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const int k = problem.model->scheme().history_size();
  FLING_CHECK(traj.ok() && traj.num_steps() == n && static_cast<int>(lambdas.size()) == n &&
                  map.B.rows() == n && map.num_controls == nc,
              "", "trajectory", "", "the knot Hessians need a complete rollout, its adjoint and the step map");
  const RowSpMat B = map.B;  // row i: the knots that move u_i
  const Eigen::Index NK = static_cast<Eigen::Index>(B.cols()) * nc;
  // width[i]: S_K,i is zero beyond the columns of the last knot any of u_0 … u_i reads.
  std::vector<Eigen::Index> width(static_cast<size_t>(n));
  Eigen::Index last = 0;
  for (int i = 0; i < n; ++i) {
    for (RowSpMat::InnerIterator it(B, i); it; ++it) last = std::max<Eigen::Index>(last, (it.col() + 1) * nc);
    width[i] = last;
  }
  const std::vector<int> rows = hessian_state_rows(d);
  MatX SK_rows = MatX::Zero(static_cast<Eigen::Index>(rows.size()), NK);
  MatX H = MatX::Zero(NK, NK);
  const StepModel& model = *problem.model;
  StepTensorTerms step(problem, traj, U);
  std::vector<MatX> ring(static_cast<size_t>(k + 1));  // S_K,i for the last k + 1 steps
  MatX rhs, SD, lag_out, SlT, CST, YT, XT, SpT, STt;
  std::vector<const VecX*> states(static_cast<size_t>(k) + 1);
  // The curvature of x_{p+1} (step p's T plus, with strain-rate damping, the own terms of the k steps that
  // lag it) is multiplied out k steps later, when it is complete (full_newton_hessian.cpp, the same order).
  const int delay = model.has_strain_rate_damping() ? k : 0;
  std::vector<SpMat> curvature(static_cast<size_t>(delay + 1));
  const auto slot = [&](int p) -> SpMat& { return curvature[static_cast<size_t>(p % (delay + 1))]; };
  size_t next_row = 0;
  for (int i = 0; i < n + delay; ++i) {
    if (i < n) {
      const Eigen::Index w = width[i];
      rhs.setZero(nx, w);
      for (RowSpMat::InnerIterator it(B, i); it; ++it) rhs.middleCols(it.col() * nc, nc) -= it.value() * lin.dg_du[i];
      for (size_t l = 0; l < states.size(); ++l) states[l] = &traj.state(i + 1 - static_cast<int>(l));
      for (int l = 1; l <= k && i - l >= 0; ++l) {
        const MatX& before = ring[static_cast<size_t>((i - l) % (k + 1))];
        lag_out.setZero(nx, before.cols());
        model.add_lag_block_times(states, l, before, -1.0, lag_out, false);  // B_l of step i
        rhs.leftCols(before.cols()) += lag_out;
      }
      MatX& Si = ring[static_cast<size_t>(i % (k + 1))];
      traj.data[i].factor->solve(rhs, Si);
      // The rows the objective's curvature reads (ascending, so those of x_{i+1} come next).
      for (; next_row < rows.size() && rows[next_row] / nx == i; ++next_row)
        SK_rows.row(static_cast<Eigen::Index>(next_row)).head(w) = Si.row(rows[next_row] % nx);
      // The tensor terms of step i.
      step.evaluate(i, lambdas[i]);
      slot(i) = step.T;
      if (delay > 0 && i > 0) {  // strain-rate damping's lags: own terms, and Σ_l S_K,iᵀ C_l S_K,i−l by one product
        YT.setZero(width[i - 1], nx);
        for (int l = 1; l <= k && i - l >= 0; ++l) {
          const SpMat& own = step.own[static_cast<size_t>(l - 1)];
          SpMat& target = slot(i - l);
          Eigen::Map<VecX>(target.valuePtr(), target.nonZeros()) += Eigen::Map<const VecX>(own.valuePtr(), own.nonZeros());
          SlT = ring[static_cast<size_t>((i - l) % (k + 1))].transpose();
          CST.setZero(SlT.rows(), nx);
          add_transposed_product(step.cross[static_cast<size_t>(l - 1)], SlT, 1.0, CST, false);  // (C_l S_K,i−l)ᵀ
          YT.topRows(SlT.rows()) += CST;
        }
        XT.noalias() = YT * Si;  // width[i−1] × w
        H.topLeftCorner(XT.rows(), w) += XT;
        H.topLeftCorner(w, XT.rows()) += XT.transpose();
      }
      SD.noalias() = Si.transpose() * step.data.d2g_xu;  // w × n_c
      for (RowSpMat::InnerIterator a(B, i); a; ++a) {
        const Eigen::Index qa = a.col() * nc;
        H.block(0, qa, w, nc) += a.value() * SD;
        H.block(qa, 0, nc, w) += a.value() * SD.transpose();
        for (RowSpMat::InnerIterator b(B, i); b; ++b)
          H.block(qa, b.col() * nc, nc, nc) += (a.value() * b.value()) * step.data.d2g_uu;
      }
    }
    const int p = i - delay;
    if (p >= 0) {
      const MatX& Sp = ring[static_cast<size_t>(p % (k + 1))];
      SpT = Sp.transpose();
      STt.setZero(Sp.cols(), nx);
      add_transposed_product(slot(p), SpT, 1.0, STt, true);  // S_K,pᵀ T
      H.topLeftCorner(Sp.cols(), Sp.cols()).noalias() += STt * Sp;
    }
  }
  assert(next_row == rows.size());
  KnotHessians out;
  MatX Oxx, Oxu;
  restricted_objective_hessian(rows, d, Oxx, Oxu);
  out.gauss_newton = gauss_newton_from_knot_rows(map, SK_rows, Oxx, Oxu, d);
  out.full = out.gauss_newton + 0.5 * (H + H.transpose());
  return out;
}

}  // namespace fling
