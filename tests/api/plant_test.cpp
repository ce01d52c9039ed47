// SPDX-License-Identifier: MIT
// Issue 20: plants (overrides, joint tracking, noise), execution of a plan on a plant, trial-to-trial correction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fling/api/correct_plan.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/api/plan_checks.hpp"
#include "fling/core/error.hpp"
#include "support/input_error.hpp"
#include "support/pendulum_scene.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/robot/joint_tracking.hpp"
#include "fling/scene/refined_scene.hpp"
#include "fling/scene/scene_overrides.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

std::string error_of(const std::function<void()>& f) { return testing::input_error_message(f); }

const Scene& pendulum() { return testing::pendulum_hit_1(); }
const MatX& pendulum_plan(const Scene&) { return testing::pendulum_hit_1_plan(); }

TEST(PlantSpec, BadInputNamesTheField) {
  EXPECT_NE(error_of([] { read_plant_text(R"({"overrides": {"stifness": {"scale": 2}}})", "p.json"); })
                .find("p.json: /overrides/stifness"), std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"tracking": {"delay": 0}})", "p.json"); }).find("/tracking/delay"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"tracking": {"lag": [0.01, -0.01]}})", "p.json"); }).find("/tracking/lag"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"overrides": {"density": {"scale": -1}}})", "p.json"); })
                .find("/overrides/density/scale"), std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"refine": 0})", "p.json"); }).find("/refine"), std::string::npos);
  // A material override on the point-mass pendulum, a delay list of the wrong length.
  const PlantSpec stiff = read_plant_text(R"({"overrides": {"stiffness": {"scale": 2}}})", "p.json");
  EXPECT_NE(error_of([&] { build_plant(pendulum(), stiff); }).find("no material"), std::string::npos);
  const PlantSpec delays = read_plant_text(R"({"tracking": {"delay": [0.01, 0.02]}})", "p.json");
  EXPECT_NE(error_of([&] { build_plant(pendulum(), delays); }).find("/tracking/delay"), std::string::npos);
}

TEST(PlantSpec, RobustVariantListMustNotBeEmpty) {
  const std::string scene = R"({"object": {"point_mass": {"mass": 1, "position": [0, 0, 0]}}, "robust": {"variants": []}})";
  EXPECT_NE(error_of([&] { read_scene_text(scene, "s.json", "."); }).find("s.json: /robust/variants"), std::string::npos);
  const std::string unknown =
      R"({"object": {"point_mass": {"mass": 1, "position": [0, 0, 0]}}, "robust": {"variants": [{"viscosity": 1}]}})";
  EXPECT_NE(error_of([&] { read_scene_text(unknown, "s.json", "."); }).find("/robust/variants/0/viscosity"), std::string::npos);
}

TEST(PlantSpec, OverridesChangeTheScene) {
  SceneSpec spec = read_scene(kScenes + "whip_1.json");
  const PlantSpec p = read_plant_text(
      R"({"overrides": {"stiffness": {"scale": 1.3}, "density": {"scale": 0.85}, "damping": 0.5, "coupling_weight": 2000,
          "gravity": [0, 0, -9.8]}})", "p.json");
  const SceneSpec s = apply_overrides(spec, p.overrides, p.file);
  EXPECT_DOUBLE_EQ(s.object.shear_modulus, 1.3 * spec.object.shear_modulus);
  EXPECT_DOUBLE_EQ(s.object.bulk_modulus, 1.3 * spec.object.bulk_modulus);
  EXPECT_DOUBLE_EQ(s.object.density, 0.85 * spec.object.density);
  EXPECT_DOUBLE_EQ(s.damping, 0.5);
  EXPECT_DOUBLE_EQ(s.attachments[0].weight, 2000);
  EXPECT_DOUBLE_EQ(s.gravity.z(), -9.8);
}

TEST(JointTracking, DelayShiftsAndLagFollowsExactly) {
  const std::vector<double> times{0.1, 0.2};
  MatX pos(2, 1);
  pos << 1.0, 1.0;  // a ramp from 0 at t = 0 to 1 at 0.1 s, then held
  const VecX initial = VecX::Zero(1);
  std::vector<double> at;
  for (int i = 1; i <= 40; ++i) at.push_back(0.005 * i);
  const MatX plain = track_joint_trajectory(times, pos, initial, {VecX::Zero(1), VecX::Zero(1)}, at);
  const MatX delayed = track_joint_trajectory(times, pos, initial, {VecX::Constant(1, 0.015), VecX::Zero(1)}, at);
  const double T = 0.02;
  const MatX lagged = track_joint_trajectory(times, pos, initial, {VecX::Zero(1), VecX::Constant(1, T)}, at);
  for (size_t i = 0; i < at.size(); ++i) {
    const double t = at[i];
    EXPECT_NEAR(plain(i, 0), std::min(t / 0.1, 1.0), 1e-12);
    EXPECT_NEAR(delayed(i, 0), std::clamp((t - 0.015) / 0.1, 0.0, 1.0), 1e-12);
    // T q' = r − q with r = t/0.1 up to 0.1 s: q = 10 (t − T (1 − e^{−t/T})).
    if (t <= 0.1) {
      EXPECT_NEAR(lagged(i, 0), 10 * (t - T * (1 - std::exp(-t / T))), 1e-10) << t;
    }
  }
}

TEST(ExecutePlan, AnIdenticalPlantReproducesTheModel) {
  const Scene& scene = pendulum();
  const MatX& U = pendulum_plan(scene);
  const CommandedTrajectory command = commanded_from_controls(scene, U);
  // At the model's own step the plant is the model, bit for bit.
  PlantSpec same = read_plant_text("{\"refine\": 1}", "same.json");
  const PlanExecution e1 = execute_plan(scene, command, same);
  ASSERT_TRUE(e1.run.ok && e1.model.ok);
  ASSERT_EQ(e1.run.task.size(), e1.model.task.size());
  EXPECT_NEAR(e1.run.task[0].distance, e1.model.task[0].distance, 1e-12);
  // At h/4 it is the refined rollout of the same joint trajectory, and differs from the model by the time
  // discretization's error only.
  same.refine = 4;
  const PlanExecution e4 = execute_plan(scene, command, same);
  ASSERT_TRUE(e4.run.ok);
  const RefinedCheck r4 = refined_check(scene, U, e4.model.states, 4);
  const RefinedCheck r2 = refined_check(scene, U, e4.model.states, 2);
  ASSERT_TRUE(r4.ok && r2.ok);
  EXPECT_NEAR(e4.run.task[0].distance, r4.task[0].distance, 1e-9);
  const double discretization = std::abs(r2.task[0].distance - e4.model.task[0].distance);
  EXPECT_LE(std::abs(e4.run.task[0].distance - e4.model.task[0].distance), 2 * discretization + 1e-4);
  std::printf("[identical plant] model miss %.3e m, plant (h/4) %.3e m, h/2 %.3e m\n", e4.model.task[0].distance,
              e4.run.task[0].distance, r2.task[0].distance);
}

TEST(ExecutePlan, ALeadCompensatesAKnownTrackingDelay) {
  const Scene& scene = pendulum();
  const CommandedTrajectory command = commanded_from_controls(scene, pendulum_plan(scene));
  const PlanExecution on_time = execute_plan(scene, command, read_plant_text("{\"refine\": 1}", "same.json"));
  const PlantSpec late = read_plant_text(R"({"refine": 1, "tracking": {"delay": 0.02}})", "late.json");
  const PlanExecution uncompensated = execute_plan(scene, command, late);
  const PlanExecution compensated = execute_plan(scene, command, late, 0, 0.02);
  ASSERT_TRUE(on_time.run.ok && uncompensated.run.ok && compensated.run.ok);
  const auto miss = [&](const PlanExecution& e) { return e.run.task[0].distance; };
  std::printf("[lead] miss on time %.3e m, 20 ms late %.3e m, sent 20 ms early %.3e m\n", miss(on_time), miss(uncompensated),
              miss(compensated));
  // The plan's first 20 ms (the robot at rest, moving off with zero acceleration) are all the lead cannot give
  // back: the hit within a tenth of a millimetre of the on-time one, where the delay moves it centimetres.
  EXPECT_GT(std::abs(miss(uncompensated) - miss(on_time)), 1e-2);
  EXPECT_LT(std::abs(miss(compensated) - miss(on_time)), 1e-4);
  EXPECT_EQ(compensated.lead, 0.02);
  // The model's prediction is the plan's own, whatever is sent.
  EXPECT_EQ(compensated.model.task[0].distance, on_time.model.task[0].distance);
  // advanced(): the samples after the lead, shifted; bad leads are errors naming the setting.
  const CommandedTrajectory sent = advanced(command, 0.02);
  ASSERT_EQ(sent.times.size() + 1, command.times.size());  // the pendulum's h is 1/90 s: one sample ≤ 20 ms
  EXPECT_NEAR(sent.times.front(), command.times[1] - 0.02, 1e-15);
  EXPECT_EQ(sent.positions.row(0), command.positions.row(1));
  EXPECT_NE(error_of([&] { advanced(command, -0.01); }).find("lead"), std::string::npos);
  EXPECT_NE(error_of([&] { advanced(command, 10.0); }).find("lead"), std::string::npos);
}

TEST(CorrectPlan, PendulumOnAMismatchedPlantReachesOneMillimetre) {
  const Scene& scene = pendulum();
  const MatX& U = pendulum_plan(scene);
  const PlantSpec plant = read_plant_text(R"({"name": "mismatched",
      "overrides": {"density": {"scale": 1.2}, "damping": 0.5, "cable_stiffness": {"scale": 0.5}},
      "tracking": {"delay": 0.015, "lag": 0.01}, "noise": {"position": 1e-4, "seed": 3}})", "mismatched.json");
  CorrectSettings settings;
  settings.trials = 3;
  const PlanCorrection c = correct_plan(scene, U, plant, settings);
  ASSERT_GE(c.trials.size(), 2u);
  std::printf("[correct pendulum]");
  for (const CorrectionTrial& t : c.trials) std::printf(" %.3e%s", t.true_miss[0], t.accepted ? "" : "(rejected)");
  std::printf(" m\n");
  EXPECT_GT(c.trials[0].true_miss[0], 0.01) << "the mismatch must matter";
  for (size_t k = 1; k < c.trials.size(); ++k) {
    EXPECT_TRUE(c.trials[k].accepted) << "trial " << k;
    EXPECT_LT(c.trials[k].true_miss[0], c.trials[k - 1].true_miss[0]) << "trial " << k;
  }
  EXPECT_LE(c.trials.back().true_miss[0], 1e-3);
  const JointLimitReport limits = joint_limit_report(scene, c.trials[c.best_trial].controls);
  EXPECT_GE(limits.min_position_margin, 0);
}

TEST(CorrectPlan, ARejectedTrialHoldsTheNextStepToAQuarterOfIt) {
  // whip_1 on the mismatched plant: its model's J is wrong enough that the second correction overshoots.
  const Scene scene = load_scene(kScenes + "whip_1.json");
  bool held = false;
  const MatX plan = solve_newton(build_problem(scene, scene_objective(scene)), scene_controls(scene, "", held)).controls;
  CorrectSettings settings;
  settings.trials = 3;
  const PlanCorrection c = correct_plan(scene, plan, read_plant(kScenes + "plants/mismatch.json"), settings);
  ASSERT_EQ(c.trials.size(), 4u);
  int rejected = 0;
  for (size_t k = 1; k + 1 < c.trials.size(); ++k) {
    if (c.trials[k].accepted) continue;
    ++rejected;
    const CorrectionTrial& next = c.trials[k + 1];
    EXPECT_DOUBLE_EQ(next.radius, settings.shrink * c.trials[k].step_norm);
    EXPECT_LE(next.step_norm, next.radius * (1 + 1e-9));
    EXPECT_GT(next.step_norm, 0.5 * next.radius);  // the largest step within it, not a crawl
  }
  EXPECT_GE(rejected, 1);
  EXPECT_LT(c.trials[c.best_trial].max_position_miss, c.trials[0].max_position_miss);
}

}  // namespace
}  // namespace fling
