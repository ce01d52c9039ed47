// SPDX-License-Identifier: MIT
// The paper's Table I experiments as scenes: each loads with the node counts of Table I, starts in static
// equilibrium well inside the joint limits, and (per scene family, with an iteration cap — REDUCED: the full
// solves are in docs/experiments.md, `make experiments`) the solvers reduce the objective and bring the
// task metrics closer to done.
#include <gtest/gtest.h>

#include <string>

#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/robot/robot_model.hpp"
#include "fling/scene/scene_problem.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

struct TableOneRow {
  const char* scene;
  int nodes, arms, steps;
  double duration;
};

class TableOne : public ::testing::TestWithParam<TableOneRow> {};

TEST_P(TableOne, SceneMatchesTheTableAndStartsAtRestInsideTheLimits) {
  const TableOneRow row = GetParam();
  const Scene scene = load_scene(kScenes + row.scene + ".json");
  EXPECT_EQ(scene.mesh.num_nodes(), row.nodes);
  EXPECT_EQ(scene.robot->num_controlled(), 7 * row.arms);
  EXPECT_EQ(scene.spec.steps, row.steps);
  EXPECT_NEAR(scene.spec.steps * scene.spec.time_step, row.duration, 1e-3);
  const ControlLimits limits = controlled_limits(*scene.robot);
  for (int j = 0; j < scene.robot->num_controlled(); ++j)  // "well inside": at least 0.5 rad from each bound
    EXPECT_GT(std::min(scene.initial_controls[j] - limits.lower[j], limits.upper[j] - scene.initial_controls[j]), 0.5) << j;
}

INSTANTIATE_TEST_SUITE_P(Scenes, TableOne,
                         ::testing::Values(TableOneRow{"pendulum_hit_1", 1, 1, 60, 0.667},
                                           TableOneRow{"pendulum_hit_2", 1, 1, 60, 1.5},
                                           TableOneRow{"pendulum_hit_4", 1, 1, 100, 1.667},
                                           TableOneRow{"whip_1", 68, 1, 40, 1.0}, TableOneRow{"whip_2", 68, 1, 40, 0.889},
                                           TableOneRow{"cloth_toss_1arm", 120, 1, 40, 0.8},
                                           TableOneRow{"cloth_toss_2arm", 160, 2, 40, 1.0},
                                           TableOneRow{"cloth_flip_2arm", 160, 2, 40, 1.0}),
                         [](const auto& info) { return std::string(info.param.scene); });

/// Σ of the task's distances (targets, placements' means) — what "closer to done" means here.
double task_distance(const Scene& scene, const Trajectory& traj) {
  double sum = 0;
  for (const TaskMetric& m : task_metrics(scene, traj.states))
    if (m.kind != "velocity") sum += m.distance;
  return sum;
}

/// A capped solve reduces O and the task distance by `factor` from the initial guess (hold the initial pose).
void expect_progress(const std::string& name, bool ddp, int iterations, double factor = 0.5) {
  const Scene scene = load_scene(kScenes + name + ".json");
  const Problem problem = build_problem(scene, scene_objective(scene));
  bool held = false;
  const MatX U0 = scene_controls(scene, "", held);
  SolveResult r;
  if (ddp) {
    IlqrOptions options;
    options.second_order = true;
    options.max_iterations = iterations;
    r = solve_ilqr(problem, U0, options);
  } else {
    NewtonSolverOptions options;
    options.max_iterations = iterations;
    r = solve_newton(problem, U0, options);
  }
  ASSERT_GE(r.log.size(), 2u) << name;
  const Trajectory initial = simulate(problem, U0, false);
  EXPECT_LT(r.objective, factor * r.log.front().objective) << name;
  EXPECT_LT(task_distance(scene, r.trajectory), factor * task_distance(scene, initial)) << name;
}

TEST(TableOneSolves, PendulumNewtonAndDdp) {
  expect_progress("pendulum_hit_2", false, 4);
  expect_progress("pendulum_hit_2", true, 4);
}
TEST(TableOneSolves, RodWhipNewtonAndDdp) {
  expect_progress("whip_1", false, 3);
  expect_progress("whip_1", true, 2);
}
TEST(TableOneSolves, OneArmClothNewton) { expect_progress("cloth_toss_1arm", false, 5); }  // REDUCED: 5 of its ~30 iterations
// Two arms: the first Gauss–Newton steps from holding still mostly cut the objective's far-off placement
// residual along with large joint motions; 2 iterations (REDUCED; the full solve: docs/experiments.md).
TEST(TableOneSolves, TwoArmClothNewton) { expect_progress("cloth_toss_2arm", false, 2, 0.9); }

}  // namespace
}  // namespace fling
