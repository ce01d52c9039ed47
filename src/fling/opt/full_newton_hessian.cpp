// SPDX-License-Identifier: MIT
#include "fling/opt/full_newton_hessian.hpp"

#include "fling/core/error.hpp"
#include "fling/core/sparse_dense_product.hpp"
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
  const ControlDerivativesData& data = step.data;
  MatX STS = MatX::Zero(N, N);  // Σ S_iᵀ T_i S_i, its lower triangle only (T_i is symmetric: half the product)
  MatX SiT, STt, SD, SlT, CST, YT, XT;
  const auto block_row = [&](int p) {  // S_p: x_{p+1} depends on u_0 … u_p only, its first (p+1)·n_c columns
    return S.block(static_cast<Eigen::Index>(p) * nx, 0, nx, static_cast<Eigen::Index>(p + 1) * nc);
  };
  // The curvature of x_{p+1}: step p's T, plus (strain-rate damping) the own terms of the k steps after it
  // that lag x_{p+1}; so state p is multiplied out k steps later, when those are in.
  const int k = problem.model->scheme().history_size();
  const int delay = problem.model->has_strain_rate_damping() ? k : 0;
  std::vector<SpMat> curvature(static_cast<size_t>(delay + 1));
  const auto slot = [&](int p) -> SpMat& { return curvature[static_cast<size_t>(p % (delay + 1))]; };
  const auto add_curvature = [&](int p) {
    const SpMat& T = slot(p);
    const auto Sp = block_row(p);
    // S_pᵀ T as axpys of S_p's rows (contiguous in SiT): core/sparse_dense_product.hpp.
    SiT = Sp.transpose();
    STt.setZero(Sp.cols(), nx);
    add_transposed_product(T, SiT, 1.0, STt, true);  // S_pᵀ T
    STS.topLeftCorner(Sp.cols(), Sp.cols()).triangularView<Eigen::Lower>() += STt * Sp;
  };
  for (int i = 0; i < n + delay; ++i) {
    if (i < n) {
      step.evaluate(i, lambdas[i]);
      slot(i) = step.T;
      const auto Si = block_row(i);
      const Eigen::Index cols = Si.cols(), before = static_cast<Eigen::Index>(i) * nc;
      if (delay > 0 && i > 0) {
        // Strain-rate damping's lags (x_{i+1−l} is S's block row i − l; the initial history has none):
        // own terms into those states' curvature, and Σ_l S_{i−l}ᵀ C_lᵀ S_i, the x_{i+1−l}–x_{i+1} blocks, by one
        // product: YT = Σ_l S_{i−l}ᵀ C_lᵀ (axpys, as above), then YT S_i and its transpose.
        YT.setZero(before, nx);
        for (int l = 1; l <= k && i - l >= 0; ++l) {
          const SpMat& own = step.own[static_cast<size_t>(l - 1)];
          SpMat& target = slot(i - l);
          Eigen::Map<VecX>(target.valuePtr(), target.nonZeros()) += Eigen::Map<const VecX>(own.valuePtr(), own.nonZeros());
          SlT = block_row(i - l).transpose();
          CST.setZero(SlT.rows(), nx);
          add_transposed_product(step.cross[static_cast<size_t>(l - 1)], SlT, 1.0, CST, false);  // (C_l S_{i−l})ᵀ
          YT.topRows(SlT.rows()) += CST;
        }
        XT.noalias() = YT * Si;  // before × cols
        H.topLeftCorner(before, cols) += XT;
        H.topLeftCorner(cols, before) += XT.transpose();
      }
      SD.noalias() = Si.transpose() * data.d2g_xu;  // cols × n_c: S_iᵀ D_i^{xu}, the column block of u_i
      H.block(0, before, cols, nc) += SD;
      H.block(before, 0, nc, cols) += SD.transpose();
      H.block(before, before, nc, nc) += data.d2g_uu;
    }
    if (i - delay >= 0) add_curvature(i - delay);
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
