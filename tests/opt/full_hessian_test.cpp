// SPDX-License-Identifier: MIT
// The exact Hessian of the reduced objective (Eq. 10): Gauss–Newton plus the adjoint-weighted tensor terms,
// against central differences of the adjoint gradient, on the robot-carried systems with both schemes; and
// the Newton solver with the exact Hessian.
#include "fling/opt/full_newton_hessian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fling/core/finite_diff.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/newton_solver.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"
#include "support/test_objective_terms.hpp"

namespace fling::testing {
namespace {

struct FullHessianCase {
  std::string name;
  CarriedSystem (*system)();
  bool bdf2;
  double time_step;
  double strain_rate_viscosity = 0;  ///< Pa·s: the damping's lag tensor terms too
};
void PrintTo(const FullHessianCase& c, std::ostream* os) { *os << c.name; }

class FullHessian : public ::testing::TestWithParam<FullHessianCase> {};

VecX flatten(const MatX& U) {
  VecX v(U.size());
  for (Eigen::Index k = 0; k < U.rows(); ++k) v.segment(k * U.cols(), U.cols()) = U.row(k).transpose();
  return v;
}
MatX unflatten(const VecX& v, int rows, int cols) {
  MatX U(rows, cols);
  for (int k = 0; k < rows; ++k) U.row(k) = v.segment(k * cols, cols).transpose();
  return U;
}

TEST_P(FullHessian, MatchesFiniteDifferencesOfTheAdjointGradientWhereGaussNewtonDoesNot) {
  const FullHessianCase& fc = GetParam();
  const CarriedSystem c = fc.system();
  const BdfScheme scheme = fc.bdf2 ? BdfScheme::bdf2() : BdfScheme::bdf1();
  const int steps = 4;
  Problem p = carried_problem(c, scheme, fc.time_step, steps);
  if (fc.strain_rate_viscosity > 0) p = with_strain_rate_viscosity(p, c.mesh, fc.strain_rate_viscosity);
  const int nc = p.num_controls();
  MatX U(steps, nc);
  for (int k = 0; k < steps; ++k) U.row(k) = (c.u0 + uniform_vector(nc, -0.03, 0.03)).transpose();
  const Trajectory base = simulate(p, U, false);
  ASSERT_TRUE(base.ok());
  // Targets 5 cm away from the rollout (∂O/∂X ≠ 0, so λ ≠ 0), a cubic (non-constant ∂²O/∂X²), a velocity
  // term over two states and a mixed state–control term.
  const int last = c.system.num_nodes() - 1;
  p.terms.push_back(test_node_term(last, steps, base.states[steps].segment<3>(3 * last) + Vec3(0.05, -0.03, 0.04),
                                   100, 30));
  p.terms.push_back(test_node_term(0, 2, base.states[2].head<3>() + Vec3(-0.02, 0.05, 0.0), 40, 0));
  p.terms.push_back(test_velocity_term(last, 3, Vec3(0.3, -1.0, 0.5), 2.0));
  p.terms.push_back(test_control_term(1, 0, 1e-3, 0.5));

  Trajectory traj = simulate(p, U, true);
  const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
  const TrajectoryLinearization lin = linearize(p, traj, U);
  std::vector<VecX> lambdas;
  adjoint_gradient(p, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
  ASSERT_EQ(static_cast<int>(lambdas.size()), steps);
  const MatX S = sensitivity_matrix(p, traj, lin);
  const MatX H_gn = gauss_newton_hessian(S, d);
  const MatX H = full_newton_hessian(p, traj, U, S, d, lambdas);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());

  auto gradient = [&](const VecX& u) -> VecX {
    const MatX Uu = unflatten(u, steps, nc);
    Trajectory tr = simulate(p, Uu, true);
    const ObjectiveDerivatives dd = objective_derivatives(p, trajectory_ref(p, tr, Uu), false);
    return adjoint_gradient(p, tr, linearize(p, tr, Uu), dd.dO_dX, dd.dO_dU);
  };
  const MatX numeric = numeric_jacobian(gradient, flatten(U), {.step = 1e-6});
  const FdReport full = compare(H, numeric);
  const FdReport gn = compare(H_gn, numeric);
  std::printf("[full_hessian] %s: full %.2e, Gauss-Newton %.2e (relative to FD of dO/dU)\n", fc.name.c_str(),
              full.relative_error, gn.relative_error);
  EXPECT_TRUE(full.passes(1e-5)) << fc.name << ": " << full.summary();
  EXPECT_GT(gn.relative_error, 1e-2) << fc.name << ": the tensor terms should matter here";
}

INSTANTIATE_TEST_SUITE_P(
    CarriedSystems, FullHessian,
    ::testing::Values(FullHessianCase{"gripped_bar_bdf1", &yumi_gripped_bar, false, 0.01},
                      FullHessianCase{"gripped_bar_bdf2", &yumi_gripped_bar, true, 0.01},
                      FullHessianCase{"gripped_bar_strain_rate_bdf1", &yumi_gripped_bar, false, 0.01, 300.0},
                      FullHessianCase{"gripped_bar_strain_rate_bdf2", &yumi_gripped_bar, true, 0.01, 300.0},
                      FullHessianCase{"pendulum_bdf1", &yumi_tcp_pendulum, false, 0.02},
                      FullHessianCase{"pendulum_bdf2", &yumi_tcp_pendulum, true, 0.02},
                      FullHessianCase{"pendulum_smooth_cable_bdf2", +[] { return yumi_tcp_pendulum(0.01); }, true, 0.02}),
    [](const ::testing::TestParamInfo<FullHessianCase>& info) { return info.param.name; });

TEST(FullHessian, IsGaussNewtonWhenTheAdjointIsZero) {
  const CarriedSystem c = yumi_tcp_pendulum();
  Problem p = carried_problem(c, BdfScheme::bdf2(), 0.02, 3);
  p.terms.push_back(test_control_term(1, 0, 1e-2, 0.0));  // no state term: ∂O/∂X = 0, λ = 0
  const MatX U = hold_controls(p);
  Trajectory traj = simulate(p, U, true);
  const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
  const TrajectoryLinearization lin = linearize(p, traj, U);
  std::vector<VecX> lambdas;
  adjoint_gradient(p, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
  const MatX S = sensitivity_matrix(p, traj, lin);
  EXPECT_EQ(adjoint_tensor_terms(p, traj, U, S, lambdas).norm(), 0.0);
}

void print_log(const char* tag, const SolveResult& r) {
  for (const IterationLog& l : r.log)
    std::printf("[%s] iteration %2d: objective %.9e, |dO/dU| %.3e, lambda %.1e, alpha %.3g%s\n", tag, l.iteration,
                l.objective, l.gradient_norm, l.lambda, l.alpha, l.exact_hessian ? ", exact" : "");
}

NewtonSolverOptions tail_options(NewtonHessian hessian, int max_iterations) {
  NewtonSolverOptions o;
  o.hessian = hessian;
  o.relative_decrease = 0.0;  // stop on the gradient, to watch the tail
  o.gradient_tolerance = 1e-10;
  o.max_iterations = max_iterations;
  return o;
}

TEST(NewtonSolver, FullHessianHasAQuadraticTailOnThePendulum) {
  // Smoothing weight 1: the minimum keeps a residual (the target and the smoothing balance), so λ ≠ 0 there
  // and Gauss–Newton converges only linearly. Start where three Gauss–Newton iterations have brought the bob
  // near its target: from the held start the exact Hessian is strongly indefinite (the adjoint is large) and
  // the λ schedule turns `full` into a gradient-descent crawl (λ ≈ 2e4), which is what `hybrid` is for.
  const Problem p = pendulum_problem(25, Vec3(0.06, -0.04, 0.03), 1.0);
  NewtonSolverOptions warm;
  warm.max_iterations = 3;
  const MatX U0 = solve_newton(p, hold_controls(p), warm).controls;
  const SolveResult full = solve_newton(p, U0, tail_options(NewtonHessian::full, 10));
  print_log("newton full", full);
  ASSERT_EQ(full.status, SolveStatus::converged_gradient) << to_string(full.status);
  EXPECT_LE(full.iterations(), 6);
  for (size_t k = 1; k < full.log.size(); ++k) {
    EXPECT_LE(full.log[k].objective, full.log[k - 1].objective) << "iteration " << k;
    EXPECT_TRUE(full.log[k].exact_hessian);
    // Quadratic: ‖g_{k+1}‖ ≤ C‖g_k‖² (C = 1e3 here, observed 50–300) while above the round-off floor.
    if (full.log[k - 1].gradient_norm > 1e-8) {
      EXPECT_LE(full.log[k].gradient_norm, 1e3 * std::pow(full.log[k - 1].gradient_norm, 2)) << "iteration " << k;
    }
  }
  // Gauss–Newton from the same start, the same number of iterations: linear (≈ ×0.5 per iteration).
  const SolveResult gn = solve_newton(p, U0, tail_options(NewtonHessian::gauss_newton, full.iterations()));
  print_log("newton gauss-newton", gn);
  EXPECT_GT(gn.log.back().gradient_norm, 1e3 * full.log.back().gradient_norm);
  EXPECT_NEAR(gn.objective, full.objective, 1e-6 * full.objective);
}

TEST(NewtonSolver, HybridHessianConvergesFromTheHeldStart) {
  // Gauss–Newton while the exact Hessian is indefinite, the exact Hessian once it is positive definite.
  const Problem p = pendulum_problem(25, Vec3(0.06, -0.04, 0.03), 1.0);
  const SolveResult r = solve_newton(p, hold_controls(p), tail_options(NewtonHessian::hybrid, 20));
  print_log("newton hybrid", r);
  ASSERT_EQ(r.status, SolveStatus::converged_gradient) << to_string(r.status);
  EXPECT_LE(r.iterations(), 10);
  EXPECT_FALSE(r.log[1].exact_hessian);
  EXPECT_TRUE(r.log.back().exact_hessian);
  for (size_t k = 1; k < r.log.size(); ++k) EXPECT_LE(r.log[k].objective, r.log[k - 1].objective) << "iteration " << k;
}

}  // namespace
}  // namespace fling::testing
