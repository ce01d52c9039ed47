// SPDX-License-Identifier: MIT
// The Table I scenes that Newton must solve (issue: pendulum hits one target, rod whips one target).
#include <gtest/gtest.h>

#include "fling/opt/newton_solver.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

TEST(SceneSolve, WhipHitsItsTargetAtTheRequestedSpeed) {
  const Scene scene = load_scene(kScenes + "whip_1.json");
  const Objective objective = scene_objective(scene);
  const Problem problem = build_problem(scene, objective);
  bool held = false;
  const MatX U0 = scene_controls(scene, "", held);
  const SolveResult r = solve_newton(problem, U0);
  ASSERT_TRUE(is_converged(r.status)) << to_string(r.status);
  for (size_t k = 1; k < r.log.size(); ++k) EXPECT_LE(r.log[k].objective, r.log[k - 1].objective);
  const std::vector<TaskMetric> m = task_metrics(scene, r.trajectory.states);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_LT(m[0].distance, 1e-3) << "tip within 1 mm of the target";
  EXPECT_NEAR(m[1].speed, 3.0, 0.05) << "tip speed";
  std::printf("[whip_1] %d iterations, objective %.4e, tip distance %.2e m, tip speed %.3f m/s\n", r.iterations(),
              r.objective, m[0].distance, m[1].speed);
}

}  // namespace
}  // namespace fling
