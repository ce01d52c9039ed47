// SPDX-License-Identifier: MIT
// The accuracy loop on the pendulum (scenes/pendulum_hit_1.json, knots every 25 ms): with TOL = 0.1 mm it
// solves at h (the hit moves 0.22 mm at h/2), halves h once (0.05 mm) and stops there; bad tolerances are
// errors naming the field; the command line's --accuracy, --export-rate and --knot-spacing are checked.
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fling/core/error.hpp"
#include "fling/opt/newton_solver.hpp"
#include "fling/opt/spline/knot_objective.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#include "fling/scene/accuracy_solve.hpp"
#include "fling/scene/refined_scene.hpp"
#include "support/cli_run.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

/// pendulum_hit_1 on knots every 25 ms, and its held knots (the accuracy loop's start).
struct SplinePendulum {
  SceneSpec spec = read_scene(kScenes + "pendulum_hit_1.json");
  Scene scene;
  MatX held;
  SplinePendulum() {
    spec.solver.spline = SplineSpec{0.025, "/solver/controls/spline/knot_spacing"};
    scene = build_scene(spec);
    held = ControlSpline(0.025, spec.steps * spec.time_step, scene.initial_controls).held_knots();
  }
};

TEST(AccuracySolve, PendulumHalvesTheStepUntilTheMetricsAgreeAndStopsThere) {
  const SplinePendulum pendulum;
  const SceneSpec& spec = pendulum.spec;
  AccuracyOptions options;
  options.tolerance = 1e-4;
  int levels_seen = 0;
  const AccuracyResult a = solve_to_accuracy(
      pendulum.scene, pendulum.held, options,
      [](const Scene&, const Problem& p, const MatX& K, int) { return solve_newton(p, K); },
      [&](const AccuracyLevel&) { ++levels_seen; });
  ASSERT_EQ(a.levels.size(), 2u);
  EXPECT_EQ(levels_seen, 2);
  EXPECT_TRUE(a.reached);
  EXPECT_FALSE(a.levels[0].agreed);
  EXPECT_GT(a.levels[0].change.position, options.tolerance);
  EXPECT_TRUE(a.levels[1].agreed);
  EXPECT_LE(a.levels[1].change.position, options.tolerance);
  EXPECT_DOUBLE_EQ(a.levels[1].time_step, spec.time_step / 2);
  EXPECT_EQ(a.levels[1].steps, 2 * spec.steps);
  EXPECT_DOUBLE_EQ(a.scene.spec.time_step, spec.time_step / 2);
  for (const AccuracyLevel& l : a.levels) {
    EXPECT_TRUE(is_converged(l.status)) << to_string(l.status);
    ASSERT_EQ(l.at_h.size(), 1u);
    EXPECT_LT(l.at_h[0].distance, 1e-4);  // each level solves its own h
  }
  // The second level starts from the first one's knots: it needs fewer iterations.
  EXPECT_LT(a.levels[1].iterations, a.levels[0].iterations);
  ASSERT_EQ(a.extrapolated.size(), 1u);
  // Richardson from h and h/2 (BDF2): p_h/2 + (p_h/2 − p_h)/3 — within TOL/3 of the metric at h/2.
  EXPECT_NEAR(a.extrapolated[0].distance, a.levels[1].at_half[0].distance, options.tolerance / 3 + 1e-12);
  std::printf("[accuracy] h %.4g: %d its, change %.3f mm; h %.4g: %d its, change %.3f mm; extrapolated %.3f mm\n",
              a.levels[0].time_step, a.levels[0].iterations, 1e3 * a.levels[0].change.position, a.levels[1].time_step,
              a.levels[1].iterations, 1e3 * a.levels[1].change.position, 1e3 * a.extrapolated[0].distance);
}

// A loop continued from the levels done and the next level's initial decision (what a checkpoint holds at
// a level's end) makes the same plan as the uninterrupted loop, bit for bit; a checkpoint of another scene or
// one that should have stopped is refused.
TEST(AccuracySolve, ContinuedAfterALevelItMakesTheSamePlanBitForBit) {
  const SplinePendulum pendulum;
  const Scene& scene = pendulum.scene;
  AccuracyOptions options;
  options.tolerance = 1e-5;
  options.max_levels = 3;
  const LevelSolver newton = [](const Scene&, const Problem& p, const MatX& K, int) { return solve_newton(p, K); };
  const MatX& K0 = pendulum.held;
  std::vector<std::pair<std::vector<AccuracyLevel>, MatX>> boundaries;
  const AccuracyResult whole = solve_to_accuracy(scene, K0, options, newton, {},
                                                 [&](const std::vector<AccuracyLevel>& done, const MatX& next) {
                                                   boundaries.emplace_back(done, next);
                                                 });
  ASSERT_GE(boundaries.size(), 1u);
  for (const auto& [done, next] : boundaries) {
    std::vector<int> levels_run;
    const AccuracyResult continued = solve_to_accuracy(
        scene, next, options,
        [&](const Scene& s, const Problem& p, const MatX& K, int level) {
          levels_run.push_back(level);
          return newton(s, p, K, level);
        },
        {}, {}, &done);
    ASSERT_EQ(continued.levels.size(), whole.levels.size());
    EXPECT_EQ(levels_run.front(), static_cast<int>(done.size()));
    EXPECT_EQ(continued.solve.knots, whole.solve.knots);  // bit for bit
    EXPECT_EQ(continued.solve.controls, whole.solve.controls);
    EXPECT_EQ(continued.reached, whole.reached);
    EXPECT_EQ(continued.scene.spec.steps, whole.scene.spec.steps);
    for (size_t l = 0; l < whole.levels.size(); ++l) EXPECT_EQ(continued.levels[l].objective, whole.levels[l].objective);
  }
  // Levels of another scene (other steps), and levels past the loop's end, are refused by name.
  std::vector<AccuracyLevel> other = boundaries.front().first;
  other.back().steps += 1;
  EXPECT_THROW(solve_to_accuracy(scene, K0, options, newton, {}, {}, &other), InputError);
  std::vector<AccuracyLevel> agreed = boundaries.front().first;
  agreed.back().agreed = true;
  EXPECT_THROW(solve_to_accuracy(scene, K0, options, newton, {}, {}, &agreed), InputError);
}

TEST(AccuracySolve, VelocityMetricsAreTheSchemesVelocityWithSplinesAndTheBackwardDifferenceOtherwise) {
  // whip_1's rod swung by a smooth joint motion (knots every 25 ms, 40 steps). Per-step scenes report (and
  // optimize) the backward difference exactly as before; spline scenes and the accuracy loop the scheme's
  // BDF2 velocity (3x̄_n − 4x̄_{n−1} + x̄_{n−2})/(2h) (docs/derivatives.md, "Velocities").
  SceneSpec spec = read_scene(kScenes + "whip_1.json");
  SceneSpec per_step = spec;
  spec.solver.spline = SplineSpec{0.025, "/solver/controls/spline/knot_spacing"};
  const Scene spline_scene = build_scene(spec), step_scene = build_scene(per_step);
  const Problem p = build_problem(spline_scene, scene_objective(spline_scene));
  MatX K = p.spline->held_knots();
  for (Eigen::Index j = 0; j < K.rows(); ++j)
    K.row(j).array() += 0.2 * std::sin(3.0 * static_cast<double>(j) / static_cast<double>(K.rows()));
  const MatX U = sample(problem_step_samples(p), *p.spline, K);
  const Trajectory t = rollout(*spline_scene.model, spline_scene.initial_history, spline_scene.step_anchors(&U));
  ASSERT_TRUE(t.ok());
  const auto velocity_metric = [](const std::vector<TaskMetric>& m) {
    for (const TaskMetric& x : m)
      if (x.kind == "velocity") return x;
    ADD_FAILURE() << "no velocity metric";
    return TaskMetric{};
  };
  const std::vector<int> tip = select_nodes(spline_scene.mesh, spec.objective->velocities[0].nodes,
                                            spline_scene.node_sets, "");
  const auto mean = [&](int k) {
    Vec3 m = Vec3::Zero();
    for (int i : tip) m += t.states[k].segment<3>(3 * i);
    return Vec3(m / static_cast<double>(tip.size()));
  };
  const int n = spec.steps;
  const double h = spec.time_step;
  const Vec3 backward = (mean(n) - mean(n - 1)) / h;
  const Vec3 bdf2 = (1.5 * mean(n) - 2.0 * mean(n - 1) + 0.5 * mean(n - 2)) / h;
  const TaskMetric per_step_metric = velocity_metric(task_metrics(step_scene, t.states));
  EXPECT_EQ(per_step_metric.speed, backward.norm());  // bit for bit: per-step scenes as before
  EXPECT_NEAR(velocity_metric(task_metrics(step_scene, t.states, VelocityEstimate::scheme)).speed, bdf2.norm(), 1e-12);
  EXPECT_NEAR(velocity_metric(task_metrics(spline_scene, t.states)).speed, bdf2.norm(), 1e-12);
  EXPECT_GT(std::abs(bdf2.norm() - backward.norm()), 1e-3);  // they differ: the test tells them apart
  // The spline scene's objective term reads the same velocity.
  const double w = spec.objective->velocities[0].weight;
  const Vec3 target = *spec.objective->velocities[0].target;
  const std::vector<std::string>& names = p.term_names;
  const Trajectory& traj = t;
  std::vector<double> values;
  objective_value(p, trajectory_ref(p, traj, U), &values);
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == spec.objective->velocities[0].name) {
      EXPECT_NEAR(values[i], 0.5 * w * (bdf2 - target).squaredNorm(), 1e-12 * (1 + values[i]));
    }
  }
}

TEST(AccuracySolve, ExtrapolationReadsTheFineRolloutAtTheSameTimeForStepNumberedTargets) {
  // pendulum_hit_2 names its first hit by step number ("step": 30 at h = 25 ms): the fine rollout's step is
  // 60. Richardson then lies within |Δ|/3 of the fine metric for every target (it once read step 30 of the
  // fine rollout, t = 0.375 s, and extrapolated the first hit to 228 mm).
  SceneSpec spec = read_scene(kScenes + "pendulum_hit_2.json");
  spec.solver.spline = SplineSpec{0.025, "/solver/controls/spline/knot_spacing"};
  const Scene coarse = build_scene(spec);
  const Scene fine = build_scene(refined_spec(spec, 2));
  const Problem p = build_problem(coarse, scene_objective(coarse));
  MatX K = p.spline->held_knots();
  for (Eigen::Index j = 0; j < K.rows(); ++j)
    K.row(j).array() += 0.2 * std::sin(3.0 * static_cast<double>(j) / static_cast<double>(K.rows()));
  const auto states_at = [&](const Scene& s) {
    const MatX U = sample(step_samples(*p.spline, s.spec.time_step, s.spec.steps), *p.spline, K);
    Trajectory t = rollout(*s.model, s.initial_history, s.step_anchors(&U));
    EXPECT_TRUE(t.ok());
    return t.states;
  };
  const std::vector<VecX> xc = states_at(coarse), xf = states_at(fine);
  const std::vector<TaskMetric> mc = task_metrics(coarse, xc), mf = task_metrics(fine, xf);
  const std::vector<TaskMetric> e = extrapolated_metrics(coarse, xc, fine, xf);
  ASSERT_EQ(e.size(), mc.size());
  ASSERT_GE(e.size(), 2u);
  for (size_t i = 0; i < e.size(); ++i) {
    ASSERT_EQ(e[i].kind, "target");
    const TargetSpec& t = spec.objective->targets[i];
    const std::vector<int> nodes = select_nodes(coarse.mesh, t.nodes, coarse.node_sets, "");
    const auto mean = [&](const VecX& x) {
      Vec3 m = Vec3::Zero();
      for (int j : nodes) m += x.segment<3>(3 * j);
      return Vec3(m / static_cast<double>(nodes.size()));
    };
    const int k = mc[i].step;
    EXPECT_EQ(mf[i].step, 2 * k) << e[i].name;
    const Vec3 pc = mean(xc[k]), pf = mean(xf[2 * k]);
    // BDF2: p∞ = p_f + (p_f − p_c)/3.
    EXPECT_NEAR(e[i].distance, (pf + (pf - pc) / 3.0 - t.position).norm(), 1e-12) << e[i].name;
    EXPECT_NEAR(e[i].time, mc[i].time, 1e-12);
  }
}

TEST(AccuracySolve, MetricChangeSeparatesPositionsAndVelocities) {
  std::vector<TaskMetric> a(2), b(2);
  a[0].kind = b[0].kind = "target", a[0].name = b[0].name = "hit";
  a[0].distance = 1e-5, b[0].distance = 2e-3;
  a[1].kind = b[1].kind = "velocity", a[1].name = b[1].name = "speed";
  a[1].speed = 3.0, b[1].speed = 2.995;
  const MetricChange c = metric_change(a, b);
  EXPECT_NEAR(c.position, 1.99e-3, 1e-15);
  EXPECT_EQ(c.position_metric, "hit");
  EXPECT_NEAR(c.velocity, 5e-3, 1e-12);
  AccuracyOptions o;
  o.tolerance = 1e-3;
  EXPECT_FALSE(c.within(o));  // 1.99 mm > 1 mm
  o.tolerance = 2e-3;
  EXPECT_TRUE(c.within(o));  // and 5 mm/s ≤ 20 mm/s
}

TEST(AccuracySolve, ToleranceMustBePositive) {
  for (const double tol : {0.0, -1e-3}) {
    AccuracyOptions o;
    o.tolerance = tol;
    try {
      o.validate("scene.json", "--accuracy");
      ADD_FAILURE() << "TOL " << tol << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "--accuracy");
      EXPECT_NE(std::string(e.what()).find("must be > 0"), std::string::npos) << e.what();
    }
  }
}

TEST(AccuracySolve, CommandLineRejectsBadAccuracyExportRateAndKnotSpacing) {
  const std::string scene = testing::kScenes + "pendulum_hit_1.json";
  const std::string out = (std::filesystem::temp_directory_path() / ("fling_accuracy_cli_" + std::to_string(::getpid()))).string();
  struct Bad { std::string args, field, words; };
  for (const Bad& b : {Bad{"--knot-spacing 0.025 --accuracy 0", "--accuracy", "must be > 0"},
                       Bad{"--knot-spacing 0.025 --accuracy -0.001", "--accuracy", "must be > 0"},
                       Bad{"--knot-spacing 0.025 --export-rate 0", "--export-rate", "must be > 0"},
                       Bad{"--knot-spacing 0.025 --accuracy 1e-4 --accuracy-levels 0", "--accuracy-levels",
                           "at least 1 level"},
                       Bad{"--export-rate 100", "--export-rate", "needs spline controls"},
                       Bad{"--knot-spacing 0", "--knot-spacing", "must be > 0"},
                       Bad{"--knot-spacing 0.3", "--knot-spacing", "needs at least 4"}}) {
    const testing::CliRun r = testing::run_cli("solve " + scene + " --quiet --out " + out + " " + b.args);
    EXPECT_NE(r.code, 0) << b.args;
    EXPECT_NE(r.output.find(b.field), std::string::npos) << b.args << ": " << r.output;
    EXPECT_NE(r.output.find(b.words), std::string::npos) << b.args << ": " << r.output;
  }
}

TEST(AccuracySolve, CommandLineWritesLevelsAndAnExactRobotRateExport) {
  const std::string out = (std::filesystem::temp_directory_path() / ("fling_accuracy_cli_ok_" + std::to_string(::getpid()))).string();
  const testing::CliRun r = testing::run_cli("solve " + testing::kScenes +
                                             "pendulum_hit_1.json --quiet --knot-spacing 0.025 --accuracy 1e-4 "
                                             "--export-rate 250 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json s;
  std::ifstream(out + "/summary.json") >> s;
  ASSERT_EQ(s["accuracy"]["levels"].size(), 2u);
  EXPECT_TRUE(s["accuracy"]["reached"].get<bool>());
  EXPECT_EQ(s["controls"]["kind"], "spline");
  EXPECT_EQ(s["export"]["rate"].get<double>(), 250.0);
  EXPECT_EQ(s["export"]["samples"].get<int>(), 168);  // t = k/250 ≤ 0.6667 s (k ≤ 166), then T
  EXPECT_EQ(s["export"]["joints"].size(), 7u);
  nlohmann::json jt;
  std::ifstream(out + "/joint_trajectory.json") >> jt;
  ASSERT_EQ(jt["points"].size(), 168u);
  // Starts at rest: exact zero velocity and acceleration at t = 0.
  for (const double v : jt["points"][0]["velocities"]) EXPECT_NEAR(v, 0.0, 1e-12);
  for (const double a : jt["points"][0]["accelerations"]) EXPECT_NEAR(a, 0.0, 1e-9);
}

TEST(AccuracySolve, TheLevelCapStopsTheLoopUnreached) {
  // pendulum_hit_1 needs two levels for 0.1 mm (the test above); capped at one it stops there, unreached.
  const std::string out = (std::filesystem::temp_directory_path() / ("fling_accuracy_cap_" + std::to_string(::getpid()))).string();
  const testing::CliRun r = testing::run_cli("solve " + testing::kScenes +
                                             "pendulum_hit_1.json --quiet --knot-spacing 0.025 --accuracy 1e-4 "
                                             "--accuracy-levels 1 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json s;
  std::ifstream(out + "/summary.json") >> s;
  EXPECT_EQ(s["accuracy"]["levels"].size(), 1u);
  EXPECT_FALSE(s["accuracy"]["reached"].get<bool>());
}

}  // namespace
}  // namespace fling
