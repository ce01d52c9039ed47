// SPDX-License-Identifier: MIT
// Cost of the exact Hessian (Eq. 10) against Gauss–Newton (Eq. 11) at the whip scene's size (68-node rod,
// 40 BDF2 steps, 7 controls): a printout for docs/benchmarks.md, no timing assertions.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "fling/opt/full_newton_hessian.hpp"
#include "fling/opt/gauss_newton.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

TEST(FullHessianTiming, WhipSizedProblem) {
  const Scene scene = load_scene(kScenes + "whip_1.json");
  const Problem problem = build_problem(scene, scene_objective(scene));
  bool held = false;
  const MatX U = scene_controls(scene, "", held);
  Trajectory traj = simulate(problem, U, true);
  ASSERT_TRUE(traj.ok());
  double t_shared = 1e300, t_gn = 1e300, t_tensor = 1e300;
  MatX H_gn, H_tensor;
  for (int repeat = 0; repeat < 3; ++repeat) {
    auto t0 = Clock::now();
    const ObjectiveDerivatives d = objective_derivatives(problem, trajectory_ref(problem, traj, U), true);
    const TrajectoryLinearization lin = linearize(problem, traj, U);
    std::vector<VecX> lambdas;
    adjoint_gradient(problem, traj, lin, d.dO_dX, d.dO_dU, &lambdas);
    const MatX S = sensitivity_matrix(problem, traj, lin);
    t_shared = std::min(t_shared, since(t0));
    t0 = Clock::now();
    H_gn = gauss_newton_hessian(S, d);
    t_gn = std::min(t_gn, since(t0));
    t0 = Clock::now();
    H_tensor = adjoint_tensor_terms(problem, traj, U, S, lambdas);
    t_tensor = std::min(t_tensor, since(t0));
  }
  std::printf("[full_hessian timing] whip_1: %d nodes, %d steps, %d controls (H %ld^2)\n",
              problem.model->system().num_nodes(), problem.num_steps, problem.num_controls(),
              static_cast<long>(H_gn.rows()));
  std::printf("[full_hessian timing] derivatives, adjoint and S (shared): %.1f ms; H_GN: %.1f ms; "
              "tensor terms: %.1f ms (H_full = H_GN + tensor: %.1f ms)\n",
              1e3 * t_shared, 1e3 * t_gn, 1e3 * t_tensor, 1e3 * (t_gn + t_tensor));
  std::printf("[full_hessian timing] |tensor terms| / |H_GN| = %.3e\n", H_tensor.norm() / H_gn.norm());
  EXPECT_TRUE(H_tensor.allFinite());
}

}  // namespace
}  // namespace fling
