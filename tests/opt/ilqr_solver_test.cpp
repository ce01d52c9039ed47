// SPDX-License-Identifier: MIT
// iLQR for implicit, higher-order dynamics (Section IV): the linear-quadratic case in one iteration, and
// agreement with Newton's method on the pendulum and on a short gripped-bar problem.
#include "fling/opt/ddp_solver.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "fling/opt/newton_solver.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/linearization.hpp"
#include "fling/opt/stage_layout.hpp"
#include "fling/opt/stage_transition.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/pendulum_problem.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"
#include "support/test_objective_terms.hpp"

namespace fling::testing {
namespace {

MatX hold(const Problem& p) { return hold_controls(p); }

/// A point mass on a spring (Eq. 3) to a gantry robot's tool: linear dynamics in x and u.
Problem linear_quadratic_problem(const BdfScheme& scheme) {
  auto robot = std::make_shared<RobotModel>(load_urdf(std::string(FLING_SOURCE_DIR) + "/tests/robot/data/cartesian3.urdf"));
  set_controlled_joints(*robot, {"x", "y", "z"});
  auto points = std::make_shared<const RobotPoints>(robot, std::vector<RobotPoint>{{link_id(*robot, "tool"), Vec3::Zero()}});
  MechanicalSystem s;
  s.node_mass = VecX::Constant(1, 0.2);
  s.num_anchors = 1;
  s.terms.push_back(std::make_shared<GravityEnergy>(s.node_mass, Vec3(0, 0, -9.81)));
  s.terms.push_back(std::make_shared<CouplingEnergy>(std::vector<Coupling>{{0, 0, 20.0}}));
  Problem p;
  p.model = std::make_shared<const StepModel>(s, scheme, 0.05);
  p.points = points;
  p.initial_controls = VecX::Zero(3);
  // Start in equilibrium below the tool: the spring carries the weight.
  const VecX x0 = Vec3(0, 0, 0.5 - 0.2 * 9.81 / 40.0);
  p.initial_history = history_at_rest(x0, scheme);
  p.num_steps = 12;
  p.terms.push_back(test_node_term(0, 12, Vec3(0.3, -0.2, 0.4), 100, 0.0));
  p.terms.push_back(test_node_term(0, 6, Vec3(0.1, 0.1, 0.45), 10, 0.0));
  for (int k = 0; k < p.num_steps; ++k) p.terms.push_back(test_control_term(k, 0, 0.05, 0.0));
  return p;
}

TEST(StageLayout, IsDerivedFromTheSchemeAndTheStencils) {
  const Problem p1 = linear_quadratic_problem(BdfScheme::bdf1());
  const StageLayout l1 = make_stage_layout(p1);
  const int n = p1.num_steps;
  for (int i = 0; i <= n; ++i) {
    // BDF1's step reads x_i, x_{i−1}; the last stage only has the target's x_n.
    EXPECT_EQ(l1.state_blocks[i], i < n ? 2 : 1) << i;
    // The control term at stage k+1 reads u_k and u_{k−1} (u_{−1} is fixed, not a variable).
    EXPECT_EQ(l1.control_blocks[i], std::min(i, 2)) << i;
  }
  const Problem p2 = linear_quadratic_problem(BdfScheme::bdf2());
  const StageLayout l2 = make_stage_layout(p2);
  EXPECT_EQ(l2.state_blocks[0], 3);  // BDF2's step reads x_i, x_{i−1}, x_{i−2}
  EXPECT_EQ(l2.state_blocks[n], 1);
  // A term at the last stage that reads further back widens only the last stages' z.
  Problem p3 = linear_quadratic_problem(BdfScheme::bdf1());
  p3.terms.push_back(test_node_term(0, n, Vec3(0.3, -0.2, 0.4), 1, 0.0));
  p3.terms.push_back(std::make_shared<NodeVelocityTerm>(
      NodeVelocityTerm::towards({0}, n, Vec3(0.1, 0, 0), 1.0, {0.25, 0, 0, 0, -0.25})));  // reads x_n … x_{n−4}
  const StageLayout l3 = make_stage_layout(p3);
  for (int i = 0; i <= n; ++i) EXPECT_EQ(l3.state_blocks[i], std::max(2, 5 - (n - i))) << i;
  // and the sweep across the changing shapes is still exact: the linear-quadratic case in one step.
  IlqrOptions options;
  options.lambda = 0.0;
  options.adaptive = false;
  options.max_iterations = 1;
  const SolveResult r = solve_ilqr(p3, hold(p3), options);
  ASSERT_EQ(r.log.size(), 2u);
  EXPECT_LT(r.log[1].gradient_norm, 1e-8 * r.log[0].gradient_norm);
  EXPECT_EQ(r.feedback_gains.back().cols(), l3.size(n - 1));
}

TEST(Ilqr, SolvesTheLinearQuadraticCaseInOneIteration) {
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const Problem p = linear_quadratic_problem(scheme);
    IlqrOptions options;
    options.lambda = 0.0;
    options.adaptive = false;
    options.max_iterations = 1;
    const SolveResult r = solve_ilqr(p, hold(p), options);
    ASSERT_EQ(r.log.size(), 2u) << scheme.name;
    EXPECT_EQ(r.log[1].alpha, 1.0) << scheme.name << ": the full step";
    EXPECT_LT(r.log[1].gradient_norm, 1e-8 * r.log[0].gradient_norm) << scheme.name << ": at the optimum";
    EXPECT_EQ(r.feedback_gains.size(), static_cast<size_t>(p.num_steps));
  }
}

TEST(Ilqr, SolvesTheLinearQuadraticCaseOnKnotsInOneIteration) {
  // Knots every 2.5 steps (opt/spline/knot_sweep.hpp): the per-step control terms and the dynamics read the
  // spline's samples, still linear in the knots, so one full step from any start is the optimum.
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    Problem p = linear_quadratic_problem(scheme);
    p.spline = std::make_shared<const ControlSpline>(2.5 * p.time_step(), p.num_steps * p.time_step(), p.initial_controls);
    p.spline_terms = {std::make_shared<SplineRegularizerTerm>(*p.spline, 2, 1e-5)};
    for (const bool second_order : {false, true}) {
      IlqrOptions options;
      options.second_order = second_order;
      options.lambda = 0.0;
      options.adaptive = false;
      options.max_iterations = 1;
      const SolveResult r = solve_ilqr(p, p.spline->held_knots(), options);
      ASSERT_EQ(r.log.size(), 2u) << scheme.name;
      EXPECT_EQ(r.log[1].alpha, 1.0) << scheme.name << ": the full step";
      EXPECT_LT(r.log[1].gradient_norm, 1e-8 * r.log[0].gradient_norm) << scheme.name << ": at the optimum";
    }
  }
}

Problem bar_problem() {
  const CarriedSystem c = yumi_gripped_bar();
  Problem p = carried_problem(c, BdfScheme::bdf2(), 0.02, 6);
  const int last = c.system.num_nodes() - 1;
  p.terms.push_back(test_node_term(last, 6, c.x0.segment<3>(3 * last) + Vec3(0.02, 0.01, 0.01), 100, 0.0));
  for (int k = 0; k < p.num_steps; ++k) p.terms.push_back(test_control_term(k, last, 1e-1, 0.0));
  return p;
}

/// A pendulum: 10 steps, a target 1.2 cm off the held-still end point, smoothing 0.1, the C³ cable (δ = 1 mm;
/// the C¹ one's Hessian jumps where the cable slackens, and line searches then end at kinks). It has more than
/// one local minimum: from holding still, Newton ends at O = 5.974e-5, iLQR and DDP at 5.158e-5 (measured).
Problem smooth_pendulum_problem() { return testing::pendulum_problem(10, Vec3(0.01, -0.006, 0.004), 0.1, nullptr, 1e-3); }

NewtonSolverOptions tight_newton() {
  NewtonSolverOptions newton;
  newton.hessian = NewtonHessian::hybrid;
  newton.gradient_tolerance = 1e-10;
  newton.relative_decrease = 1e-15;
  return newton;
}

IlqrOptions tight_ilqr(bool second_order) {
  IlqrOptions o;
  o.second_order = second_order;
  o.gradient_tolerance = 1e-10;
  o.relative_decrease = 1e-15;
  o.max_iterations = 100;
  return o;
}

/// On a problem with one minimum, Newton (hybrid), iLQR and DDP from the same initial guess reach it: each
/// converged, with a monotone objective, objectives within 1e-6 relative (measured: 1e-12 on the bar) and
/// controls within 1e-6 rad (measured: 2e-8).
void expect_same_optimum(const Problem& p, const std::string& name) {
  const SolveResult a = solve_newton(p, hold(p), tight_newton());
  ASSERT_TRUE(is_converged(a.status)) << name << " newton: " << to_string(a.status);
  for (const bool second_order : {false, true}) {
    const char* solver = second_order ? "ddp" : "ilqr";
    const SolveResult b = solve_ilqr(p, hold(p), tight_ilqr(second_order));
    std::printf("[%s vs newton] %s: objective %.12e (Newton, %d its) vs %.12e (%d its, %s); max |dU| %.2e rad\n", solver,
                name.c_str(), a.objective, a.iterations(), b.objective, b.iterations(),
                std::string(to_string(b.status)).c_str(), (a.controls - b.controls).cwiseAbs().maxCoeff());
    for (size_t k = 1; k < b.log.size(); ++k) EXPECT_LE(b.log[k].objective, b.log[k - 1].objective) << name << " " << solver;
    EXPECT_TRUE(is_converged(b.status)) << name << " " << solver << ": " << to_string(b.status);
    EXPECT_NEAR(b.objective, a.objective, 1e-6 * a.objective) << name << " " << solver;
    EXPECT_LT((a.controls - b.controls).cwiseAbs().maxCoeff(), 1e-6) << name << " " << solver;
  }
}

/// Where minima are several, iLQR and DDP still agree with each other, and their end point is a minimum:
/// Newton started there does not move (objective within 1e-9 relative, controls within 1e-6 rad) — a
/// converged status that is not a kink or a stall.
void expect_minimum_confirmed_by_newton(const Problem& p, const std::string& name) {
  const SolveResult a = solve_ilqr(p, hold(p), tight_ilqr(false));
  const SolveResult b = solve_ilqr(p, hold(p), tight_ilqr(true));
  ASSERT_TRUE(is_converged(a.status) && is_converged(b.status)) << to_string(a.status) << ", " << to_string(b.status);
  EXPECT_NEAR(b.objective, a.objective, 1e-6 * a.objective) << name;
  EXPECT_LT((a.controls - b.controls).cwiseAbs().maxCoeff(), 1e-6) << name;
  const SolveResult c = solve_newton(p, b.controls, tight_newton());
  std::printf("[%s] iLQR %.12e (%d its), DDP %.12e (%d its), Newton from DDP's end %.12e (%d its, %s)\n", name.c_str(),
              a.objective, a.iterations(), b.objective, b.iterations(), c.objective, c.iterations(),
              std::string(to_string(c.status)).c_str());
  EXPECT_TRUE(is_converged(c.status)) << name << ": " << to_string(c.status);
  EXPECT_NEAR(c.objective, b.objective, 1e-9 * b.objective) << name;
  EXPECT_LT((c.controls - b.controls).cwiseAbs().maxCoeff(), 1e-6) << name;
}

TEST(IlqrAndDdp, StopAtTheNextIterationWhenInterrupted) {
  for (const bool second_order : {false, true}) {
    IlqrOptions options;
    options.second_order = second_order;
    const Problem p = smooth_pendulum_problem();
    const SolveResult r = solve_ilqr(p, hold(p), options, [](const IterationLog& l) {
      if (l.iteration == 1) request_stop();  // as Ctrl-C in `fling solve` does
    });
    clear_stop_request();
    EXPECT_EQ(r.status, SolveStatus::interrupted);
    EXPECT_EQ(r.iterations(), 1);
    EXPECT_LT(r.objective, r.log.front().objective);
  }
}

// DDP's tensor terms make its end quadratic where iLQR's Gauss–Newton curvature converges linearly: on the
// pendulum (its cable force turns with the bob, so the dynamics' second derivatives matter) DDP needs fewer
// iterations, and its last steps use the tensor terms; iLQR never does.
TEST(Ddp, EndsWithItsTensorTermsInFewerIterationsThanIlqr) {
  const Problem p = smooth_pendulum_problem();
  const SolveResult a = solve_ilqr(p, hold(p), tight_ilqr(false));
  const SolveResult b = solve_ilqr(p, hold(p), tight_ilqr(true));
  ASSERT_TRUE(is_converged(a.status) && is_converged(b.status)) << to_string(a.status) << ", " << to_string(b.status);
  std::printf("[pendulum] iLQR %d iterations, DDP %d\n", a.iterations(), b.iterations());
  EXPECT_LT(b.iterations(), a.iterations());
  EXPECT_TRUE(b.log.back().exact_hessian) << "DDP's last step";
  for (const IterationLog& l : a.log) EXPECT_FALSE(l.exact_hessian) << "iLQR, iteration " << l.iteration;
}

// Every accepted forward pass is the rollout of its controls: DDP's end trajectory is what simulate() gives
// for its controls, bit for bit (a warm start from the nominal state once made them differ by 3.8 cm on the
// two-arm toss), on the gripped bar, whose steps take several Newton iterations each.
TEST(IlqrAndDdp, EndTrajectoryIsTheRolloutOfItsControls) {
  const Problem p = bar_problem();
  for (const bool second_order : {false, true}) {
    IlqrOptions options = tight_ilqr(second_order);
    options.max_iterations = 5;
    const SolveResult r = solve_ilqr(p, hold(p), options);
    ASSERT_GE(r.iterations(), 1);
    const Trajectory replay = simulate(p, r.controls, false);
    ASSERT_EQ(replay.states.size(), r.trajectory.states.size());
    double difference = 0;
    for (size_t k = 0; k < replay.states.size(); ++k)
      difference = std::max(difference, (replay.states[k] - r.trajectory.states[k]).cwiseAbs().maxCoeff());
    EXPECT_EQ(difference, 0.0) << (second_order ? "ddp" : "ilqr");
    EXPECT_EQ(objective_value(p, trajectory_ref(p, replay, r.controls)), r.objective);
  }
}

TEST(IlqrAndDdp, ReachNewtonsOptimumOnAGrippedBar) { expect_same_optimum(bar_problem(), "gripped_bar"); }
TEST(IlqrAndDdp, EndAtAMinimumOnThePendulum) { expect_minimum_confirmed_by_newton(smooth_pendulum_problem(), "pendulum"); }

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

// f_z and f_u of Eq. 30 (the x_{i+1} rows of F_z, F_u) against central differences of the step solve:
// perturb x_i … x_{i+1−k} and u_i, solve the step again, compare x_{i+1}.
TEST(StageTransition, MatchesFiniteDifferencesOfTheStepSolve) {
  const CarriedSystem c = yumi_gripped_bar();
  // viscous damping: lag blocks (c_l/h²)M + (b_l/h)D; strain-rate (eta < 0 here): blocks of the step's states
  for (const double eta : {0.0, 30.0, -300.0})
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    Problem p = carried_problem(c, scheme, 0.01, 4);
    if (eta > 0) p = with_viscosity(p, c.mesh, eta);
    if (eta < 0) p = with_strain_rate_viscosity(p, c.mesh, -eta);
    p.terms.push_back(test_node_term(0, 4, c.x0.head<3>(), 1, 0));
    MatX U(4, p.num_controls());
    for (int k = 0; k < 4; ++k) U.row(k) = (c.u0 + uniform_vector(p.num_controls(), -0.03, 0.03) * (k + 1)).transpose();
    Trajectory traj = simulate(p, U, true);
    ASSERT_TRUE(traj.ok());
    const StageLayout L = make_stage_layout(p);
    const TrajectoryLinearization lin = linearize(p, traj, U);
    const int i = 3, nx = L.num_dofs, hist = scheme.history_size();
    MatX Fz, Fu;
    stage_transition(p, L, traj, lin, i, Fz, Fu);
    // w = (x_i, …, x_{i+1−k}, u_i) → x_{i+1}
    auto step = [&](const VecX& w) -> VecX {
      std::vector<VecX> hs(hist);
      std::vector<const VecX*> ptr(hist);
      for (int l = 0; l < hist; ++l) hs[l] = w.segment(l * nx, nx), ptr[l] = &hs[l];
      RobotPointsData pd(*p.points);
      robot_points_forward(*p.points, w.tail(p.num_controls()), pd);
      StepData data(*p.model);
      EXPECT_EQ(solve_step(*p.model, ptr, pd.a, data, false, &traj.states[i + 1]), StepStatus::converged);
      return data.x;
    };
    VecX w(hist * nx + p.num_controls());
    for (int l = 0; l < hist; ++l) w.segment(l * nx, nx) = traj.state(i - l);
    w.tail(p.num_controls()) = U.row(i).transpose();
    MatX analytic(nx, w.size());
    analytic << Fz.block(0, 0, nx, hist * nx), Fu.topRows(nx);
    const FdReport r = check_jacobian(step, w, analytic, {.step = 1e-6});
    EXPECT_TRUE(r.passes(1e-6)) << scheme.name << ": " << r.summary();
  }
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

// DDP's tensor term vᵀ ∂²x_{i+1}/∂w² (w = (z_i, u_i)) against second differences of vᵀ x_{i+1}(w) along
// random directions, x_{i+1}(w) being the step solve.
TEST(StageTransition, CurvatureMatchesSecondDifferencesOfTheStepSolve) {
  for (const CarriedSystem& c : {yumi_gripped_bar(), yumi_tcp_pendulum()})
    for (const double eta : {0.0, 30.0, -300.0})  // eta < 0: strain-rate damping −eta
    for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
      if (eta != 0 && c.mesh.num_tets() == 0) continue;
      Problem p = carried_problem(c, scheme, 0.01, 3);
      if (eta > 0) p = with_viscosity(p, c.mesh, eta);
      if (eta < 0) p = with_strain_rate_viscosity(p, c.mesh, -eta);
      p.terms.push_back(test_node_term(0, 3, c.x0.head<3>(), 1, 0));
      MatX U(3, p.num_controls());
      for (int k = 0; k < 3; ++k) U.row(k) = (c.u0 + uniform_vector(p.num_controls(), -0.05, 0.05) * (k + 1)).transpose();
      Trajectory traj = simulate(p, U, true);
      ASSERT_TRUE(traj.ok());
      const StageLayout L = make_stage_layout(p);
      const TrajectoryLinearization lin = linearize(p, traj, U);
      const int i = 2, nx = L.num_dofs, hist = scheme.history_size(), nz = L.size(i), nc = p.num_controls();
      StageTransition f;
      stage_transition_blocks(p, traj, lin, i, f);
      const VecX v = uniform_vector(nx, -1, 1);
      const MatX C = implicit_transition_curvature(p, L, traj, U, i, f, v);
      // φ(w) = vᵀ x_{i+1}(z, u): only the state blocks the step reads and u matter.
      auto phi = [&](const VecX& w) {
        std::vector<VecX> hs(hist);
        std::vector<const VecX*> ptr(hist);
        for (int l = 0; l < hist; ++l) hs[l] = w.segment(L.at(i).state_offset(l), nx), ptr[l] = &hs[l];
        RobotPointsData pd(*p.points);
        robot_points_forward(*p.points, w.tail(nc), pd);
        NewtonOptions tight;
        StepData data(*p.model);
        solve_step(*p.model, ptr, pd.a, data, false, &traj.states[i + 1]);
        return v.dot(data.x);
      };
      VecX w = VecX::Zero(nz + nc);
      for (int l = 0; l < hist; ++l) w.segment(L.at(i).state_offset(l), nx) = traj.state(i - l);
      w.tail(nc) = U.row(i).transpose();
      for (int trial = 0; trial < 3; ++trial) {
        VecX d = VecX::Zero(nz + nc);
        for (int l = 0; l < hist; ++l) d.segment(L.at(i).state_offset(l), nx) = uniform_vector(nx, -1e-2, 1e-2);
        d.tail(nc) = uniform_vector(nc, -1, 1);
        const double t = 1e-3;
        const double second = (phi(w + t * d) - 2 * phi(w) + phi(w - t * d)) / (t * t);
        const double analytic = d.dot(C * d);
        EXPECT_NEAR(analytic, second, 1e-3 * std::abs(analytic) + 1e-7) << c.name << " " << scheme.name;
      }
    }
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

/// Three steps of the carried bar (viscous when eta > 0) with a node target and control terms that read two
/// control lags: every block of a stage's transition is non-zero.
Problem riccati_test_problem(const CarriedSystem& c, const BdfScheme& scheme, double eta) {
  Problem p = carried_problem(c, scheme, 0.01, 3);
  if (eta > 0) p = with_viscosity(p, c.mesh, eta);
  if (eta < 0) p = with_strain_rate_viscosity(p, c.mesh, -eta);  // strain-rate damping −eta
  p.terms.push_back(test_node_term(0, 3, c.x0.head<3>(), 1, 0));
  for (int k = 0; k < 3; ++k) p.terms.push_back(test_control_term(k, 0, 1.0, 0.0));  // two control lags
  return p;
}

TEST(StageTransition, StructuredRiccatiProductsEqualDenseOnes) {
  const CarriedSystem c = yumi_gripped_bar();
  for (const double eta : {0.0, 30.0, -300.0})
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const Problem p = riccati_test_problem(c, scheme, eta);
    MatX U(3, p.num_controls());
    for (int k = 0; k < 3; ++k) U.row(k) = c.u0.transpose();
    Trajectory traj = simulate(p, U, true);
    const StageLayout L = make_stage_layout(p);
    const TrajectoryLinearization lin = linearize(p, traj, U);
    MatX Fz, Fu;
    stage_transition(p, L, traj, lin, 1, Fz, Fu);
    MatX V = MatX::Random(L.size(2), L.size(2));
    V = (V + V.transpose()).eval();
    StageTransition f;
    stage_transition_blocks(p, traj, lin, 1, f);
    RiccatiProducts r;
    riccati_products(p, L, 1, f, V, r);
    const VecX v = VecX::Random(L.size(2));
    VecX Fz_t_v, Fu_t_v;
    transition_transpose_times(p, L, 1, f, v, Fz_t_v, Fu_t_v);
    EXPECT_LT((Fz_t_v - Fz.transpose() * v).norm(), 1e-12 * Fz_t_v.norm()) << scheme.name;
    EXPECT_LT((Fu_t_v - Fu.transpose() * v).norm(), 1e-12 * Fu_t_v.norm()) << scheme.name;
    const MatX VFz = V * Fz, VFu = V * Fu;
    EXPECT_LT((r.VFu - VFu).norm(), 1e-10 * VFu.norm()) << scheme.name;
    mirror_lower(r.FzVFz);  // riccati_products fills the blocks on and below the diagonal
    EXPECT_LT((r.FzVFz - Fz.transpose() * VFz).norm(), 1e-10 * r.FzVFz.norm()) << scheme.name;
    EXPECT_LT((r.FuVFz - Fu.transpose() * VFz).norm(), 1e-10 * r.FuVFz.norm()) << scheme.name;
    EXPECT_LT((r.FuVFu - Fu.transpose() * VFu).norm(), 1e-10 * r.FuVFu.norm()) << scheme.name;
  }
}

}  // namespace
}  // namespace fling::testing

namespace fling::testing {
namespace {

// The sweep's fused curvature (V_xx + T through riccati_products, then add_control_curvature) gives the same
// Q blocks as the products plus add_implicit_transition_curvature, which is checked against second
// differences of the step solve above.
TEST(StageTransition, CurvatureThroughTheProductsEqualsItsOwnTerm) {
  const CarriedSystem c = yumi_gripped_bar();
  for (const double eta : {0.0, 30.0, -300.0})
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    const Problem p = riccati_test_problem(c, scheme, eta);
    MatX U(3, p.num_controls());
    for (int k = 0; k < 3; ++k) U.row(k) = (c.u0 + uniform_vector(p.num_controls(), -0.05, 0.05) * (k + 1)).transpose();
    Trajectory traj = simulate(p, U, true);
    ASSERT_TRUE(traj.ok());
    const StageLayout L = make_stage_layout(p);
    const TrajectoryLinearization lin = linearize(p, traj, U);
    const int i = 1, nx = L.num_dofs, nz = L.size(i), nc = p.num_controls();
    StageTransition f;
    stage_transition_blocks(p, traj, lin, i, f);
    MatX V = MatX::Random(L.size(i + 1), L.size(i + 1));
    V = (V + V.transpose()).eval();
    const VecX v = uniform_vector(nx, -1, 1);
    // Separately: the products, then the whole curvature.
    RiccatiProducts separate;
    riccati_products(p, L, i, f, V, separate);
    mirror_lower(separate.FzVFz);
    MatX uz = separate.FuVFz, uu = separate.FuVFu, zz = separate.FzVFz;
    CurvatureWorkspace w1;
    add_implicit_transition_curvature(p, L, traj, U, i, f, v, zz, uz, uu, w1);
    // Fused.
    CurvatureWorkspace w2;
    transition_curvature_pieces(p, traj, U, i, v, w2);
    RiccatiProducts fused;
    riccati_products(p, L, i, f, V, fused, &w2.T);
    add_control_curvature(p, L, i, f, w2, fused.FzVFz, fused.FuVFz, fused.FuVFu);  // on and below the diagonal
    mirror_lower(fused.FzVFz);
    ASSERT_EQ(fused.FzVFz.rows(), nz);
    ASSERT_EQ(fused.FuVFz.cols(), nz);
    ASSERT_EQ(fused.FuVFu.rows(), nc);
    EXPECT_LT((fused.FzVFz - zz).norm(), 1e-10 * zz.norm()) << scheme.name << " η " << eta;
    EXPECT_LT((fused.FuVFz - uz).norm(), 1e-10 * uz.norm()) << scheme.name << " η " << eta;
    EXPECT_LT((fused.FuVFu - uu).norm(), 1e-10 * uu.norm()) << scheme.name << " η " << eta;
    // And the curvature is there: it moves Q by more than the tolerance.
    EXPECT_GT((fused.FuVFu - separate.FuVFu).norm(), 1e-6 * uu.norm()) << scheme.name;
  }
}

}  // namespace
}  // namespace fling::testing
