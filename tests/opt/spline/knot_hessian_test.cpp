// SPDX-License-Identifier: MIT
// Newton's Hessians in the knots (opt/spline/knot_hessian.hpp) without any (n·n_c)² matrix equal the
// per-step ones pulled back, (B⊗I)ᵀ H_U (B⊗I): Gauss–Newton from the rows of S, and the exact Hessian from
// the forward pass of dX/dK with the tensor terms (both checked against differences in U elsewhere:
// full_hessian_test.cpp, newton_solver_test.cpp).
#include <gtest/gtest.h>

#include <memory>

#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/spline/knot_hessian.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/sim/bdf.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"
#include "support/whip_problem.hpp"

namespace fling::testing {
namespace {

TEST(KnotHessian, PulledBackSensitivitiesGiveThePerStepHessiansInTheKnots) {
  for (const int damping : {0, 1, 2})
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const int steps = 10;  // h = 25 ms
    // With viscous damping the lag blocks are (c_l/h²)M + (b_l/h)D, sparse instead of diagonal; with
    // strain-rate damping they depend on the states, and the tensor terms gain the lags' cross terms.
    Problem p = damping == 1   ? with_viscosity(whip_problem(scheme, steps), yumi_hanging_rod().mesh, 20.0)
                : damping == 2 ? with_strain_rate_viscosity(whip_problem(scheme, steps), yumi_hanging_rod().mesh, 200.0)
                               : whip_problem(scheme, steps);
    for (const double spacing : {0.025, 0.06}) {  // knots at every step; every 2.4 steps, a partial last interval
      p.spline = std::make_shared<const ControlSpline>(spacing, steps * p.time_step(), p.initial_controls);
      const SplineSamples map = problem_step_samples(p);
      MatX K = p.spline->held_knots();
      for (Eigen::Index j = 0; j < K.rows(); ++j)
        K.row(j) += uniform_vector(p.num_controls(), -0.1, 0.1).transpose() * static_cast<double>(j + 1) / K.rows();
      const MatX U = sample(map, *p.spline, K);
      Trajectory traj = simulate(p, U, true);
      ASSERT_TRUE(traj.ok());
      const ObjectiveDerivatives d = objective_derivatives(p, trajectory_ref(p, traj, U), true);
      const TrajectoryLinearization lin = linearize(p, traj, U);
      std::vector<VecX> lambdas;
      adjoint_gradient(p, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
      const MatX S = sensitivity_matrix(p, traj, lin);
      const MatX H_gn = gauss_newton_hessian(S, d);
      const MatX gn_ref = pull_hessian(map, H_gn);
      const MatX full_ref = pull_hessian(map, H_gn + adjoint_tensor_terms(p, traj, U, S, lambdas));

      const std::vector<int> rows = hessian_state_rows(d);
      const MatX gn = knot_gauss_newton_hessian(map, sensitivity_rows(p, traj, lin, rows), rows, d);
      const KnotHessians k = knot_newton_hessians(p, traj, U, lin, d, lambdas, map);
      ASSERT_EQ(gn.rows(), K.size());
      const double tol = 1e-10;
      EXPECT_LE((gn - gn_ref).norm(), tol * gn_ref.norm()) << scheme.name << (damping == 1 ? " viscous" : damping == 2 ? " strain-rate" : "") << " spacing " << spacing;
      // From the curvature's range (the tip's mean terms: fewer combinations than rows).
      const ObjectiveCurvature curvature = objective_curvature(d);
      EXPECT_LT(curvature.basis.cols(), curvature.basis.rows());
      const MatX gn_projected = knot_gauss_newton_hessian(
          map, sensitivity_combinations(p, traj, lin, curvature.rows, curvature.basis), curvature, d);
      EXPECT_LE((gn_projected - gn_ref).norm(), tol * gn_ref.norm()) << scheme.name << (damping == 1 ? " viscous" : damping == 2 ? " strain-rate" : "") << " spacing " << spacing;
      EXPECT_LE((k.gauss_newton - gn_ref).norm(), tol * gn_ref.norm()) << scheme.name << (damping == 1 ? " viscous" : damping == 2 ? " strain-rate" : "") << " spacing " << spacing;
      EXPECT_LE((k.full - full_ref).norm(), tol * full_ref.norm()) << scheme.name << (damping == 1 ? " viscous" : damping == 2 ? " strain-rate" : "") << " spacing " << spacing;
      EXPECT_GT((full_ref - gn_ref).norm(), 1e-6 * gn_ref.norm());  // the tensor terms are there
    }
  }
}

}  // namespace
}  // namespace fling::testing
