// SPDX-License-Identifier: MIT
// The step residual, its Jacobian and the Newton solver on small elastic systems.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "fling/core/error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/mesh/box_mesh.hpp"
#include "fling/physics/strain_rate_damping.hpp"
#include "fling/physics/viscous_damping.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

struct SmallBar {
  TetMesh mesh = box_mesh(5, 2, 2, Vec3(0.2, 0.03, 0.03));
  ElasticBodySpec spec;
  SmallBar() { spec.clamped = nodes_at_min_x(mesh); }
};

class StepSchemes : public ::testing::TestWithParam<const char*> {};

TEST_P(StepSchemes, ConvergedStepSatisfiesTheResidualAndItsFactorIsTheExactJacobian) {
  SmallBar s;
  const BdfScheme scheme = parse_bdf_scheme(GetParam(), "");
  StepModel model(elastic_body(s.mesh, s.spec), scheme, 0.025);
  const VecX x0 = flatten(s.mesh.rest);
  const VecX anchors = rest_anchors(s.mesh, s.spec) + VecX::Constant(3 * s.spec.clamped.size(), 0.01);
  History hist = history_at_rest(x0, scheme);
  std::vector<const VecX*> ptrs;
  for (const auto& h : hist) ptrs.push_back(&h);
  StepData data(model);
  ASSERT_EQ(solve_step(model, ptrs, anchors, data, true), StepStatus::converged);
  EXPECT_LE(data.residual_norm, model.options().tolerance * model.force_scale());
  ASSERT_TRUE(data.factor_exact_at_x);

  // g(x) = M ẍ + ∇W, written out independently of the solver.
  const double h = model.time_step();
  auto residual = [&](const VecX& x) -> VecX {
    VecX acc = scheme.c[0] * x;
    for (int j = 1; j <= scheme.history_size(); ++j) acc += scheme.c[j] * hist[j - 1];
    VecX g;
    model.system().gradient(x, anchors, g);
    return model.mass_diagonal().cwiseProduct(acc) / (h * h) + g;
  };
  EXPECT_LE(residual(data.x).norm(), 1e-8 * model.force_scale());
  const FdReport r = check_jacobian(residual, data.x, MatX(data.dg_dx));
  EXPECT_TRUE(r.passes(1e-6)) << r.summary();

  // The kept factor solves with ∂g/∂x.
  const VecX b = VecX::Random(data.x.size());
  VecX y;
  data.factor->solve(b, y);
  EXPECT_LT((data.dg_dx * y - b).norm(), 1e-9 * b.norm());
}

TEST_P(StepSchemes, ProjectedHessianNewtonReachesTheSameState) {
  SmallBar s;
  const BdfScheme scheme = parse_bdf_scheme(GetParam(), "");
  NewtonOptions projected;
  projected.hessian = HessianMode::projected;
  StepModel exact_model(elastic_body(s.mesh, s.spec), scheme, 0.025);
  StepModel projected_model(elastic_body(s.mesh, s.spec), scheme, 0.025, projected);
  const VecX x0 = flatten(s.mesh.rest);
  std::vector<VecX> anchors(10, rest_anchors(s.mesh, s.spec));
  const Trajectory a = rollout(exact_model, history_at_rest(x0, scheme), anchors);
  const Trajectory b = rollout(projected_model, history_at_rest(x0, scheme), anchors);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT((a.states.back() - b.states.back()).norm(), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Bdf, StepSchemes, ::testing::Values("bdf1", "bdf2"));

TEST(Step, DampedStepSolvesMassTimesAccelerationPlusDampingPlusForces) {
  // A moving history (x_{i−j} = x0 + j·d): damping acts on the scheme's own backward-difference velocity.
  SmallBar s;
  const double h = 0.025, zeta = 4.0;
  for (const BdfScheme& plain : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const BdfScheme scheme = plain.with_damping(zeta, h);
    StepModel model(elastic_body(s.mesh, s.spec), scheme, h);
    const VecX x0 = flatten(s.mesh.rest);
    const VecX d = VecX::Constant(x0.size(), 0.004);
    History hist;
    for (int j = 0; j < scheme.history_size(); ++j) hist.push_back(x0 - j * d);
    std::vector<const VecX*> ptrs;
    for (const auto& x : hist) ptrs.push_back(&x);
    const VecX anchors = rest_anchors(s.mesh, s.spec);
    StepData data(model);
    ASSERT_EQ(solve_step(model, ptrs, anchors, data, true), StepStatus::converged) << plain.name;

    // g(x) = M (ẍ + ζ ẋ) + ∇W with the textbook stencils, independent of the folded coefficients.
    const std::vector<double>& c = plain.c;
    const std::vector<double> b = plain.name == "bdf1" ? std::vector<double>{1, -1} : std::vector<double>{1.5, -2, 0.5};
    auto residual = [&](const VecX& x) -> VecX {
      VecX acc = c[0] * x, vel = b[0] * x;
      for (int j = 1; j < static_cast<int>(c.size()); ++j) acc += c[j] * hist[j - 1];
      for (int j = 1; j < static_cast<int>(b.size()); ++j) vel += b[j] * hist[j - 1];
      VecX g;
      model.system().gradient(x, anchors, g);
      return model.mass_diagonal().cwiseProduct(acc / (h * h) + zeta * vel / h) + g;
    };
    EXPECT_LE(residual(data.x).norm(), 1e-8 * model.force_scale()) << plain.name;
    const FdReport r = check_jacobian(residual, data.x, MatX(data.dg_dx));
    EXPECT_TRUE(r.passes(1e-6)) << plain.name << ": " << r.summary();
  }
  EXPECT_THROW(BdfScheme::bdf2().with_damping(-1.0, h), InputError);
  EXPECT_THROW(BdfScheme::bdf2().with_damping(1.0, h).with_damping(1.0, h), InputError);
}

TEST(Step, InvertingGuessFallsBackAndNeverAcceptsInversion) {
  SmallBar s;
  StepModel model(elastic_body(s.mesh, s.spec), BdfScheme::bdf1(), 0.025);
  const VecX x0 = flatten(s.mesh.rest);
  VecX inverted = x0;
  for (int i = 0; i < s.mesh.num_nodes(); ++i) inverted[3 * i + 2] *= -1.0;  // mirror: every tet inverted
  History hist = history_at_rest(x0, model.scheme());
  std::vector<const VecX*> ptrs = {&hist[0], &hist[1]};
  StepData data(model);
  EXPECT_EQ(solve_step(model, ptrs, rest_anchors(s.mesh, s.spec), data, false, &inverted), StepStatus::converged);
  EXPECT_TRUE(std::isfinite(model.system().energy(data.x, rest_anchors(s.mesh, s.spec))));
}

TEST(Step, IterationCapIsReportedAndTheBestIterateKept) {
  SmallBar s;
  NewtonOptions opt;
  opt.max_iterations = 1;
  opt.tolerance = 1e-14;
  StepModel model(elastic_body(s.mesh, s.spec), BdfScheme::bdf1(), 0.025, opt);
  const VecX x0 = flatten(s.mesh.rest);
  std::vector<VecX> anchors(3, rest_anchors(s.mesh, s.spec) + VecX::Constant(3 * s.spec.clamped.size(), 0.05));
  const Trajectory t = rollout(model, history_at_rest(x0, model.scheme()), anchors);
  EXPECT_FALSE(t.ok());
  EXPECT_EQ(t.failed_step, 0);
  EXPECT_EQ(t.steps[0].status, StepStatus::max_iterations);
  EXPECT_NE(t.failure_message(0.025).find("step 0"), std::string::npos);
}

/// A slender bar (0.4 m, 2×2 nodes across 2 cm) shortened end to end by 2.5 cm, no gravity, a long step
/// (h = 1 s: inertia ≪ stiffness): past the discrete bar's buckling load, the straight compressed state is
/// a saddle of the incremental potential (measured: smallest eigenvalue of ∂g/∂x −0.15 N/m; 2.0 cm: +0.08).
struct BuckledBar {
  TetMesh mesh = box_mesh(12, 2, 2, Vec3(0.4, 0.02, 0.02));
  ElasticBodySpec spec;
  VecX anchors;
  BuckledBar() {
    spec.gravity = Vec3::Zero();
    spec.clamped = nodes_at_min_x(mesh);
    const double x_max = mesh.rest.col(0).maxCoeff();
    for (int i = 0; i < mesh.num_nodes(); ++i)
      if (mesh.rest(i, 0) >= x_max - 1e-9) spec.clamped.push_back(i);
    anchors = rest_anchors(mesh, spec);
    for (size_t j = 0; j < spec.clamped.size(); ++j)
      if (mesh.rest(spec.clamped[j], 0) >= x_max - 1e-9) anchors[3 * j] -= 0.025;
  }
  /// The straight compressed state, by construction: Newton's method on the root of g (full steps
  /// x ← x − (∂g/∂x)⁻¹g, with a dense LU, halved while ‖g‖ grows) from the straight start. The saddle is a
  /// nondegenerate root, so this converges to it quadratically whatever the curvature. A minimizing Newton
  /// (solve_step's) reaches it only in exact arithmetic: on the saddle the asymmetric part of its round-off
  /// grows, and whether it converges before the bar buckles depends on the CPU (it did here with SSE2, AVX2 and
  /// AVX-512, not on another AVX-512 machine). `settled`: the bar at rest there (the history follows the
  /// iterate: ∇W = 0 itself); else the root of the step's g from rest.
  VecX straight_equilibrium(bool settled) const {
    const StepModel model(elastic_body(mesh, spec), BdfScheme::bdf1(), 1.0);
    const double tolerance = model.options().tolerance * model.force_scale();
    const VecX x0 = flatten(mesh.rest);
    VecX x = x0;
    StepData data(model);
    const auto residual_at = [&](const VecX& at) {
      const History hist = history_at_rest(settled ? at : x0, model.scheme());
      const std::vector<const VecX*> ptrs = {&hist[0], &hist[1]};
      factor_step_solution(model, ptrs, anchors, at, data);  // g and ∂g/∂x at `at`, whatever its curvature
      return data.residual_norm;
    };
    double residual = residual_at(x);
    for (int k = 0; k < 50 && residual > 1e-2 * tolerance; ++k) {
      const VecX step = MatX(data.dg_dx).partialPivLu().solve(-data.g);
      double alpha = 1;
      VecX trial = x + step;
      double trial_residual = residual_at(trial);
      while (!(trial_residual < residual) && alpha > 1e-3) {
        alpha *= 0.5;
        trial = x + alpha * step;
        trial_residual = residual_at(trial);
      }
      if (!(trial_residual < residual)) break;  // at round-off
      x = trial;
      residual = trial_residual;
    }
    EXPECT_LE(residual, tolerance) << "Newton on g did not reach the straight root";
    residual_at(x);  // leave data at x
    return x;
  }
};

TEST(Step, ConvergedAtAnUnstableEquilibriumIsNotDifferentiable) {
  // The bar at rest in its straight compressed state: the extrapolated start is already the solution, so
  // plain Newton converges there at once, on a saddle.
  const BuckledBar bar;
  const VecX& anchors = bar.anchors;
  NewtonOptions plain_newton;
  plain_newton.branch_selection_depth = 0;
  StepModel model(elastic_body(bar.mesh, bar.spec), BdfScheme::bdf1(), 1.0, plain_newton);
  const VecX straight = bar.straight_equilibrium(true);
  const History hist = history_at_rest(straight, model.scheme());
  const std::vector<const VecX*> ptrs = {&hist[0], &hist[1]};

  StepData plain(model);
  ASSERT_EQ(solve_step(model, ptrs, anchors, plain, false), StepStatus::converged);
  EXPECT_EQ(plain.iterations, 0);
  StepData kept(model);
  EXPECT_EQ(solve_step(model, ptrs, anchors, kept, true), StepStatus::unstable_solution);
  EXPECT_LE(kept.residual_norm, model.options().tolerance * model.force_scale());  // it did converge
  EXPECT_FALSE(kept.factor_exact_at_x);
  const Eigen::SelfAdjointEigenSolver<MatX> eigen{MatX(kept.dg_dx)};
  EXPECT_LT(eigen.eigenvalues()(0), 0.0);  // independently: ∂g/∂x is indefinite there

  // A rollout that keeps its factors (an optimizer's) fails at that step; a plain simulation does not.
  const std::vector<VecX> step_anchors(1, anchors);
  EXPECT_TRUE(rollout(model, hist, step_anchors).ok());
  RolloutOptions keep;
  keep.keep_step_data = true;
  const Trajectory t = rollout(model, hist, step_anchors, keep);
  EXPECT_EQ(t.failed_step, 0);
  EXPECT_NE(t.failure_message(1.0).find("unstable_solution"), std::string::npos) << t.failure_message(1.0);
  // Factored afterwards (a line search's accepted candidate), the plain rollout fails there the same way.
  Trajectory later = rollout(model, hist, step_anchors);
  EXPECT_FALSE(factor_trajectory(model, step_anchors, later));
  EXPECT_EQ(later.failed_step, 0);
  EXPECT_EQ(later.failure_message(1.0), t.failure_message(1.0));
  EXPECT_EQ(later.states.size(), t.states.size());
}

// With branch selection (the default) the same step from rest meets the saddle's negative curvature, takes
// the step as half steps, and ends where the bar has buckled sideways: a stable minimum (∂g/∂x positive
// definite), lower in U than the straight saddle, differentiable.
TEST(Step, BranchSelectionBucklesPastTheSaddle) {
  const BuckledBar bar;
  StepModel model(elastic_body(bar.mesh, bar.spec), BdfScheme::bdf1(), 1.0);
  const VecX x0 = flatten(bar.mesh.rest);
  const History hist = history_at_rest(x0, model.scheme());
  const std::vector<const VecX*> ptrs = {&hist[0], &hist[1]};
  const VecX straight = bar.straight_equilibrium(false);
  StepData buckled(model);
  ASSERT_EQ(solve_step(model, ptrs, bar.anchors, buckled, true), StepStatus::converged);
  EXPECT_TRUE(buckled.factor_exact_at_x);
  const Eigen::SelfAdjointEigenSolver<MatX> eigen{MatX(buckled.dg_dx)};
  EXPECT_GT(eigen.eigenvalues()(0), 0.0);
  // The middle cross-section's lateral (y, z) offset: none on the saddle (it only bulges, symmetrically),
  // centimetres once buckled.
  const auto mid_offset = [&](const VecX& x) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (int i = 0; i < bar.mesh.num_nodes(); ++i)
      if (std::abs(bar.mesh.rest(i, 0) - 0.2) < 0.02) sum += (x.segment<2>(3 * i + 1) - x0.segment<2>(3 * i + 1)), ++count;
    return (sum / count).norm();
  };
  const double straight_lateral = mid_offset(straight), buckled_lateral = mid_offset(buckled.x);
  EXPECT_LT(straight_lateral, 1e-5);  // the tets are not mirror symmetric: 3e-7 measured
  EXPECT_GT(buckled_lateral, 5e-3);
  const double w = model.scheme().inertia_weight(model.time_step());
  const auto U = [&](const VecX& x) {
    return 0.5 * w * (x - x0).cwiseAbs2().dot(model.mass_diagonal()) + model.system().energy(x, bar.anchors);
  };
  EXPECT_LT(U(buckled.x), U(straight));
  std::printf("buckled: lateral %.2f mm, smallest eigenvalue %.3g N/m, %d Newton iterations; U %.6e < %.6e\n",
              1e3 * buckled_lateral, eigen.eigenvalues()(0), buckled.iterations, U(buckled.x), U(straight));
}

// Chord Newton (NewtonOptions::chord_contraction) stops at the same tolerance, so each state differs from
// full Newton's by no more than the two solutions' distance to the exact one; the factor each step keeps is
// still a fresh one of the exact ∂g/∂x_{i+1} at the returned x (what the derivatives use).
TEST(Step, ChordNewtonReachesTheSameStatesAndKeepsTheExactFactor) {
  SmallBar s;
  NewtonOptions newton, chord;
  newton.chord_contraction = 0.0;
  chord.chord_contraction = 0.5;
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const StepModel newton_model(elastic_body(s.mesh, s.spec), scheme, 0.025, newton);
    const StepModel chord_model(elastic_body(s.mesh, s.spec), scheme, 0.025, chord);
    const VecX x0 = flatten(s.mesh.rest);
    std::vector<VecX> anchors;
    for (int i = 0; i < 12; ++i)  // the clamped end swings up and sideways: several iterations per step
      anchors.push_back(rest_anchors(s.mesh, s.spec) + VecX::Constant(3 * s.spec.clamped.size(), 0.004 * (i + 1)));
    RolloutOptions keep;
    keep.keep_step_data = true;
    const Trajectory a = rollout(newton_model, history_at_rest(x0, scheme), anchors, keep);
    const Trajectory b = rollout(chord_model, history_at_rest(x0, scheme), anchors, keep);
    ASSERT_TRUE(a.ok() && b.ok()) << scheme.name;
    int newton_factorizations = 0, chord_factorizations = 0;
    for (size_t i = 0; i < anchors.size(); ++i) {
      newton_factorizations += a.steps[i].factorizations;
      chord_factorizations += b.steps[i].factorizations;
      EXPECT_LE(b.steps[i].residual_norm, chord.tolerance * chord_model.force_scale()) << scheme.name << " step " << i;
      EXPECT_LT((a.states[i + 1] - b.states[i + 1]).lpNorm<Eigen::Infinity>(), 1e-9) << scheme.name << " step " << i;

      const StepData& d = b.data[i];
      ASSERT_TRUE(d.factor_exact_at_x) << scheme.name << " step " << i;
      SpMat J = chord_model.pattern().hessian_structure();
      AssemblyScratch scratch;
      const VecX* step_states[] = {&d.x};  // no strain-rate damping: the lags do not enter
      chord_model.step_jacobian(step_states, anchors[i], J, scratch);
      EXPECT_LT((MatX(J) - MatX(d.dg_dx)).norm(), 1e-12 * MatX(J).norm()) << scheme.name << " step " << i;
      const VecX rhs = VecX::Random(d.x.size());
      VecX y;
      d.factor->solve(rhs, y);
      EXPECT_LT((J * y - rhs).norm(), 1e-9 * rhs.norm()) << scheme.name << " step " << i;
    }
    EXPECT_LT(chord_factorizations, newton_factorizations) << scheme.name;
    std::printf("%s: factorizations %d (Newton) vs %d (chord)\n", scheme.name.c_str(), newton_factorizations,
                chord_factorizations);
  }
  NewtonOptions bad;
  bad.chord_contraction = 1.0;
  EXPECT_THROW(bad.validate(), InputError);
}

// A kept rollout in recycled step data (RolloutOptions::recycled, what Newton's line search passes) is the
// fresh one bit for bit, reuses the buffers it was given (the same factor objects), keeps the exact factor at
// each step's solution, and never takes data of another model.
TEST(Step, ARolloutInRecycledStepDataIsTheFreshOneAndReusesIt) {
  SmallBar s;
  for (const auto kind : {LinearSolverKind::eigen_ldlt, LinearSolverKind::cholmod_supernodal}) {
    NewtonOptions options;
    options.linear_solver = kind;
    const StepModel model(elastic_body(s.mesh, s.spec), BdfScheme::bdf2(), 0.025, options);
    const StepModel other(elastic_body(s.mesh, s.spec), BdfScheme::bdf2(), 0.025, options);
    const VecX x0 = flatten(s.mesh.rest);
    const History start = history_at_rest(x0, model.scheme());
    std::vector<VecX> anchors, other_anchors;
    for (int i = 0; i < 8; ++i) {
      anchors.push_back(rest_anchors(s.mesh, s.spec) + VecX::Constant(3 * s.spec.clamped.size(), 0.004 * (i + 1)));
      other_anchors.push_back(rest_anchors(s.mesh, s.spec) - VecX::Constant(3 * s.spec.clamped.size(), 0.003 * (i + 1)));
    }
    RolloutOptions keep;
    keep.keep_step_data = true;
    const Trajectory fresh = rollout(model, start, anchors, keep);
    ASSERT_TRUE(fresh.ok());

    std::vector<StepData> pool;
    Trajectory earlier = rollout(model, start, other_anchors, keep);  // other states: every buffer is overwritten
    ASSERT_TRUE(earlier.ok());
    std::vector<const SpdFactorization*> factors;
    for (const StepData& d : earlier.data) factors.push_back(d.factor.get());
    recycle_step_data(earlier, pool);
    EXPECT_TRUE(earlier.data.empty());
    EXPECT_EQ(earlier.states.size(), anchors.size() + 1);  // the states stay
    ASSERT_EQ(pool.size(), anchors.size());

    RolloutOptions recycled = keep;
    recycled.recycled = &pool;
    const Trajectory again = rollout(model, start, anchors, recycled);
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(pool.empty());
    for (size_t i = 0; i < anchors.size(); ++i) {
      EXPECT_EQ(again.states[i + 1], fresh.states[i + 1]) << model.linear_solver_name() << " step " << i;
      EXPECT_EQ(again.steps[i].iterations, fresh.steps[i].iterations);
      const StepData& d = again.data[i];
      EXPECT_EQ(d.factor.get(), factors[anchors.size() - 1 - i]);  // taken from the back
      ASSERT_TRUE(d.factor_exact_at_x);
      EXPECT_EQ(MatX(d.dg_dx), MatX(fresh.data[i].dg_dx));
      const VecX rhs = VecX::LinSpaced(d.x.size(), -1.0, 2.0);
      VecX y, y_fresh;
      d.factor->solve(rhs, y);
      fresh.data[i].factor->solve(rhs, y_fresh);
      EXPECT_EQ(y, y_fresh) << model.linear_solver_name() << " step " << i;
    }

    // A plain rollout solves in one scratch from the pool and gives it back: the same states.
    Trajectory filled = rollout(model, start, other_anchors, keep);
    recycle_step_data(filled, pool);
    const SpdFactorization* back = pool.back().factor.get();
    RolloutOptions plain_pooled;
    plain_pooled.recycled = &pool;
    const Trajectory plain = rollout(model, start, anchors, plain_pooled);
    ASSERT_EQ(pool.size(), anchors.size());
    EXPECT_EQ(pool.back().factor.get(), back);
    EXPECT_TRUE(plain.data.empty());
    for (size_t i = 0; i < anchors.size(); ++i) EXPECT_EQ(plain.states[i + 1], fresh.states[i + 1]);
    pool.clear();

    Trajectory spent = rollout(model, start, anchors, keep);
    recycle_step_data(spent, pool);
    RolloutOptions elsewhere = keep;
    elsewhere.recycled = &pool;
    const Trajectory t = rollout(other, start, anchors, elsewhere);  // another model: fresh data, pool untouched
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(pool.size(), anchors.size());
    for (size_t i = 0; i < anchors.size(); ++i) EXPECT_EQ(t.data[i].model, &other);
  }
}

// A plain rollout given its step data afterwards (factor_trajectory: what a line search does for the one
// candidate it accepts) is the kept rollout bit for bit — states, residuals, matrices, factors, counters —
// with Kelvin–Voigt and strain-rate damping (whose lags the step's matrix reads) and both backends.
TEST(Step, APlainRolloutFactoredAfterwardsIsTheKeptOne) {
  SmallBar s;
  for (const auto kind : {LinearSolverKind::eigen_ldlt, LinearSolverKind::cholmod_supernodal}) {
    NewtonOptions options;
    options.linear_solver = kind;
    MechanicalSystem system = elastic_body(s.mesh, s.spec);
    system.viscosity = std::make_shared<const ViscousDamping>(s.mesh, 2.0);
    system.strain_rate_damping = std::make_shared<const StrainRateDamping>(s.mesh, 50.0);
    const StepModel model(std::move(system), BdfScheme::bdf2(), 0.025, options);
    const History start = history_at_rest(flatten(s.mesh.rest), model.scheme());
    std::vector<VecX> anchors;
    for (int i = 0; i < 8; ++i)
      anchors.push_back(rest_anchors(s.mesh, s.spec) + VecX::Constant(3 * s.spec.clamped.size(), 0.004 * (i + 1)));
    RolloutOptions keep;
    keep.keep_step_data = true;
    const Trajectory kept = rollout(model, start, anchors, keep);
    ASSERT_TRUE(kept.ok());

    Trajectory plain = rollout(model, start, anchors);
    EXPECT_TRUE(plain.data.empty());
    std::vector<StepData> pool;
    Trajectory other = rollout(model, start, std::vector<VecX>(anchors.rbegin(), anchors.rend()), keep);
    recycle_step_data(other, pool);  // buffers full of another trajectory's values
    ASSERT_TRUE(factor_trajectory(model, anchors, plain, &pool));
    EXPECT_TRUE(pool.empty());
    ASSERT_EQ(plain.data.size(), kept.data.size());
    for (size_t i = 0; i < anchors.size(); ++i) {
      const StepData& d = plain.data[i];
      const StepData& k = kept.data[i];
      EXPECT_EQ(plain.states[i + 1], kept.states[i + 1]) << model.linear_solver_name() << " step " << i;
      EXPECT_EQ(d.x, k.x);
      EXPECT_EQ(d.g, k.g);
      EXPECT_EQ(d.residual_norm, k.residual_norm);
      EXPECT_TRUE(d.factor_exact_at_x);
      EXPECT_EQ(MatX(d.dg_dx), MatX(k.dg_dx));
      EXPECT_EQ(plain.steps[i].factorizations, kept.steps[i].factorizations);
      EXPECT_EQ(d.factorizations, k.factorizations);
      EXPECT_EQ(d.iterations, k.iterations);
      const VecX rhs = VecX::LinSpaced(d.x.size(), -1.0, 2.0);
      VecX y, y_kept;
      d.factor->solve(rhs, y);
      k.factor->solve(rhs, y_kept);
      EXPECT_EQ(y, y_kept) << model.linear_solver_name() << " step " << i;
    }
    EXPECT_THROW(factor_trajectory(model, anchors, plain), InputError) << "it has its step data already";
  }
}

}  // namespace
}  // namespace fling::testing
