// SPDX-License-Identifier: MIT
// Issue 21: the closed loop — the plant's pushes, DDP's feedback law, model-predictive control, and the
// real-time accounting of its updates.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/api/closed_loop.hpp"
#include "fling/core/error.hpp"
#include "support/input_error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

std::string error_of(const std::function<void()>& f) { return testing::input_error_message(f); }

const Scene& pendulum() {
  static const Scene scene = load_scene(kScenes + "pendulum_hit_1.json");
  return scene;
}

NewtonSolverOptions tight() {
  NewtonSolverOptions o;
  o.hessian = NewtonHessian::hybrid;
  o.relative_decrease = 0;
  o.gradient_tolerance = 1e-11;
  o.max_iterations = 60;
  return o;
}

/// The pendulum's plan on the nominal model, converged tightly (the feedback law is the derivative of the
/// optimum), solved once for every test here.
const MatX& pendulum_plan() {
  static const MatX plan = [] {
    const Scene& s = pendulum();
    bool held = false;
    return solve_newton(build_problem(s, scene_objective(s)), scene_controls(s, "", held), tight()).controls;
  }();
  return plan;
}

double hit_miss(const ClosedLoopRun& run) {
  for (const TaskMetric& m : run.task)
    if (m.name == "hit") return m.distance;
  ADD_FAILURE() << "no hit metric";
  return 0;
}

/// A push of the bob at t = 1/3 s, 0.2 m/s sideways (−y, away from the target).
PlantSpec pushed(int refine) {
  return read_plant_text(R"({"name": "pushed", "refine": )" + std::to_string(refine) +
                             R"(, "disturbances": [{"nodes": [0], "time": 0.3333333333333333, "impulse": [0, -0.009, 0]}]})",
                         "pushed.json");
}

ControllerSettings controller(ControllerKind kind) {
  ControllerSettings c;
  c.kind = kind;
  c.latency = 0.0;  // reproducible
  return c;
}

TEST(ClosedLoop, BadDisturbanceNamesTheField) {
  const std::string off_grid = R"({"disturbances": [{"nodes": [0], "time": 0.1234, "impulse": [0, 1, 0]}]})";
  EXPECT_NE(error_of([&] { build_plant(pendulum(), read_plant_text(off_grid, "p.json")); }).find("p.json: /disturbances/0/time"),
            std::string::npos);
  const std::string late = R"({"refine": 1, "disturbances": [{"nodes": [0], "time": 2, "impulse": [0, 1, 0]}]})";
  EXPECT_NE(error_of([&] { build_plant(pendulum(), read_plant_text(late, "p.json")); }).find("inside the motion"),
            std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"disturbances": [{"nodes": [0], "time": 0.5, "impulse": [0, 1]}]})", "p.json"); })
                .find("/disturbances/0/impulse"), std::string::npos);
  EXPECT_NE(error_of([] { read_plant_text(R"({"disturbances": [{"nodes": [0], "time": 0.5, "impulse": [0, 1, 0], "force": [0, 1, 0]}]})", "p.json"); })
                .find("/disturbances/0/force"), std::string::npos);
  const std::string no_node = R"({"refine": 1, "disturbances": [{"nodes": [7], "time": 0.1111111111111111, "impulse": [0, 1, 0]}]})";
  EXPECT_NE(error_of([&] { build_plant(pendulum(), read_plant_text(no_node, "p.json")); }).find("/disturbances/0/nodes"),
            std::string::npos);
}

TEST(ClosedLoop, BadSettingsNameTheSetting) {
  ControllerSettings c;
  c.tick = 0.015;  // not a multiple of h = 1/90 s
  EXPECT_NE(error_of([&] { c.validate(pendulum()); }).find("--tick"), std::string::npos);
  c = {};
  c.iterations = 0;
  EXPECT_NE(error_of([&] { c.validate(pendulum()); }).find("--iterations"), std::string::npos);
  EXPECT_NE(error_of([] { parse_controller("pid", "--controller"); }).find("--controller"), std::string::npos);
}

TEST(ClosedLoop, TheScenesControlSectionSetsTheDefaults) {
  const SceneSpec whip = read_scene(kScenes + "whip_1.json");
  ASSERT_TRUE(whip.control.has_value());
  EXPECT_EQ(*whip.control->tick, 0.125);
  EXPECT_EQ(*whip.control->iterations, 4);
  SceneSpec spec = read_scene(kScenes + "pendulum_hit_1.json");
  spec.control = ControlSpec{0.015, 2, 0.1, "/control"};
  Scene off_grid = build_scene(spec);
  EXPECT_NE(error_of([&] { controller_defaults(off_grid); }).find("/control/tick"), std::string::npos);
  spec.control->tick = 2 * spec.time_step;
  const ControllerSettings s = controller_defaults(build_scene(spec));
  EXPECT_DOUBLE_EQ(s.tick, 2 * spec.time_step);
  EXPECT_EQ(s.iterations, 2);
  EXPECT_EQ(s.time_budget, 0.1);
  EXPECT_NE(error_of([] { read_scene_text(R"({"object": {"point_mass": {"mass": 1, "position": [0, 0, 0]}}, "control": {"iterations": 0}})",
                                          "s.json", "."); })
                .find("s.json: /control/iterations"), std::string::npos);
}

TEST(ClosedLoop, PushChangesTheVelocityByImpulseOverMass) {
  // The bob (45 g) pushed with 0.009 N·s: 0.2 m/s, less what the cable and gravity take in one step.
  const Scene& s = pendulum();
  const Plant plain = build_plant(s, read_plant_text(R"({"refine": 1})", "p.json"));
  const Plant push = build_plant(s, pushed(1));
  ASSERT_EQ(push.impulses.size(), 1u);
  EXPECT_NEAR(push.impulses[0].velocity_change.y(), -0.2, 1e-12);
  const int j = push.impulses[0].step;
  EXPECT_EQ(j, 30);
  PlantSimulation a(*plain.scene, {}), b(*push.scene, push.impulses);
  const VecX anchors = s.anchors_for(s.initial_controls);
  for (int k = 0; k < j + 1; ++k) ASSERT_TRUE(a.step(anchors) && b.step(anchors));
  const double h = s.spec.time_step;
  // The step after the push moves the bob by Δv·h more (to first order in h: forces differ by O(h·Δv)).
  const Vec3 extra = (b.states()[j + 1] - a.states()[j + 1]).head<3>() - (b.states()[j] - a.states()[j]).head<3>();
  EXPECT_NEAR(extra.y() / h, -0.2, 0.2 * 0.02);
  EXPECT_EQ((b.states()[j] - a.states()[j]).norm(), 0.0);  // a push moves nothing at once
}

TEST(ClosedLoop, FeedbackLawIsTheDerivativeOfTheOptimalFirstControl) {
  // K_0 of DDP's backward pass at the optimum: how the optimal u_0 moves with the start (the bob displaced
  // at rest, every history state by δ). Checked against re-solving the problem from displaced starts.
  const Scene& s = pendulum();
  const Problem nominal = build_problem(s, scene_objective(s));
  IlqrOptions o;
  o.second_order = true;
  o.lambda = 1e-12;
  const FeedbackLaw law = feedback_gains(nominal, pendulum_plan(), o);
  ASSERT_EQ(law.gains.size(), static_cast<size_t>(s.spec.steps));
  const int nx = nominal.num_dofs();
  MatX dz_ddelta = MatX::Zero(law.gains[0].cols(), 3);
  for (int l = 0; l < law.state_blocks[0]; ++l) dz_ddelta.block(l * nx, 0, 3, 3).setIdentity();
  const MatX analytic = law.gains[0] * dz_ddelta;
  const auto first_control = [&](const VecX& delta) {
    Problem p = nominal;
    for (VecX& x : p.initial_history) x.head<3>() += delta;
    return VecX(solve_newton(p, pendulum_plan(), tight()).controls.row(0).transpose());
  };
  FdOptions fd;
  fd.step = 1e-4;
  const FdReport r = check_jacobian(first_control, VecX::Zero(3), analytic, fd);
  EXPECT_TRUE(r.passes(2e-3)) << r.summary();
  EXPECT_GT(analytic.norm(), 1e-3);  // a law that does something
}

TEST(ClosedLoop, PlantEqualToTheModelReproducesTheOpenLoopPlan) {
  const Scene& s = pendulum();
  const PlantSpec same = read_plant_text(R"({"refine": 1})", "same.json");
  const ClosedLoopRun open = run_closed_loop(s, pendulum_plan(), same, controller(ControllerKind::open_loop));
  ASSERT_TRUE(open.ok) << open.failure;
  // As `fling execute` runs it.
  const PlanExecution e = execute_plan(s, commanded_from_controls(s, pendulum_plan()), same);
  ASSERT_EQ(e.run.states.size(), open.states.size());
  EXPECT_EQ((e.run.states.back() - open.states.back()).norm(), 0.0);
  EXPECT_LT(hit_miss(open), 1e-4);
  for (ControllerKind kind : {ControllerKind::feedback, ControllerKind::mpc}) {
    const ClosedLoopRun run = run_closed_loop(s, pendulum_plan(), same, controller(kind));
    ASSERT_TRUE(run.ok) << run.failure;
    EXPECT_GT(run.ticks.size(), 10u);
    double worst = 0;
    for (size_t k = 0; k < run.states.size(); ++k) worst = std::max(worst, (run.states[k] - open.states[k]).norm());
    EXPECT_LT(worst, 1e-6) << to_string(kind);
    EXPECT_NEAR(hit_miss(run), hit_miss(open), 1e-6) << to_string(kind);
  }
}

TEST(ClosedLoop, MpcAndFeedbackMissLessThanOpenLoopAfterAPush) {
  const Scene& s = pendulum();
  const PlantSpec plant = pushed(2);
  const double open = hit_miss(run_closed_loop(s, pendulum_plan(), plant, controller(ControllerKind::open_loop)));
  ControllerSettings mpc = controller(ControllerKind::mpc);
  mpc.tick = 2 * s.spec.time_step;
  mpc.latency = 0.02;
  const ClosedLoopRun m = run_closed_loop(s, pendulum_plan(), plant, mpc);
  ASSERT_TRUE(m.ok) << m.failure;
  const ClosedLoopRun f = run_closed_loop(s, pendulum_plan(), plant, controller(ControllerKind::feedback));
  ASSERT_TRUE(f.ok) << f.failure;
  EXPECT_GT(open, 5e-3);  // the push matters
  EXPECT_LT(hit_miss(m), 0.3 * open);
  EXPECT_LT(hit_miss(f), 0.5 * open);
  // The last update's prediction of the hit is what the plant then does, to within the plant's finer step.
  ASSERT_FALSE(m.ticks.back().predicted.empty());
  EXPECT_EQ(m.ticks.back().predicted[0].name, "hit");
  EXPECT_NEAR(m.ticks.back().predicted[0].distance, hit_miss(m), 2e-4);
}

TEST(ClosedLoop, AnUpdateTakesOverOnlyAfterItsLatency) {
  const Scene& s = pendulum();
  const double h = s.spec.time_step;
  const PlantSpec plant = pushed(2);
  ControllerSettings slow = controller(ControllerKind::mpc);
  slow.tick = 3 * h;
  slow.latency = 0.1;  // longer than a tick: updates are skipped while one computes
  const ClosedLoopRun run = run_closed_loop(s, pendulum_plan(), plant, slow);
  ASSERT_TRUE(run.ok) << run.failure;
  const ClosedLoopRun open = run_closed_loop(s, pendulum_plan(), plant, controller(ControllerKind::open_loop));
  ASSERT_GE(run.ticks.size(), 3u);
  for (size_t k = 0; k < run.ticks.size(); ++k) {
    const TickRecord& t = run.ticks[k];
    EXPECT_DOUBLE_EQ(t.applied_at, t.time + 0.1);
    if (k + 1 < run.ticks.size()) {
      // The next update starts at the first tick at or after this one took over.
      const int m = 3;
      const int next = static_cast<int>(std::ceil(t.applied_at / (m * h) - 1e-9)) * m;
      EXPECT_EQ(run.ticks[k + 1].step, next);
    }
  }
  // Until the first update is in force the robot runs the plan as it was: the joints equal open loop's up to
  // t = 0.1 s, and differ after (the plant starts at the model's equilibrium, so the update corrects only
  // the push, which comes later: the first updates change the plan by their warm start's iteration alone).
  const double hf = run.plant.scene->spec.time_step;
  for (int j = 0; j < run.executed.rows(); ++j) {
    const double t = (j + 1) * hf;
    const double d = (run.executed.row(j) - open.executed.row(j)).norm();
    if (t <= 0.1 + 1e-12) {
      EXPECT_EQ(d, 0.0) << "t = " << t;
    }
  }
  EXPECT_GT((run.executed.bottomRows(1) - open.executed.bottomRows(1)).norm(), 1e-6);

  // Measured latency: each update's is its own compute time, and it takes over then.
  ControllerSettings measured = controller(ControllerKind::mpc);
  measured.latency.reset();
  const ClosedLoopRun m = run_closed_loop(s, pendulum_plan(), plant, measured);
  ASSERT_TRUE(m.ok) << m.failure;
  for (const TickRecord& t : m.ticks) {
    EXPECT_EQ(t.latency, t.compute_seconds);
    EXPECT_DOUBLE_EQ(t.applied_at, t.time + t.compute_seconds);
    EXPECT_GT(t.compute_seconds, 0.0);
  }
}

TEST(ClosedLoop, MpcOnMarkersAloneEstimatesTheStateAndStillCorrectsThePush) {
  // The controller sees the bob only as a marker with 0.1 mm noise; the estimate follows the plant to about
  // the noise, and MPC on it still corrects most of the push (the velocity from noisy positions costs it:
  // 0.7–4.7 mm over seeds 1–5, against 0.3 mm on the full state).
  const Scene& s = pendulum();
  PlantSpec plant = pushed(2);
  plant.noise.position = 1e-4;
  plant.noise.seed = 4;
  const double open = hit_miss(run_closed_loop(s, pendulum_plan(), plant, controller(ControllerKind::open_loop)));
  ControllerSettings c = controller(ControllerKind::mpc);
  c.tick = 2 * s.spec.time_step;
  c.latency = 0.02;
  c.markers = {MarkerSpec{"bob", Vec3::Zero(), 0}};
  const ClosedLoopRun run = run_closed_loop(s, pendulum_plan(), plant, c);
  ASSERT_TRUE(run.ok) << run.failure;
  ASSERT_EQ(run.estimate_error.size(), static_cast<size_t>(s.spec.steps - 1));
  double mean = 0;
  for (double e : run.estimate_error) mean += e / static_cast<double>(run.estimate_error.size());
  EXPECT_LT(mean, 5e-4);
  EXPECT_GT(mean, 1e-6);  // the noise is seen
  EXPECT_LT(hit_miss(run), 0.3 * open);
  // Full-state observation with the same noise setting is exact: markers change what the controller knows.
  ControllerSettings full = c;
  full.markers.clear();
  EXPECT_NE(hit_miss(run_closed_loop(s, pendulum_plan(), plant, full)), hit_miss(run));
}

TEST(ClosedLoop, RemainingHorizonKeepsTheTermsAfterItsStart) {
  const Scene& s = pendulum();
  MidMotionStart from;
  from.step = 20;
  from.history = s.initial_history;
  from.last_controls = from.controls_before = s.initial_controls;
  const Problem p = build_remaining_problem(s, from);
  EXPECT_EQ(p.num_steps, s.spec.steps - 20);
  // Per-step joint terms for the 40 steps left, and the hit at its step 60 − 20.
  size_t hits = 0;
  for (size_t i = 0; i < p.terms.size(); ++i) hits += p.term_names[i] == "hit";
  EXPECT_EQ(hits, 1u);
  EXPECT_NE(error_of([&] {
              MidMotionStart late = from;
              late.step = s.spec.steps;
              build_remaining_problem(s, late);
            }).find("/objective"),
            std::string::npos);
}

}  // namespace
}  // namespace fling
