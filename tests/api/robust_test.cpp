// SPDX-License-Identifier: MIT
// Issue 20: the robust objective (mean or smooth maximum over model variants) and its gradient; the task
// residuals' Jacobian that the corrector uses. Both against the one central-difference checker.
#include <gtest/gtest.h>

#include "fling/api/solve_scene.hpp"
#include "fling/core/error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/robust/robust_problem.hpp"
#include "fling/scene/robust_scene.hpp"
#include "fling/scene/task_observations.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

MatX reshaped(const VecX& u, int n, int nc) {
  MatX U(n, nc);
  for (int i = 0; i < n; ++i) U.row(i) = u.segment(i * nc, nc).transpose();
  return U;
}
VecX flat(const MatX& U) {
  VecX u(U.size());
  for (Eigen::Index i = 0; i < U.rows(); ++i) u.segment(i * U.cols(), U.cols()) = U.row(i).transpose();
  return u;
}

/// The pendulum's controls a little way from holding still: a swing the objective has gradients along.
MatX swing(const Scene& scene) {
  bool held = false;
  MatX U = scene_controls(scene, "", held);
  for (Eigen::Index i = 0; i < U.rows(); ++i)
    for (Eigen::Index j = 0; j < U.cols(); ++j) U(i, j) += 0.3 * std::sin(0.05 * (i + 1) * (j + 1)) * (i + 1.0) / U.rows();
  return U;
}

RobustSpec three_variants(RobustAggregate aggregate) {
  RobustSpec r;
  r.aggregate = aggregate;
  r.sharpness = 5;
  SceneOverrides soft, heavy;
  soft.cable_stiffness = ParameterOverride{std::nullopt, 0.5};
  heavy.density = ParameterOverride{std::nullopt, 1.3};
  heavy.damping = ParameterOverride{0.5, 1};
  r.variants = {SceneOverrides{}, soft, heavy};
  return r;
}

class RobustGradient : public ::testing::TestWithParam<RobustAggregate> {};

TEST_P(RobustGradient, MatchesCentralDifferences) {
  const Scene scene = load_scene(kScenes + "pendulum_hit_1.json");
  const RobustScene robust = build_robust_scene(scene, three_variants(GetParam()));
  const RobustProblem& p = robust.problem;
  const int n = p.num_steps(), nc = p.num_controls();
  const MatX U = swing(scene);
  RobustEvaluation e = robust_evaluate(p, U, true);
  ASSERT_TRUE(e.ok);
  const RobustDerivatives d = robust_derivatives(p, e, U, false);
  const auto f = [&](const VecX& u) { return robust_evaluate(p, reshaped(u, n, nc), false).objective; };
  const FdReport r = check_gradient(f, flat(U), d.gradient);
  EXPECT_TRUE(r.passes(1e-5)) << r.summary();
}

INSTANTIATE_TEST_SUITE_P(Aggregates, RobustGradient,
                         ::testing::Values(RobustAggregate::mean, RobustAggregate::smooth_max));

TEST(RobustObjective, OneVariantIsThePlainObjective) {
  const Scene scene = load_scene(kScenes + "pendulum_hit_1.json");
  for (RobustAggregate aggregate : {RobustAggregate::mean, RobustAggregate::smooth_max}) {
    RobustSpec one;
    one.aggregate = aggregate;
    one.variants = {SceneOverrides{}};
    const RobustScene robust = build_robust_scene(scene, one);
    const Problem plain = build_problem(scene, scene_objective(scene));
    const MatX U = swing(scene);
    RobustEvaluation e = robust_evaluate(robust.problem, U, true);
    Trajectory t = simulate(plain, U, true);
    ASSERT_TRUE(e.ok && t.ok());
    const double O = objective_value(plain, trajectory_ref(plain, t, U));
    EXPECT_NEAR(e.objective, O, 1e-12 * std::abs(O));
    const VecX g = total_gradient(plain, t, U);
    const RobustDerivatives d = robust_derivatives(robust.problem, e, U, false);
    EXPECT_LE((d.gradient - g).norm(), 1e-10 * g.norm());
  }
}

TEST(TaskResiduals, JacobianMatchesCentralDifferences) {
  const Scene scene = load_scene(kScenes + "whip_1.json");  // a target and a velocity target on a node set
  const Problem p = build_problem(scene, scene_objective(scene));
  const std::vector<TaskObservation> obs = task_observations(scene);
  ASSERT_EQ(obs.size(), 2u);
  bool held = false;
  const MatX U0 = scene_controls(scene, "", held);
  MatX U = U0;
  for (Eigen::Index i = 0; i < U.rows(); ++i) U(i, 1) += 0.2 * (i + 1.0) / U.rows();
  Trajectory t = simulate(p, U, true);
  ASSERT_TRUE(t.ok());
  const MatX J = task_residual_jacobian(obs, p, t, linearize(p, t, U));
  const int n = p.num_steps, nc = p.num_controls();
  const auto r = [&](const VecX& u) {
    const Trajectory tu = simulate(p, reshaped(u, n, nc), false);
    return task_residuals(obs, tu.states, 1, p.time_step());
  };
  const FdReport report = check_jacobian(r, flat(U), J);
  EXPECT_TRUE(report.passes(1e-5)) << report.summary();
}

TEST(RobustSolve, OtherSolversRefuseWithAClearError) {
  SceneSpec spec = read_scene(kScenes + "pendulum_hit_1.json");
  spec.robust = three_variants(RobustAggregate::mean);
  const Scene scene = build_scene(spec);
  SolveSettings s;
  s.solver = SolverKind::ddp;
  try {
    solve_scene(scene, s);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--solver");
    EXPECT_NE(std::string(e.what()).find("Newton only"), std::string::npos);
  }
}

TEST(RobustSolve, NewtonReportsEveryVariant) {
  SceneSpec spec = read_scene(kScenes + "pendulum_hit_1.json");
  spec.robust = three_variants(RobustAggregate::mean);
  const Scene scene = build_scene(spec);
  SolveSettings s;
  s.refine = 1;
  const ScenePlan plan = solve_scene(scene, s);
  ASSERT_TRUE(plan.robust.has_value());
  ASSERT_EQ(plan.robust->variants.size(), 3u);
  for (size_t i = 1; i < plan.result.log.size(); ++i) EXPECT_LE(plan.result.log[i].objective, plan.result.log[i - 1].objective);
  std::printf("[robust pendulum] %d iterations, misses", plan.result.iterations());
  for (const RobustVariantReport& v : plan.robust->variants) {
    ASSERT_TRUE(v.ok);
    std::printf(" %s %.2e m", v.name.c_str(), v.task[0].distance);
    EXPECT_LT(v.task[0].distance, 0.02);
  }
  std::printf("\n");
}

}  // namespace
}  // namespace fling
