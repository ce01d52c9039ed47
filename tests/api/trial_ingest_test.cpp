// SPDX-License-Identifier: MIT
// Issue 35: a throw recorded as a lab hands it over (motion capture in its own frame, clock and rate with noise and
// dropouts; encoders at their rate) is registered, synchronized and its tracking estimated from the files alone —
// against the recording's known truth — and refused with a clear error when the data cannot determine them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <random>

#include "fling/api/correct_plan.hpp"
#include "fling/api/trial_ingest.hpp"
#include "fling/api/trial_recording.hpp"
#include "support/input_error.hpp"
#include "support/mesh_checks.hpp"
#include "support/pendulum_scene.hpp"

namespace fling {
namespace {

using testing::contains;
const std::string kRoot = std::string(FLING_SOURCE_DIR) + "/";

std::string error_of(const std::function<void()>& f) { return testing::input_error_message(f); }
const Scene& pendulum() { return testing::pendulum_hit_1(); }
const MatX& pendulum_plan() { return testing::pendulum_hit_1_plan(); }

struct LabCase {
  Vec3 rotation, translation;
  double offset, delay, lag, rate, encoder_rate;
};

std::string plant_json(const LabCase& c, double mocap_noise, unsigned seed) {
  char tracking[128] = "";
  if (c.delay > 0) std::snprintf(tracking, sizeof tracking, "\"delay\": %.17g", c.delay);
  if (c.lag > 0) std::snprintf(tracking + std::strlen(tracking), sizeof tracking - std::strlen(tracking), "%s\"lag\": %.17g",
                               c.delay > 0 ? ", " : "", c.lag);
  char text[1024];
  std::snprintf(text, sizeof text, R"({"name": "lab", "overrides": {"density": {"scale": 1.15}, "damping": 0.4},
      "tracking": {%s}, "noise": {"position": 1e-4, "seed": %u},
      "recording": {"mocap": {"rate": %.17g, "rotation": [%.17g, %.17g, %.17g], "translation": [%.17g, %.17g, %.17g],
                              "clock_offset": %.17g, "noise": %.17g, "dropout": 0.08, "gap": 0.03},
                    "encoders": {"rate": %.17g, "noise": 1e-5, "dropout": 0.02}}})",
                tracking, seed, c.rate, c.rotation.x(), c.rotation.y(), c.rotation.z(), c.translation.x(),
                c.translation.y(), c.translation.z(), c.offset, mocap_noise, c.encoder_rate);
  return text;
}

struct Recorded {
  PlanExecution execution;
  TrialRecording recording;
};

Recorded record(const LabCase& c, double mocap_noise, unsigned seed, const std::vector<RobotMarker>& robot_markers) {
  const Scene& scene = pendulum();
  const PlantSpec plant = read_plant_text(plant_json(c, mocap_noise, seed), "lab.json");
  const CommandedTrajectory plan = commanded_from_controls(scene, pendulum_plan());
  Recorded r{execute_plan(scene, plan, plant), {}};
  const std::vector<Marker> object = locate_markers(scene.mesh, {MarkerSpec{"mass", Vec3::Zero(), 0}}, "markers");
  r.recording = record_execution(r.execution, scene, plan, object, robot_markers, 0);
  return r;
}

std::vector<RobotMarker> gripper_markers() {
  static const std::vector<RobotMarker> markers = read_robot_markers_csv(kRoot + "robots/yumi/gripper_markers.csv", *pendulum().robot);
  return markers;
}

IngestReport ingest(const Recorded& r, const std::vector<RobotMarker>& robot_markers, const IngestSettings& settings = {}) {
  const TrialRecordingFiles files{r.recording.mocap, r.recording.encoders, r.recording.command};
  const std::vector<Marker> object = locate_markers(pendulum().mesh, {MarkerSpec{"mass", Vec3::Zero(), 0}}, "markers");
  return ingest_trial(pendulum(), files, object, robot_markers, settings, "trial");
}

double angle_between(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

TEST(TrialIngest, FrameClockAndTrackingAreRecoveredFromTheFilesOfRandomLabs) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 6; ++n) {
    LabCase c;
    c.rotation = Vec3(u(rng), u(rng), u(rng)) * 1.8;
    c.translation = Vec3(u(rng), u(rng), u(rng)) * 2;
    c.offset = 0.4 * u(rng);
    c.delay = 0.02 + 0.01 * u(rng);
    c.lag = n % 3 == 0 ? 0.0 : 0.01 + 0.005 * u(rng);
    c.rate = 100 + 70 * (1 + u(rng));
    c.encoder_rate = n % 2 == 0 ? 250 : 1000;
    const Recorded r = record(c, 2e-4, 10 + n, gripper_markers());
    const IngestReport report = ingest(r, gripper_markers());
    const RegistrationEstimate& g = report.sync.registration;
    SCOPED_TRACE("lab " + std::to_string(n));
    EXPECT_NEAR(report.sync.offset, c.offset, std::max(5 * report.sync.offset_sigma, 1e-4));
    EXPECT_LT(report.sync.offset_sigma, 1e-3);
    EXPECT_LT(angle_between(g.mocap_to_robot.rotation, r.recording.truth.rotation), 1e-3);
    EXPECT_LT((g.mocap_to_robot.translation - c.translation).norm(), 1e-3);
    EXPECT_NEAR(report.tracking.delay, c.delay, std::max(5 * report.tracking.delay_sigma, 5e-4));
    EXPECT_NEAR(report.tracking.lag, c.lag, std::max(5 * report.tracking.lag_sigma, 1e-3));
    // The task observation measured from the markers against the plant's own (noise-free) motion.
    const TaskObservation o = task_observations(pendulum())[0];
    const VecX truth = observe(o, r.execution.run.states, r.execution.plant.spec.refine, pendulum().spec.time_step);
    EXPECT_LT((report.measurement.values[0] - truth).norm(), 1e-3);
    std::printf("[ingest lab %d] offset %+.4f s (err %.2g ms), frame err %.2g mrad / %.2g mm, delay err %.2g ms, lag err %.2g ms, "
                "target err %.3f mm\n", n, c.offset, 1e3 * std::abs(report.sync.offset - c.offset),
                1e3 * angle_between(g.mocap_to_robot.rotation, r.recording.truth.rotation),
                1e3 * (g.mocap_to_robot.translation - c.translation).norm(), 1e3 * std::abs(report.tracking.delay - c.delay),
                1e3 * std::abs(report.tracking.lag - c.lag), 1e3 * (report.measurement.values[0] - truth).norm());
  }
}

TEST(TrialIngest, DataThatCannotDetermineTheEstimatesIsRefused) {
  const LabCase c{Vec3(0.2, -0.4, 1.0), Vec3(0.5, 1.0, -0.2), 0.25, 0.02, 0.01, 120, 250};
  // Only the right gripper's markers: the right arm holds still in this scene, so they never move.
  std::vector<RobotMarker> still;
  for (const RobotMarker& m : gripper_markers())
    if (m.name.find("_r_") != std::string::npos) still.push_back(m);
  const Recorded r = record(c, 2e-4, 3, gripper_markers());
  EXPECT_TRUE(contains(error_of([&] { ingest(r, still); }), "never move")) << error_of([&] { ingest(r, still); });
  // A clock offset beyond the range searched.
  IngestSettings narrow;
  narrow.max_clock_offset = 0.1;
  EXPECT_TRUE(contains(error_of([&] { ingest(r, gripper_markers(), narrow); }), "beyond")) << error_of([&] { ingest(r, gripper_markers(), narrow); });
  // A robot marker the recording lacks.
  std::vector<RobotMarker> unknown = gripper_markers();
  unknown[0].name = "wrist";
  EXPECT_TRUE(contains(error_of([&] { ingest(r, unknown); }), "wrist"));
  // An encoder log that stops before the throw ends.
  Recorded cut = r;
  cut.recording.encoders.times.conservativeResize(cut.recording.encoders.times.size() / 2);
  cut.recording.encoders.positions.conservativeResize(cut.recording.encoders.times.size(), Eigen::NoChange);
  EXPECT_FALSE(error_of([&] { ingest(cut, gripper_markers()); }).empty());
}

TEST(TrialIngest, TheChainFromRecordedFilesCorrectsThePlan) {
  // plan → throw (recorded) → ingest → correct, files only: the pendulum's miss falls trial by trial.
  const Scene& scene = pendulum();
  const LabCase c{Vec3(-0.7, 0.3, 2.2), Vec3(1.2, -0.3, 0.8), -0.18, 0.0, 0.0, 150, 500};
  const PlantSpec plant = read_plant_text(plant_json(c, 1e-4, 5), "lab.json");
  const std::vector<Marker> object = locate_markers(scene.mesh, {MarkerSpec{"mass", Vec3::Zero(), 0}}, "markers");
  CorrectSettings settings;
  settings.trials = 3;
  const TrialCorrector corrector(scene, settings);
  CorrectorState state = corrector.start(pendulum_plan());
  std::vector<double> true_miss;
  while (!state.finished) {
    const int k = static_cast<int>(state.trials.size());
    const CommandedTrajectory sent = commanded_from_controls(scene, state.next.controls);
    const PlanExecution e = execute_plan(scene, sent, plant, k);
    const TrialRecording rec = record_execution(e, scene, sent, object, gripper_markers(), k);
    const IngestReport report =
        ingest_trial(scene, TrialRecordingFiles{rec.mocap, rec.encoders, rec.command}, object, gripper_markers(), {}, "trial");
    corrector.record(state, report.measurement.values, "trial");
    true_miss.push_back(observation_miss(corrector.observations()[0],
                                         observe(corrector.observations()[0], e.run.states, e.plant.spec.refine, scene.spec.time_step)));
  }
  std::printf("[chain from files] true miss per trial:");
  for (double m : true_miss) std::printf(" %.3f mm", 1e3 * m);
  std::printf("\n");
  EXPECT_GT(true_miss.front(), 5e-3);
  EXPECT_LT(true_miss.back(), 1e-3);
}

}  // namespace
}  // namespace fling
