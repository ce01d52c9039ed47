// SPDX-License-Identifier: MIT
#include "fling/opt/linearization.hpp"

#include <span>

#include "fling/core/error.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/sim/control_derivatives.hpp"

namespace fling {
namespace {

void require_factors(const Trajectory& traj, int n) {
  FLING_CHECK(traj.ok() && static_cast<int>(traj.data.size()) == n, "", "trajectory", "",
              "derivatives need a complete rollout that kept its step data");
  for (const StepData& d : traj.data)
    FLING_CHECK(d.factor_exact_at_x, "", "trajectory", "", "a step lacks its exact factorization");
}

/// The states step i reads, states[l] = x_{i+1−l} (l = 0…k): what its lag blocks depend on with
/// strain-rate damping.
class StepStates {
 public:
  StepStates(const Trajectory& traj, int k) : traj_(traj), ptr_(static_cast<size_t>(k) + 1) {}
  std::span<const VecX* const> of(int i) {
    for (size_t l = 0; l < ptr_.size(); ++l) ptr_[l] = &traj_.state(i + 1 - static_cast<int>(l));
    return ptr_;
  }

 private:
  const Trajectory& traj_;
  std::vector<const VecX*> ptr_;
};

}  // namespace

TrajectoryLinearization linearize(const Problem& problem, const Trajectory& traj, const MatX& U) {
  const int n = problem.num_steps;
  require_factors(traj, n);
  TrajectoryLinearization lin;
  lin.dg_du.resize(n);
  RobotPointsData points_data(*problem.points);
  ControlDerivativesData data(*problem.model, *problem.points);
  for (int i = 0; i < n; ++i) {
    robot_points_forward(*problem.points, U.row(i).transpose(), points_data);
    robot_points_jacobian(*problem.points, points_data);
    control_jacobian(*problem.model, traj.states[i + 1], points_data, data);
    lin.dg_du[i] = data.dg_du;
  }
  return lin;
}

VecX adjoint_gradient(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                      const VecX& dO_dX, const VecX& dO_dU, std::vector<VecX>* lambdas) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const int k = problem.model->scheme().history_size();
  const StepModel& model = *problem.model;
  std::vector<VecX> lambda(n);
  VecX rhs(nx);
  StepStates step(traj, k);
  for (int j = n - 1; j >= 0; --j) {
    // x_{j+1} enters g_j (as the unknown) and g_{j+l} (as lag l).
    rhs = -dO_dX.segment(static_cast<Eigen::Index>(j) * nx, nx);
    for (int l = 1; l <= k && j + l < n; ++l) model.add_lag_block_times(step.of(j + l), l, lambda[j + l], -1.0, rhs, true);
    traj.data[j].factor->solve(rhs, lambda[j]);  // ∂g_j/∂x_{j+1} is symmetric
  }
  VecX grad = dO_dU;
  for (int i = 0; i < n; ++i) grad.segment(static_cast<Eigen::Index>(i) * nc, nc) += lin.dg_du[i].transpose() * lambda[i];
  if (lambdas) *lambdas = std::move(lambda);
  return grad;
}

VecX total_gradient(const Problem& problem, Trajectory& traj, const MatX& U) {
  const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, traj, U), false);
  return adjoint_gradient(problem, traj, linearize(problem, traj, U), d.dO_dX, d.dO_dU);
}

MatX sensitivity_rows(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                      const std::vector<int>& rows) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const int k = problem.model->scheme().history_size();
  const Eigen::Index m = static_cast<Eigen::Index>(rows.size());
  MatX out = MatX::Zero(m, static_cast<Eigen::Index>(n) * nc);
  if (m == 0) return out;
  const StepModel& model = *problem.model;
  // The adjoint pass of adjoint_gradient with ∂O/∂X = e_r for every row at once (columns of Λ_j).
  std::vector<MatX> Lambda(n);
  MatX rhs(nx, m);
  StepStates step(traj, k);
  for (int j = n - 1; j >= 0; --j) {
    rhs.setZero();
    for (Eigen::Index c = 0; c < m; ++c)
      if (rows[c] / nx == j) rhs(rows[c] % nx, c) = -1.0;
    for (int l = 1; l <= k && j + l < n; ++l) model.add_lag_block_times(step.of(j + l), l, Lambda[j + l], -1.0, rhs, true);
    traj.data[j].factor->solve(rhs, Lambda[j]);
  }
  for (int i = 0; i < n; ++i) out.middleCols(static_cast<Eigen::Index>(i) * nc, nc) = Lambda[i].transpose() * lin.dg_du[i];
  return out;
}

MatX sensitivity_combinations(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin,
                              const std::vector<int>& rows, const MatX& W) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const int k = problem.model->scheme().history_size();
  FLING_CHECK(W.rows() == static_cast<Eigen::Index>(rows.size()), "", "W", std::to_string(W.rows()),
              "needs one row per state row");
  const Eigen::Index r = W.cols();
  MatX out = MatX::Zero(r, static_cast<Eigen::Index>(n) * nc);
  if (r == 0) return out;
  const StepModel& model = *problem.model;
  // The adjoint pass of adjoint_gradient with ∂O/∂X = the columns of W at `rows`, all at once; Λ_j is
  // needed by the k steps before it only (a ring of k + 1).
  std::vector<MatX> ring(static_cast<size_t>(k + 1));
  MatX rhs(nx, r);
  StepStates step(traj, k);
  for (int j = n - 1; j >= 0; --j) {
    rhs.setZero();
    for (size_t i = 0; i < rows.size(); ++i)
      if (rows[i] / nx == j) rhs.row(rows[i] % nx) -= W.row(static_cast<Eigen::Index>(i));
    for (int l = 1; l <= k && j + l < n; ++l)
      model.add_lag_block_times(step.of(j + l), l, ring[static_cast<size_t>((j + l) % (k + 1))], -1.0, rhs, true);
    MatX& Lambda = ring[static_cast<size_t>(j % (k + 1))];
    traj.data[j].factor->solve(rhs, Lambda);
    out.middleCols(static_cast<Eigen::Index>(j) * nc, nc) = Lambda.transpose() * lin.dg_du[j];
  }
  return out;
}

MatX sensitivity_matrix(const Problem& problem, Trajectory& traj, const TrajectoryLinearization& lin) {
  const int n = problem.num_steps, nx = problem.num_dofs(), nc = problem.num_controls();
  const int k = problem.model->scheme().history_size();
  const StepModel& model = *problem.model;
  MatX S = MatX::Zero(static_cast<Eigen::Index>(n) * nx, static_cast<Eigen::Index>(n) * nc);
  MatX rhs(nx, nc), block(nx, nc), lag_in, lag_out;
  StepStates step(traj, k);
  // Block (j, i) = dx_{j+1}/du_i: A_j S_{j,i} = −δ_{ji} ∂g_j/∂u_j − Σ_l B_l S_{j−l,i}.
  for (int j = 0; j < n; ++j) {
    // All columns i ≤ j of block row j at once: one multi right-hand-side solve.
    const Eigen::Index cols = static_cast<Eigen::Index>(j + 1) * nc;
    rhs.setZero(nx, cols);
    rhs.rightCols(nc) = -lin.dg_du[j];
    for (int l = 1; l <= k && j - l >= 0; ++l) {
      const Eigen::Index lag_cols = static_cast<Eigen::Index>(j - l + 1) * nc;
      lag_in = S.block(static_cast<Eigen::Index>(j - l) * nx, 0, nx, lag_cols);
      lag_out.setZero(nx, lag_cols);
      model.add_lag_block_times(step.of(j), l, lag_in, -1.0, lag_out, false);
      rhs.leftCols(lag_cols) += lag_out;
    }
    traj.data[j].factor->solve(rhs, block);
    S.block(static_cast<Eigen::Index>(j) * nx, 0, nx, cols) = block;
  }
  return S;
}

}  // namespace fling
