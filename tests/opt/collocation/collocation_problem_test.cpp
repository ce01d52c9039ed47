// SPDX-License-Identifier: MIT
// The collocation transcription without any NLP solver: the constraint Jacobian and the Gauss–Newton
// Hessian against central differences (BDF1 and BDF2, robot-coupled anchors, lags into the fixed
// history), and g = 0 along a rollout.
#include "fling/opt/collocation/collocation_problem.hpp"

#include <gtest/gtest.h>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "support/random.hpp"
#include "support/whip_problem.hpp"

namespace fling::testing {
namespace {

MatX dense(int rows, int cols, const std::vector<SparseEntry>& pattern, const VecX& values, bool symmetric) {
  MatX m = MatX::Zero(rows, cols);
  for (size_t e = 0; e < pattern.size(); ++e) {
    m(pattern[e].row, pattern[e].col) += values[static_cast<Eigen::Index>(e)];
    if (symmetric && pattern[e].row != pattern[e].col) m(pattern[e].col, pattern[e].row) += values[static_cast<Eigen::Index>(e)];
  }
  return m;
}

/// A point off the dynamics: the rollout of wiggled controls, then every state perturbed.
VecX perturbed_point(const Problem& p, const CollocationProblem& cp) {
  MatX U(p.num_steps, p.num_controls());
  for (int k = 0; k < p.num_steps; ++k)
    U.row(k) = (p.initial_controls + uniform_vector(p.num_controls(), -0.05, 0.05) * (k + 1)).transpose();
  Trajectory traj = simulate(p, U, false);
  EXPECT_TRUE(traj.ok());
  for (size_t k = 1; k < traj.states.size(); ++k) traj.states[k] += uniform_vector(p.num_dofs(), -1e-3, 1e-3);
  return collocation_variables(cp, traj.states, U);
}

class Collocation : public ::testing::TestWithParam<const char*> {
 protected:
  BdfScheme scheme() const { return std::string(GetParam()) == "bdf1" ? BdfScheme::bdf1() : BdfScheme::bdf2(); }
};

TEST_P(Collocation, ConstraintJacobianMatchesFiniteDifferences) {
  const Problem p = whip_problem(scheme(), 4);  // 4 steps: every lag reaches into the fixed history once
  const CollocationProblem cp(p);
  CollocationData data(cp);
  const VecX z = perturbed_point(p, cp);
  decode_variables(cp, z, data);
  VecX values(cp.jacobian_pattern().size());
  jacobian_values(cp, data, values);
  const MatX analytic = dense(cp.num_constraints(), cp.num_variables(), cp.jacobian_pattern(), values, false);
  auto g = [&](const VecX& w) {
    CollocationData d(cp);
    decode_variables(cp, w, d);
    VecX out(cp.num_constraints());
    EXPECT_TRUE(constraint_values(cp, d, out));
    return out;
  };
  const FdReport r = check_jacobian(g, z, analytic, {.step = 1e-6});
  EXPECT_TRUE(r.passes(1e-6)) << r.summary();
  // The control block is where the robot enters: it must be there and be checked.
  EXPECT_GT(analytic.rightCols(cp.num_variables() - cp.control_offset(0)).norm(), 0.0);
}

TEST_P(Collocation, GaussNewtonHessianIsTheObjectiveHessian) {
  const Problem p = whip_problem(scheme(), 4);
  const CollocationProblem cp(p);
  CollocationData data(cp);
  const VecX z = perturbed_point(p, cp);
  decode_variables(cp, z, data);
  VecX values(cp.hessian_pattern().size());
  ASSERT_TRUE(gauss_newton_hessian_values(cp, data, 2.0, values));
  for (const SparseEntry& e : cp.hessian_pattern()) ASSERT_GE(e.row, e.col) << "lower triangle only";
  const MatX analytic = dense(cp.num_variables(), cp.num_variables(), cp.hessian_pattern(), values, true);
  auto gradient = [&](const VecX& w) {
    CollocationData d(cp);
    decode_variables(cp, w, d);
    VecX out(cp.num_variables());
    objective_gradient(cp, d, out);
    return VecX(2.0 * out);
  };
  const FdReport r = check_jacobian(gradient, z, analytic, {.step = 1e-6});
  EXPECT_TRUE(r.passes(1e-6)) << r.summary();
}

TEST_P(Collocation, ARolloutSatisfiesTheConstraints) {
  const Problem p = whip_problem(scheme(), 6);
  const CollocationProblem cp(p);
  MatX U(p.num_steps, p.num_controls());
  for (int k = 0; k < p.num_steps; ++k) U.row(k) = (p.initial_controls + VecX::Constant(p.num_controls(), 0.01 * k)).transpose();
  const Trajectory traj = simulate(p, U, false);
  ASSERT_TRUE(traj.ok());
  CollocationData data(cp);
  decode_variables(cp, collocation_variables(cp, traj.states, U), data);
  VecX g(cp.num_constraints());
  ASSERT_TRUE(constraint_values(cp, data, g));
  // The step's own convergence test: ‖g_i‖₂ ≤ tolerance · f_ref.
  EXPECT_LT(constraint_violation(g).max, 1e-9 * p.model->force_scale() * 1.0001);
  EXPECT_NEAR(objective_value(p, collocation_trajectory(cp, data)), objective_value(p, trajectory_ref(p, traj, U)), 1e-14);
}

INSTANTIATE_TEST_SUITE_P(Schemes, Collocation, ::testing::Values("bdf1", "bdf2"));

}  // namespace
}  // namespace fling::testing
