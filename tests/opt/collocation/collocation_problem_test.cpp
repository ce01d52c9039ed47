// SPDX-License-Identifier: MIT
// The collocation transcription without any NLP solver: the constraint Jacobian and the Gauss–Newton
// Hessian against central differences (BDF1 and BDF2, robot-coupled anchors, lags into the fixed
// history), and g = 0 along a rollout.
#include "fling/opt/collocation/collocation_problem.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/objective_derivatives.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_joint_limit_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"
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
/// g(z), decoded afresh: the function the constraint Jacobian is checked against.
VecX constraints_at(const CollocationProblem& cp, const VecX& z) {
  CollocationData d(cp);
  decode_variables(cp, z, d);
  VecX out(cp.num_constraints());
  EXPECT_TRUE(constraint_values(cp, d, out));
  return out;
}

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
  auto g = [&](const VecX& w) { return constraints_at(cp, w); };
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

// ∇²L = σ∇²O + Σ_i ∇²(λ_iᵀg_i) against differences of ∇L = σ∇O + Jᵀλ, with random multipliers.
TEST_P(Collocation, ExactLagrangianHessianMatchesFiniteDifferences) {
  const Problem p = whip_problem(scheme(), 3);
  const CollocationProblem cp(p, CollocationHessian::exact);
  CollocationData data(cp);
  const VecX z = perturbed_point(p, cp);
  const VecX lambda = uniform_vector(cp.num_constraints(), -1, 1);
  decode_variables(cp, z, data);
  VecX values(cp.hessian_pattern().size());
  ASSERT_TRUE(lagrangian_hessian_values(cp, data, 0.5, lambda, values));
  const MatX analytic = dense(cp.num_variables(), cp.num_variables(), cp.hessian_pattern(), values, true);
  auto lagrangian_gradient = [&](const VecX& w) {
    CollocationData d(cp);
    decode_variables(cp, w, d);
    VecX grad(cp.num_variables()), jac(cp.jacobian_pattern().size());
    objective_gradient(cp, d, grad);
    jacobian_values(cp, d, jac);
    const MatX J = dense(cp.num_constraints(), cp.num_variables(), cp.jacobian_pattern(), jac, false);
    return VecX(0.5 * grad + J.transpose() * lambda);
  };
  const FdReport r = check_jacobian(lagrangian_gradient, z, analytic, {.step = 1e-6});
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

TEST_P(Collocation, ViscousConstraintJacobianMatchesFiniteDifferences) {
  // Viscous damping makes the lag blocks (c_l/h²)M + (b_l/h)D sparse in the Hessian's pattern.
  const Problem p = with_viscosity(whip_problem(scheme(), 4), yumi_hanging_rod().mesh, 20.0);
  const CollocationProblem cp(p);
  const VecX z = perturbed_point(p, cp);
  CollocationData d(cp);
  decode_variables(cp, z, d);
  VecX values(static_cast<Eigen::Index>(cp.jacobian_pattern().size()));
  jacobian_values(cp, d, values);
  const MatX J = dense(cp.num_constraints(), cp.num_variables(), cp.jacobian_pattern(), values, false);
  const FdReport r = check_jacobian([&](const VecX& v) { return constraints_at(cp, v); }, z, J, {.step = 1e-6});
  EXPECT_TRUE(r.passes(1e-6)) << r.summary();
}

INSTANTIATE_TEST_SUITE_P(Schemes, Collocation, ::testing::Values("bdf1", "bdf2"));

// The pendulum's cable is the one energy whose ∇ₓW is nonlinear in the anchors: d2g_xu ≠ 0.
TEST(Collocation, PendulumJacobianAndExactHessianMatchFiniteDifferences) {
  const Problem p = pendulum_problem(3, Vec3(0.05, -0.03, 0.02), 1e-2);
  const CollocationProblem cp(p, CollocationHessian::exact);
  const VecX z = perturbed_point(p, cp);
  const VecX lambda = uniform_vector(cp.num_constraints(), -1, 1);
  auto jacobian = [&](const VecX& w) {
    CollocationData d(cp);
    decode_variables(cp, w, d);
    VecX jac(cp.jacobian_pattern().size());
    jacobian_values(cp, d, jac);
    return dense(cp.num_constraints(), cp.num_variables(), cp.jacobian_pattern(), jac, false);
  };
  auto g = [&](const VecX& w) { return constraints_at(cp, w); };
  const FdReport rj = check_jacobian(g, z, jacobian(z), {.step = 1e-6});
  EXPECT_TRUE(rj.passes(1e-6)) << rj.summary();
  CollocationData data(cp);
  decode_variables(cp, z, data);
  VecX values(cp.hessian_pattern().size());
  ASSERT_TRUE(lagrangian_hessian_values(cp, data, 1.0, lambda, values));
  auto lagrangian_gradient = [&](const VecX& w) {
    CollocationData d(cp);
    decode_variables(cp, w, d);
    VecX grad(cp.num_variables());
    objective_gradient(cp, d, grad);
    return VecX(grad + jacobian(w).transpose() * lambda);
  };
  const FdReport rh = check_jacobian(lagrangian_gradient, z,
                                     dense(cp.num_variables(), cp.num_variables(), cp.hessian_pattern(), values, true),
                                     {.step = 1e-6});
  EXPECT_TRUE(rh.passes(1e-6)) << rh.summary();
}

// Spline controls substituted (U = B K + F, z = (X, K)): the constraint Jacobian ∂g/∂(X, K), the objective's
// gradient (with the spline terms), its Hessian and the exact Lagrangian Hessian in the knots, each against
// central differences; knots every 2 steps and every 2.5 (a partial last interval); the pendulum's cable
// (d2g_xu ≠ 0) and the whip's rod.
TEST(Collocation, SplineKnotsJacobianGradientAndHessiansMatchFiniteDifferences) {
  for (const bool pendulum : {true, false}) {
    for (const double spacing : {0.05, 0.0625}) {
      Problem p = pendulum ? pendulum_problem(8, Vec3(0.05, -0.03, 0.02), 1e-2) : whip_problem(BdfScheme::bdf2(), 6);
      p.spline = std::make_shared<const ControlSpline>(spacing, p.num_steps * p.time_step(), p.initial_controls);
      p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-3)};
      ControlLimits limits{(p.initial_controls.array() - 0.02).matrix(), (p.initial_controls.array() + 0.02).matrix(),
                           VecX::Constant(p.num_controls(), 0.3)};
      p.spline_terms.push_back(std::make_shared<SplineJointLimitTerm>(*p.spline, limits, 0.0, 50.0, true, 0.01));
      const CollocationProblem cp(p, CollocationHessian::exact);
      ASSERT_EQ(cp.num_control_rows(), p.spline->num_knots());
      MatX K = p.spline->held_knots();
      for (Eigen::Index j = 0; j < K.rows(); ++j)
        K.row(j) += uniform_vector(p.num_controls(), -0.05, 0.05).transpose() * static_cast<double>(j + 1) / K.rows();
      Trajectory traj = simulate(p, sample(problem_step_samples(p), *p.spline, K), false);
      ASSERT_TRUE(traj.ok());
      for (size_t k = 1; k < traj.states.size(); ++k) traj.states[k] += uniform_vector(p.num_dofs(), -1e-3, 1e-3);
      const VecX z = collocation_variables(cp, traj.states, K);
      const std::string what = std::string(pendulum ? "pendulum" : "whip") + " spacing " + std::to_string(spacing);

      auto jacobian = [&](const VecX& w) {
        CollocationData d(cp);
        decode_variables(cp, w, d);
        VecX jac(cp.jacobian_pattern().size());
        jacobian_values(cp, d, jac);
        return dense(cp.num_constraints(), cp.num_variables(), cp.jacobian_pattern(), jac, false);
      };
      auto gradient = [&](const VecX& w) {
        CollocationData d(cp);
        decode_variables(cp, w, d);
        VecX grad(cp.num_variables());
        objective_gradient(cp, d, grad);
        return grad;
      };
      auto objective = [&](const VecX& w) {
        CollocationData d(cp);
        decode_variables(cp, w, d);
        return collocation_objective(cp, d);
      };
      const FdReport rj = check_jacobian([&](const VecX& w) { return constraints_at(cp, w); }, z, jacobian(z), {.step = 1e-6});
      EXPECT_TRUE(rj.passes(1e-6)) << what << ": " << rj.summary();
      EXPECT_GT(jacobian(z).rightCols(cp.num_variables() - cp.control_offset(0)).norm(), 0.0);
      const FdReport rg = check_gradient(objective, z, gradient(z), {.step = 1e-6});
      EXPECT_TRUE(rg.passes(1e-6)) << what << ": " << rg.summary();

      CollocationData data(cp);
      decode_variables(cp, z, data);
      VecX values(cp.hessian_pattern().size());
      ASSERT_TRUE(gauss_newton_hessian_values(cp, data, 1.0, values)) << what;
      const FdReport ro = check_jacobian(gradient, z, dense(cp.num_variables(), cp.num_variables(), cp.hessian_pattern(), values, true),
                                         {.step = 1e-6});
      EXPECT_TRUE(ro.passes(1e-6)) << what << ": " << ro.summary();
      const VecX lambda = uniform_vector(cp.num_constraints(), -1, 1);
      ASSERT_TRUE(lagrangian_hessian_values(cp, data, 1.0, lambda, values)) << what;
      auto lagrangian_gradient = [&](const VecX& w) { return VecX(gradient(w) + jacobian(w).transpose() * lambda); };
      const FdReport rh = check_jacobian(lagrangian_gradient, z,
                                         dense(cp.num_variables(), cp.num_variables(), cp.hessian_pattern(), values, true),
                                         {.step = 1e-6});
      EXPECT_TRUE(rh.passes(1e-6)) << what << ": " << rh.summary();
    }
  }
}

}  // namespace
}  // namespace fling::testing
