// SPDX-License-Identifier: MIT
// The two-arm cloth toss with its 1 cm sheet (tests/scene/data/cloth_toss_2arm_thin.json, the scene until
// session 7) at a stall of session 6's Newton (tests/scene/data/cloth_toss_ridge.csv) and the
// same joint trajectory moved 1e-8 rad along −dO/dU (…_perturbed.csv). Without branch selection the sheet's
// step 24 passes a saddle of its incremental potential and leaves it on the side round-off picks: the two
// rollouts part by 1.4 cm at step 24 and 0.29 m later (O 0.0357 vs 180). With it (the default) both take
// the minimum the half-step dynamics reaches, and the rollouts agree as a smooth map would: to ~1e-8 m.
// (If the physics changes, this ridge may move: regenerate the pair from a stall, docs/experiments.md.)
// The ridge is one of plain Newton's path (a fresh factorization every iteration, chord_contraction 0):
// chord Newton's iterates differ and happen not to part here; branch selection is checked with both.
#include <gtest/gtest.h>

#include <cstdio>

#include "fling/scene/scene.hpp"
#include "support/systems.hpp"

namespace fling {
namespace {

const std::string kData = std::string(FLING_SOURCE_DIR) + "/tests/scene/data/";

double rollout_difference(int depth, double chord_contraction) {
  SceneSpec spec = read_scene(kData + "cloth_toss_2arm_thin.json");
  spec.newton.branch_selection_depth = depth;
  spec.newton.chord_contraction = chord_contraction;
  const Scene scene = build_scene(spec);
  bool held = false;
  const MatX a = scene_controls(scene, kData + "cloth_toss_ridge.csv", held);
  const MatX b = scene_controls(scene, kData + "cloth_toss_ridge_perturbed.csv", held);
  const Trajectory ta = rollout(*scene.model, scene.initial_history, scene.step_anchors(&a));
  const Trajectory tb = rollout(*scene.model, scene.initial_history, scene.step_anchors(&b));
  EXPECT_TRUE(ta.ok() && tb.ok()) << "depth " << depth;
  return testing::largest_state_difference(ta.states, tb.states);
}

TEST(BranchSelection, ClothTossRolloutIsContinuousAcrossTheSnapThrough) {
  const int depth = NewtonOptions{}.branch_selection_depth;
  const double plain = rollout_difference(0, 0.0), selected = rollout_difference(depth, 0.0),
               selected_chord = rollout_difference(depth, NewtonOptions{}.chord_contraction);
  std::printf("largest state difference under a 1e-8 rad change: plain Newton %.3e m, branch selection %.3e m "
              "(with chord Newton %.3e m)\n", plain, selected, selected_chord);
  EXPECT_GT(plain, 1e-2);
  EXPECT_LT(selected, 1e-6);
  EXPECT_LT(selected_chord, 1e-6);
}

}  // namespace
}  // namespace fling
