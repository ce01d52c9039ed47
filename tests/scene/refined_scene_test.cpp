// SPDX-License-Identifier: MIT
// A plan at a finer time step: the refined scene reads every objective term at the same time, its controls
// interpolate the plan's joint trajectory, and its rollouts converge at BDF2's second order as h shrinks
// (the refinement measures the time discretization's error, so it must itself be exact).
#include "fling/scene/refined_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fling/scene/objective_spec.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

TEST(RefinedScene, EveryObjectiveTermReadsTheSameTime) {
  const SceneSpec spec = read_scene(kScenes + "cloth_toss_2arm.json");
  const SceneSpec fine = refined_spec(spec, 3);
  EXPECT_DOUBLE_EQ(fine.time_step, spec.time_step / 3);
  EXPECT_EQ(fine.steps, 3 * spec.steps);
  ASSERT_TRUE(spec.objective && fine.objective);
  const auto time_of = [](const StepSpec& w, const SceneSpec& s) {
    return resolve_step(w, s.time_step, s.steps, s.file) * s.time_step;
  };
  // The toss has step-indexed (at_rest_34 …), time-given (swing, laid_early) and final terms.
  ASSERT_EQ(fine.objective->velocities.size(), spec.objective->velocities.size());
  for (size_t i = 0; i < spec.objective->velocities.size(); ++i)
    EXPECT_NEAR(time_of(fine.objective->velocities[i].when, fine), time_of(spec.objective->velocities[i].when, spec), 1e-12);
  for (size_t i = 0; i < spec.objective->placements.size(); ++i)
    EXPECT_NEAR(time_of(fine.objective->placements[i].when, fine), time_of(spec.objective->placements[i].when, spec), 1e-12);
  for (size_t i = 0; i < spec.objective->targets.size(); ++i)
    EXPECT_NEAR(time_of(fine.objective->targets[i].when, fine), time_of(spec.objective->targets[i].when, spec), 1e-12);
}

TEST(RefinedScene, ControlsInterpolateTheJointTrajectoryThroughTheInitialConfiguration) {
  const Scene scene = load_scene(kScenes + "yumi_rod_wave.json");
  bool held = false;
  const MatX U = scene_controls(scene, "", held);
  ASSERT_FALSE(held);
  const MatX fine = refined_controls(scene, U, 4);
  ASSERT_EQ(fine.rows(), 4 * U.rows());
  ASSERT_EQ(fine.cols(), U.cols());
  // Row j is at t = (j + 1)h/4: rows 3, 7, … are the plan's samples, row 1 halfway from u_{−1} to u_0.
  for (Eigen::Index i = 0; i < U.rows(); ++i) EXPECT_EQ((fine.row(4 * i + 3) - U.row(i)).norm(), 0.0) << i;
  EXPECT_NEAR((fine.row(1).transpose() - 0.5 * (scene.initial_controls + U.row(0).transpose())).norm(), 0.0, 1e-15);
  EXPECT_NEAR((fine.row(4) - (0.75 * U.row(0) + 0.25 * U.row(1))).norm(), 0.0, 1e-15);
}

// The rod waved by the YuMi, rolled out at h/f for f = 2, 4, 8 against f = 32: the error shrinks at nearly
// BDF2's second order (measured 1.77, 1.62: the gripper coupling's ω = √(k/m) ≈ 2e3 rad/s is stiff at these
// steps, ωh ≫ 1, where multistep methods lose some order). Controls read a substep early or late would be
// an O(h) error: order 1.
TEST(RefinedScene, RolloutsConvergeAtSecondOrder) {
  const Scene scene = load_scene(kScenes + "yumi_rod_wave.json");
  bool held = false;
  const MatX U = scene_controls(scene, "", held);
  const auto states_at = [&](int f) {
    const Scene fine = f == 1 ? load_scene(kScenes + "yumi_rod_wave.json") : build_scene(refined_spec(scene.spec, f));
    const MatX controls = refined_controls(scene, U, f);
    const Trajectory t = rollout(*fine.model, fine.initial_history, fine.step_anchors(&controls));
    EXPECT_TRUE(t.ok()) << "h/" << f;
    std::vector<VecX> coarse;
    for (int k = 0; k <= scene.spec.steps; ++k) coarse.push_back(t.states[static_cast<size_t>(k * f)]);
    return coarse;
  };
  const std::vector<VecX> reference = states_at(32);
  std::vector<double> error;
  for (int f : {2, 4, 8}) {
    const std::vector<VecX> x = states_at(f);
    double e = 0;
    for (size_t k = 0; k < x.size(); ++k) e = std::max(e, (x[k] - reference[k]).lpNorm<Eigen::Infinity>());
    error.push_back(e);
  }
  const double order_1 = std::log2(error[0] / error[1]), order_2 = std::log2(error[1] / error[2]);
  std::printf("max state error at h/2, h/4, h/8: %.3e %.3e %.3e m (orders %.2f, %.2f)\n", error[0], error[1], error[2],
              order_1, order_2);
  EXPECT_GT(order_1, 1.4);
  EXPECT_GT(order_2, 1.4);
  EXPECT_LT(order_1, 2.3);
}

}  // namespace
}  // namespace fling
