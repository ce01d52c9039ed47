// SPDX-License-Identifier: MIT
// Why the two-arm toss is a 3 cm mat (docs/experiments.md, session 8): how much a small random change of a
// plan's joint trajectory moves the sheet. At the 1 cm sheet's Newton stall (cloth_toss_ridge.csv, on
// tests/scene/data/cloth_toss_2arm_thin.json) the sheet is near a bifurcation as it comes down (step 28):
// 1e-6 rad of noise moves it by millimetres (measured: 3.8 mm with this test's noise, 0.58 and 5.0 mm with
// others), and no smooth optimizer converges there. At the mat's Newton optimum (cloth_toss_mat_newton.csv,
// scenes/cloth_toss_2arm.json) the same noise moves it by about as much as the change itself (1.13e-6 m).
// (If the physics changes, regenerate the fixtures: a Newton stall on the thin scene, and the controls.csv
// of `fling solve scenes/cloth_toss_2arm.json`.)
#include <gtest/gtest.h>

#include <cstdio>

#include "fling/scene/scene.hpp"
#include "support/random.hpp"
#include "support/systems.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";
const std::string kData = std::string(FLING_SOURCE_DIR) + "/tests/scene/data/";

/// The largest node displacement, over all steps, caused by adding uniform noise of amplitude eps (rad) to
/// every control of the plan (the rows after u₋₁).
double response_to_noise(const std::string& scene_file, const std::string& plan, double eps) {
  const Scene scene = load_scene(scene_file);
  bool held = false;
  const MatX U = scene_controls(scene, plan, held);
  MatX noisy = U;
  for (Eigen::Index i = 0; i < noisy.size(); ++i) noisy.data()[i] += eps * testing::uniform(-1.0, 1.0);
  const Trajectory a = rollout(*scene.model, scene.initial_history, scene.step_anchors(&U));
  const Trajectory b = rollout(*scene.model, scene.initial_history, scene.step_anchors(&noisy));
  EXPECT_TRUE(a.ok() && b.ok()) << plan;
  return testing::largest_state_difference(a.states, b.states);
}

TEST(ClothTossConditioning, TheMatsPlanIsTameWhereTheThinSheetsIsNearABifurcation) {
  const double eps = 1e-6;
  const double thin = response_to_noise(kData + "cloth_toss_2arm_thin.json", kData + "cloth_toss_ridge.csv", eps);
  const double mat = response_to_noise(kScenes + "cloth_toss_2arm.json", kData + "cloth_toss_mat_newton.csv", eps);
  std::printf("states moved by a %.0e rad random change of the plan: 1 cm sheet %.3e m, 3 cm mat %.3e m\n", eps,
              thin, mat);
  EXPECT_GT(thin, 1e2 * eps);
  EXPECT_LT(mat, 1e1 * eps);
}

}  // namespace
}  // namespace fling
