// SPDX-License-Identifier: MIT
#include "fling/opt/full_newton_hessian.hpp"

#include "fling/core/error.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {

StepTensorTerms::StepTensorTerms(const Problem& p, const Trajectory& t, const MatX& controls)
    : problem(p),
      traj(t),
      U(controls),
      points_data(*p.points),
      data(*p.model, *p.points),
      T(p.model->pattern().hessian_structure()) {}

void StepTensorTerms::evaluate(int i, const VecX& lambda) {
  const StepModel& model = *problem.model;
  const VecX& x = traj.states[i + 1];
  robot_points_forward(*problem.points, U.row(i).transpose(), points_data);
  robot_points_jacobian(*problem.points, points_data);
  control_jacobian(model, x, points_data, data);
  control_second_derivatives(model, *problem.points, x, lambda, points_data, data);
  assemble_hessian_directional(model.system(), model.pattern(), x, points_data.a, lambda, T, scratch);
  if (model.has_strain_rate_damping()) {
    std::vector<const VecX*> states(static_cast<size_t>(model.scheme().history_size()) + 1);
    for (size_t l = 0; l < states.size(); ++l) states[l] = &traj.state(i + 1 - static_cast<int>(l));
    model.add_strain_rate_tensor_terms(states, lambda, T, cross, own, scratch);
  }
}

MatX adjoint_tensor_terms(const Problem& problem, const Trajectory& traj, const MatX& U, const MatX& S,
                          const std::vector<VecX>& lambdas) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const Eigen::Index N = static_cast<Eigen::Index>(n) * nc;
  FLING_CHECK(traj.ok() && traj.num_steps() == n, "", "trajectory", "", "the tensor terms need a complete rollout");
  FLING_CHECK(U.rows() == n && U.cols() == nc, "", "controls", std::to_string(U.rows()) + "x" + std::to_string(U.cols()),
              "expected ", n, " × ", nc);
  FLING_CHECK(S.rows() == static_cast<Eigen::Index>(n) * nx && S.cols() == N, "", "sensitivity", "",
              "expected an n·#x × n·n_c matrix");
  FLING_CHECK(static_cast<int>(lambdas.size()) == n, "", "lambdas", std::to_string(lambdas.size()), "expected ", n,
              " adjoint vectors");
  MatX H = MatX::Zero(N, N);
  StepTensorTerms step(problem, traj, U);
  const SpMat& T = step.T;
  const ControlDerivativesData& data = step.data;
  MatX STS = MatX::Zero(N, N);  // Σ S_iᵀ T_i S_i, its lower triangle only (T_i is symmetric: half the product)
  MatX SiT, STt, SD, CS, SCS;
  for (int i = 0; i < n; ++i) {
    step.evaluate(i, lambdas[i]);
    // x_{i+1} depends on u_0 … u_i only: S_i's first (i+1)·n_c columns.
    const Eigen::Index cols = static_cast<Eigen::Index>(i + 1) * nc;
    const Eigen::Ref<const MatX> Si = S.block(static_cast<Eigen::Index>(i) * nx, 0, nx, cols);
    // S_iᵀ T as axpys of S_i's rows (contiguous in SiT), one per entry of T: Eigen's sparse × dense
    // product walks S_i's columns entry by entry instead, unvectorized (docs/benchmarks.md).
    SiT = Si.transpose();
    STt.setZero(cols, nx);
    for (Eigen::Index r = 0; r < T.outerSize(); ++r)
      for (SpMat::InnerIterator it(T, r); it; ++it) STt.col(r) += it.value() * SiT.col(it.index());
    STS.topLeftCorner(cols, cols).triangularView<Eigen::Lower>() += STt * Si;
    // Strain-rate damping's lag terms: x_{i+1−l} is S's block row i − l (zero for the initial history).
    for (int l = 1; l <= static_cast<int>(step.cross.size()) && i - l >= 0; ++l) {
      const Eigen::Index lag_cols = static_cast<Eigen::Index>(i - l + 1) * nc;
      const Eigen::Ref<const MatX> Sl = S.block(static_cast<Eigen::Index>(i - l) * nx, 0, nx, lag_cols);
      CS.noalias() = step.cross[static_cast<size_t>(l - 1)] * Sl;
      SCS.noalias() = Si.transpose() * CS;  // cols × lag_cols
      H.topLeftCorner(cols, lag_cols) += SCS;
      H.topLeftCorner(lag_cols, cols) += SCS.transpose();
      CS.noalias() = step.own[static_cast<size_t>(l - 1)] * Sl;
      STS.topLeftCorner(lag_cols, lag_cols).triangularView<Eigen::Lower>() += Sl.transpose() * CS;
    }
    SD.noalias() = Si.transpose() * data.d2g_xu;  // cols × n_c: S_iᵀ D_i^{xu}, the column block of u_i
    H.block(0, static_cast<Eigen::Index>(i) * nc, cols, nc) += SD;
    H.block(static_cast<Eigen::Index>(i) * nc, 0, nc, cols) += SD.transpose();
    H.block(static_cast<Eigen::Index>(i) * nc, static_cast<Eigen::Index>(i) * nc, nc, nc) += data.d2g_uu;
  }
  H += STS.selfadjointView<Eigen::Lower>();
  return 0.5 * (H + H.transpose());
}

MatX full_newton_hessian(const Problem& problem, const Trajectory& traj, const MatX& U, const MatX& S,
                         const ObjectiveDerivatives& d, const std::vector<VecX>& lambdas) {
  MatX H = gauss_newton_hessian(S, d);
  H += adjoint_tensor_terms(problem, traj, U, S, lambdas);
  return H;
}

}  // namespace fling
