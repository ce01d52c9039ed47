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
#include <vector>

#include "fling/scene/scene.hpp"
#include "support/systems.hpp"

namespace fling {
namespace {

const std::string kData = std::string(FLING_SOURCE_DIR) + "/tests/scene/data/";

struct Ridge {
  Scene scene;
  MatX stall, step;  ///< the stall's controls and the 1e-8 rad step along −dO/dU to its perturbed copy
};

Ridge ridge(int depth, double chord_contraction) {
  SceneSpec spec = read_scene(kData + "cloth_toss_2arm_thin.json");
  spec.newton.branch_selection_depth = depth;
  spec.newton.chord_contraction = chord_contraction;
  Ridge r{build_scene(spec), {}, {}};
  bool held = false;
  r.stall = scene_controls(r.scene, kData + "cloth_toss_ridge.csv", held);
  r.step = scene_controls(r.scene, kData + "cloth_toss_ridge_perturbed.csv", held) - r.stall;
  return r;
}

Trajectory rollout_at(const Ridge& r, double k) {
  const MatX U = r.stall + k * r.step;
  Trajectory t = rollout(*r.scene.model, r.scene.initial_history, r.scene.step_anchors(&U));
  EXPECT_TRUE(t.ok()) << "k = " << k;
  return t;
}

TEST(BranchSelection, ClothTossRolloutIsContinuousAcrossTheSnapThrough) {
  // Where plain Newton parts depends on the build's round-off (vector width, FMA): find the pair of
  // neighbouring joint trajectories, 1e-8 rad apart, on the two sides of its ridge near the stored stall.
  const Ridge plain = ridge(0, 0.0);
  constexpr int kReach = 6;
  std::vector<Trajectory> line;
  for (int k = -kReach; k <= kReach; ++k) line.push_back(rollout_at(plain, k));
  int k = -kReach;
  double parted = 0;
  for (; k < kReach; ++k) {
    parted = testing::largest_state_difference(line[k + kReach].states, line[k + 1 + kReach].states);
    if (parted > 1e-2) break;
  }
  ASSERT_LT(k, kReach) << "plain Newton no longer parts within ±" << kReach
                       << "e-8 rad of the stored stall: regenerate the pair (see the file's comment)";
  const int depth = NewtonOptions{}.branch_selection_depth;
  auto selected = [&](double chord) {
    const Ridge r = ridge(depth, chord);
    return testing::largest_state_difference(rollout_at(r, k).states, rollout_at(r, k + 1).states);
  };
  const double with_plain = selected(0.0), with_chord = selected(NewtonOptions{}.chord_contraction);
  std::printf("between k = %d and %d (×1e-8 rad): plain Newton parts by %.3e m; branch selection %.3e m "
              "(with chord Newton %.3e m)\n", k, k + 1, parted, with_plain, with_chord);
  EXPECT_LT(with_plain, 1e-6);
  EXPECT_LT(with_chord, 1e-6);
}

}  // namespace
}  // namespace fling
