// SPDX-License-Identifier: MIT
// Issue 35: the trial corrector with its state on disk — a robot's throws one call each, bit for bit the loop on a
// simulated plant; the state and measurement files refuse what does not fit.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <tuple>

#include "fling/api/correct_plan.hpp"
#include "fling/api/corrector_files.hpp"
#include "fling/api/execute_plan.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/output_file.hpp"
#include "support/input_error.hpp"
#include "support/mesh_checks.hpp"
#include "support/pendulum_scene.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::TempDir;
const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

std::string error_of(const std::function<void()>& f) { return testing::input_error_message(f); }
const Scene& pendulum() { return testing::pendulum_hit_1(); }
const MatX& pendulum_plan() { return testing::pendulum_hit_1_plan(); }

PlantSpec mismatched_plant(double noise, unsigned seed) {
  return read_plant_text(R"({"name": "mismatched",
      "overrides": {"density": {"scale": 1.2}, "damping": 0.5, "cable_stiffness": {"scale": 0.5}},
      "tracking": {"delay": 0.015, "lag": 0.01}, "noise": {"position": )" + std::to_string(noise) +
                             R"(, "seed": )" + std::to_string(seed) + "}}", "mismatched.json");
}

bool same_bits(const MatX& a, const MatX& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

/// The robot's path: every throw is an execution of the state folder's next plan written to its own folder,
/// read back by a corrector rebuilt from the state on disk.
std::vector<TrialRecord> corrected_from_files(const std::string& dir, const PlantSpec& plant, const CorrectSettings& settings) {
  const Scene& scene = pendulum();
  write_corrector_state(dir, scene, StoredCorrection{settings, TrialCorrector(scene, settings).start(pendulum_plan()), {}});
  for (int throws = 0; throws < 20; ++throws) {
    StoredCorrection c = read_corrector_state(dir, scene);
    if (c.state.finished) return c.state.trials;
    const int k = c.state.next.trial;
    const std::string trial_dir = dir + "/trial_" + std::to_string(k);
    const CommandedTrajectory plan = commanded_from_csv(scene, trial_dir + "/controls.csv");
    const PlanExecution e = execute_plan(scene, plan, plant, k, c.settings.lead);
    const std::string recorded = dir + "/recorded_" + std::to_string(k);
    write_execution_folder(recorded, scene, e);
    const TrialCorrector corrector(scene, c.settings);
    const TrialMeasurement m = read_measurement_json(measurement_path(recorded), scene, corrector.observations());
    corrector.record(c.state, m.values, recorded);
    write_corrector_state(dir, scene, c);
  }
  ADD_FAILURE() << "the correction did not finish";
  return {};
}

TEST(CorrectorFiles, ThrowsRecordedInFilesGiveThePlantLoopsTrialsBitForBit) {
  // A family: noise levels and seeds, with a lead; a large first step so that some trial is rejected.
  int rejected = 0;
  for (const auto& [noise, seed, lambda] : {std::tuple{1e-4, 3u, 1e-6}, std::tuple{5e-4, 7u, 1e-9}, std::tuple{2e-3, 11u, 1e-9}}) {
    const PlantSpec plant = mismatched_plant(noise, seed);
    CorrectSettings settings;
    settings.trials = 3;
    settings.lambda = lambda;
    settings.lead = 0.01;
    const PlanCorrection on_plant = correct_plan(pendulum(), pendulum_plan(), plant, settings);
    TempDir dir;
    const std::vector<TrialRecord> from_files = corrected_from_files(dir.path("state"), plant, settings);
    ASSERT_EQ(from_files.size(), on_plant.trials.size());
    for (size_t k = 0; k < from_files.size(); ++k) {
      const TrialRecord& a = on_plant.trials[k];
      const TrialRecord& b = from_files[k];
      EXPECT_TRUE(same_bits(a.controls, b.controls)) << "noise " << noise << ", trial " << k;
      EXPECT_TRUE(same_bits(a.residual, b.residual)) << "noise " << noise << ", trial " << k;
      EXPECT_EQ(a.accepted, b.accepted) << "trial " << k;
      EXPECT_EQ(a.lambda, b.lambda) << "trial " << k;
      EXPECT_EQ(a.measured_objective, b.measured_objective) << "trial " << k;
      rejected += a.accepted ? 0 : 1;
    }
    EXPECT_LT(on_plant.trials[static_cast<size_t>(on_plant.best_trial)].true_miss[0], on_plant.trials[0].true_miss[0]);
  }
  std::printf("[corrector files] %d rejected trials in the family\n", rejected);
}

TEST(CorrectorFiles, AFailedThrowIsRejectedAndTheNextStepHeldShorter) {
  const Scene& scene = pendulum();
  const TrialCorrector corrector(scene, CorrectSettings{});
  CorrectorState s = corrector.start(pendulum_plan());
  const Plant plant = build_plant(scene, mismatched_plant(1e-4, 1));
  const auto measure = [&](const MatX& U, int k) {
    return run_plant(plant, corrector.observations(), scene, commanded_from_controls(scene, U), k).measured;
  };
  corrector.record(s, measure(s.next.controls, 0), "trial_0");
  ASSERT_FALSE(s.finished);
  const double first_step = s.next.step_norm;
  corrector.record(s, {}, "trial_1");  // the robot stopped: nothing measured
  EXPECT_FALSE(s.trials.back().ok);
  EXPECT_FALSE(s.trials.back().accepted);
  EXPECT_EQ(s.best_trial, 0);
  EXPECT_DOUBLE_EQ(s.radius, CorrectSettings{}.shrink * first_step);
  EXPECT_LE(s.next.step_norm, s.radius * (1 + 1e-9));
  EXPECT_EQ(s.next.trial, 2);
}

TEST(CorrectorFiles, WhatTheRobotIsSentIsAtItsControllersRateWithTheLead) {
  const Scene& scene = pendulum();
  CorrectSettings settings;
  settings.rate = 4 / scene.spec.time_step;  // every plan step is a sample
  settings.lead = scene.spec.time_step;      // one step early
  TempDir dir;
  const CorrectorState s = TrialCorrector(scene, settings).start(pendulum_plan());
  write_corrector_state(dir.path("state"), scene, StoredCorrection{settings, s, {}});
  const JointTrajectory sent = read_joint_trajectory_csv(dir.path("state") + "/trial_0/command.csv");
  ASSERT_EQ(sent.num_samples(), 4 * (scene.spec.steps - 1) + 1);  // the sent command ends a lead early
  for (int i = 1; i < sent.num_samples(); ++i) EXPECT_NEAR(sent.times[i] - sent.times[i - 1], 1 / settings.rate, 1e-12);
  // At the plan's steps: u_{k+1} sent at t_k (one step early), the initial configuration at t = 0.
  EXPECT_EQ(sent.positions.row(0), scene.initial_controls.transpose());
  for (int k = 1; k + 1 < scene.spec.steps; ++k)
    EXPECT_LT((sent.positions.row(4 * k) - pendulum_plan().row(k)).norm(), 1e-12) << "step " << k;
  EXPECT_TRUE(std::filesystem::exists(dir.path("state") + "/trial_0/joint_trajectory.json"));
}

TEST(CorrectorFiles, BadStatesAndMeasurementsNameTheFileAndField) {
  const Scene& scene = pendulum();
  CorrectSettings settings;
  const TrialCorrector corrector(scene, settings);
  TempDir dir;
  CorrectorState s = corrector.start(pendulum_plan());
  const Plant plant = build_plant(scene, mismatched_plant(1e-4, 1));
  const PlantRun run = run_plant(plant, corrector.observations(), scene, commanded_from_controls(scene, s.next.controls), 0);
  corrector.record(s, run.measured, "trial_0");
  const std::string state_dir = dir.path("state");
  write_corrector_state(state_dir, scene, StoredCorrection{settings, s, {}});
  EXPECT_TRUE(std::filesystem::exists(state_dir + "/trial_1/controls.csv"));
  EXPECT_TRUE(std::filesystem::exists(state_dir + "/trial_1/joint_trajectory.json"));
  const StoredCorrection back = read_corrector_state(state_dir, scene);
  EXPECT_TRUE(same_bits(back.state.next.controls, s.next.controls));

  // Another scene's state.
  const Scene other = load_scene(kScenes + "pendulum_hit_2.json");
  EXPECT_TRUE(contains(error_of([&] { read_corrector_state(state_dir, other); }), "state.json: /scene"));
  // A state edited by hand: a best trial that was not accepted, trials out of order, not a state.
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = read_input_file(state_dir + "/state.json", "state", kMaxTextInputBytes);
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string edited_dir = dir.path("edited");
    std::filesystem::create_directories(edited_dir);
    write_text_file(edited_dir + "/state.json", text);
    return error_of([&] { read_corrector_state(edited_dir, scene); });
  };
  EXPECT_TRUE(contains(edited("\"best_trial\": 0", "\"best_trial\": 3"), "/best_trial"));
  EXPECT_TRUE(contains(edited("\"lambda_factor\": 10.0", "\"lambda_factor\": 0.5"), "/settings/lambda_factor"));
  EXPECT_TRUE(contains(edited("\"format\": \"fling-corrector-state-1\"", "\"format\": \"x\""), "/format"));
  EXPECT_TRUE(contains(edited("\"trials\": [", "\"trials\": 3, \"x\": ["), "/trials"));

  // Measurements: another scene, a missing observation, a value of the wrong size, a name the scene lacks.
  const std::vector<TaskObservation>& obs = corrector.observations();
  const std::string good = dir.path("measured.json");
  write_measurement_json(good, scene, obs, {true, "", run.measured});
  EXPECT_EQ(read_measurement_json(good, scene, obs).values.size(), obs.size());
  EXPECT_TRUE(contains(error_of([&] { read_measurement_json(good, other, task_observations(other)); }), "/scene"));
  std::vector<VecX> short_value = run.measured;
  short_value[0] = short_value[0].head(2);
  write_measurement_json(good, scene, obs, {true, "", short_value});
  EXPECT_TRUE(contains(error_of([&] { read_measurement_json(good, scene, obs); }), "/observations/0/value"));
  const std::string text = dir.write("renamed.json", "{\"format\": \"fling-measurement-1\", \"scene\": \"" + scene.spec.name +
                                                         "\", \"ok\": true, \"observations\": [{\"name\": \"nope\", \"kind\": \"target\", \"value\": [0, 0, 0]}]}");
  EXPECT_TRUE(contains(error_of([&] { read_measurement_json(text, scene, obs); }), "/observations/0/name"));
  const std::string none = dir.write("none.json", "{\"format\": \"fling-measurement-1\", \"scene\": \"" + scene.spec.name +
                                                      "\", \"ok\": true, \"observations\": []}");
  EXPECT_TRUE(contains(error_of([&] { read_measurement_json(none, scene, obs); }), "not measured"));
  // The corrector itself: a measurement of the wrong count, a finished correction.
  EXPECT_TRUE(contains(error_of([&] { corrector.record(s, {VecX::Zero(3), VecX::Zero(3)}, "m.json"); }), "m.json"));
  CorrectorState finished = s;
  finished.finished = true;
  EXPECT_TRUE(contains(error_of([&] { corrector.record(finished, run.measured, "m.json"); }), "finished"));
}

}  // namespace
}  // namespace fling
