// SPDX-License-Identifier: MIT
// Direct value checks of the objective terms and of Objective's named sum.
#include <gtest/gtest.h>

#include <limits>

#include "fling/core/smooth_penalty.hpp"
#include "fling/opt/objective.hpp"
#include "fling/opt/terms/joint_acceleration_term.hpp"
#include "fling/opt/terms/joint_limit_term.hpp"
#include "fling/opt/terms/joint_velocity_term.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "fling/sim/bdf.hpp"
#include "support/objective_cases.hpp"

namespace fling::testing {
namespace {

MatX3 points_of(const TrajectoryStore& t, int k, const std::vector<int>& nodes) {
  MatX3 p(nodes.size(), 3);
  for (size_t j = 0; j < nodes.size(); ++j) p.row(j) = t.states[k].segment<3>(3 * nodes[j]).transpose();
  return p;
}

TEST(ObjectiveTerms, ReachedTargetsCostNothing) {
  const TrajectoryStore t = random_trajectory(4, 5, 3, 1);
  const std::vector<int> nodes{1, 3, 4};
  const MatX3 p = points_of(t, 4, nodes);
  EXPECT_EQ(NodeTargetTerm::per_node(nodes, 4, p, 10.0).value(t.ref()), 0.0);
  const Vec3 mean = p.colwise().mean().transpose();
  EXPECT_NEAR(NodeTargetTerm::mean(nodes, 4, mean, 10.0).value(t.ref()), 0.0, 1e-28);
  // Moving the target by d costs w/2 ‖d‖² for the mean, and m times that per node.
  const Vec3 d(0.1, -0.2, 0.05);
  EXPECT_NEAR(NodeTargetTerm::mean(nodes, 4, mean + d, 10.0).value(t.ref()), 5.0 * d.squaredNorm(), 1e-12);
  MatX3 shifted = p;
  shifted.rowwise() += d.transpose();
  EXPECT_NEAR(NodeTargetTerm::per_node(nodes, 4, shifted, 10.0).value(t.ref()), 15.0 * d.squaredNorm(), 1e-12);
}

TEST(ObjectiveTerms, TargetAtTheFixedInitialStateHasAnEmptyStencil) {
  const TrajectoryStore t = random_trajectory(3, 2, 3, 2);
  const NodeTargetTerm term = NodeTargetTerm::mean({0}, 0, Vec3::Zero(), 1.0);
  EXPECT_TRUE(term.stencil().states.empty() && term.stencil().controls.empty());
  VecX g;
  term.gradient(t.ref(), g);
  EXPECT_EQ(g.size(), 0);
  EXPECT_NEAR(term.value(t.ref()), 0.5 * t.states[0].head<3>().squaredNorm(), 1e-14);
}

TEST(ObjectiveTerms, MaximizedVelocityIsNegativeWhenMovingAlongTheDirection) {
  TrajectoryStore t = random_trajectory(3, 2, 3, 3);
  t.states[2] = t.states[1];
  t.states[2].segment<3>(3) += Vec3(0, 0, -0.01);  // node 1 moves down by 1 cm in h
  const NodeVelocityTerm down = NodeVelocityTerm::maximize({1}, 2, Vec3(0, 0, -5), 2.0);  // direction normalized
  EXPECT_NEAR(down.velocity(t.ref()).z(), -0.01 / t.time_step, 1e-12);
  EXPECT_NEAR(down.value(t.ref()), -2.0 * 0.01 / t.time_step, 1e-12);
  EXPECT_GT(NodeVelocityTerm::maximize({1}, 2, Vec3(0, 0, 1), 2.0).value(t.ref()), 0.0);
  // The gradient points against the direction on x_k: descending it speeds the node up along d.
  VecX g;
  down.gradient(t.ref(), g);
  EXPECT_GT(g[6 + 3 + 2], 0.0);  // ∂/∂z of node 1 in x_2 (second stencil block)
  EXPECT_NEAR(NodeVelocityTerm::towards({1}, 2, Vec3(0, 0, -0.01 / t.time_step), 1.0).value(t.ref()), 0.0, 1e-24);
}

TEST(ObjectiveTerms, SchemeVelocityIsExactOnAQuadraticMotionWhereTheBackwardDifferenceIsFirstOrder) {
  // x(t) = x_0 + v0 t + a t²/2 sampled at t_k = k h: BDF2's velocity (3x_k − 4x_{k−1} + x_{k−2})/(2h) is v(t_k)
  // exactly, the backward difference is v(t_k) − a h/2 (the accuracy loop's velocity metric, #19).
  TrajectoryStore t = random_trajectory(4, 2, 3, 5);
  const Vec3 v0(0.3, -1.0, 2.0), a(4.0, 1.0, -9.81);
  const double h = t.time_step;
  for (int k = 0; k <= 4; ++k) {
    const double tk = k * h;
    t.states[k].segment<3>(3) = Vec3(0.1, 0.2, 0.3) + v0 * tk + 0.5 * a * tk * tk;
  }
  const Vec3 exact = v0 + a * (4 * h);
  const Vec3 bdf2 = NodeVelocityTerm::towards({1}, 4, Vec3::Zero(), 1.0, BdfScheme::bdf2().b).velocity(t.ref());
  const Vec3 backward = NodeVelocityTerm::towards({1}, 4, Vec3::Zero(), 1.0).velocity(t.ref());
  EXPECT_LT((bdf2 - exact).norm(), 1e-9 * exact.norm());
  EXPECT_NEAR((backward - exact).norm(), 0.5 * h * a.norm(), 1e-9);
  // The stencil reads x_{k−2} too (all three listed when k − 2 ≥ 1).
  EXPECT_EQ(NodeVelocityTerm::towards({1}, 4, Vec3::Zero(), 1.0, BdfScheme::bdf2().b).stencil().states,
            (std::vector<int>{2, 3, 4}));
}

TEST(ObjectiveTerms, JointRegularizersVanishAtRest) {
  TrajectoryStore t = random_trajectory(4, 1, 7, 4);
  for (int k = 0; k < 4; ++k) t.controls.row(k) = t.initial_controls.transpose();
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(JointAccelerationTerm(k, 1.0).value(t.ref()), 0.0);
    EXPECT_EQ(JointVelocityTerm(k, 1.0).value(t.ref()), 0.0);
  }
  // A step of δ in u_0 from rest: a_0 = δ/h², v_0 = δ/h.
  t.controls.row(0).array() += 0.01;
  const double h = t.time_step;
  EXPECT_NEAR(JointAccelerationTerm(0, 2.0).value(t.ref()), 7 * std::pow(0.01 / (h * h), 2), 1e-9);
  EXPECT_NEAR(JointVelocityTerm(0, 2.0).value(t.ref()), 7 * std::pow(0.01 / h, 2), 1e-12);
}

TEST(ObjectiveTerms, JointLimitsPenalizeOnlyTheExcessOverTheMarginAndIgnoreContinuousJoints) {
  const double inf = std::numeric_limits<double>::infinity();
  const ControlLimits limits{Eigen::Vector3d(-1, -inf, 0), Eigen::Vector3d(1, inf, 2), Eigen::Vector3d(inf, inf, 4)};
  TrajectoryStore t = random_trajectory(2, 1, 3, 5);
  t.controls.row(1) << 0.9, 1e6, 1.0;  // inside [lower + 0.05, upper − 0.05], the continuous joint far away
  t.controls.row(0) = t.controls.row(1);
  EXPECT_EQ(JointLimitTerm(limits, 0.05, 1, 10.0, true).value(t.ref()), 0.0);
  t.controls.row(1) << 0.99, -1e6, -0.1;  // 0.04 above, 0.15 below
  EXPECT_NEAR(JointLimitTerm(limits, 0.05, 1, 10.0, false).value(t.ref()), 5.0 * (0.04 * 0.04 + 0.15 * 0.15), 1e-12);
  // Velocity of joint 2: (−0.1 − 1.0)/h, beyond its limit 4 by 1.1/h − 4; joint 1's is unlimited.
  const double f = 1.1 / t.time_step - 4.0;
  EXPECT_NEAR(JointLimitTerm(limits, 0.05, 1, 10.0, true).value(t.ref()),
              5.0 * (0.04 * 0.04 + 0.15 * 0.15 + f * f), 1e-9);
  // With a transition τ: each excess costs smooth_penalty(|e|, w, τ) — 0.04 inside the ramp, 0.15 beyond.
  const double tau = 0.1;
  EXPECT_NEAR(JointLimitTerm(limits, 0.05, 1, 10.0, false, tau).value(t.ref()),
              smooth_penalty(0.04, 10.0, tau).e + smooth_penalty(0.15, 10.0, tau).e, 1e-14);
  EXPECT_LT(JointLimitTerm(limits, 0.05, 1, 10.0, false, tau).value(t.ref()),
            JointLimitTerm(limits, 0.05, 1, 10.0, false).value(t.ref()));  // the ramp is softer than w/2 e²
  // A velocity margin m_v = 0.25 moves joint 2's velocity bound from 4 to 3 rad/s.
  EXPECT_NEAR(JointLimitTerm(limits, 0.05, 1, 10.0, true, 0.0, 0.25).value(t.ref()),
              5.0 * (0.04 * 0.04 + 0.15 * 0.15 + (f + 1.0) * (f + 1.0)), 1e-9);
  t.controls.row(1) << 0.9, 0.0, 1.0 + 3.5 * t.time_step;  // 3.5 rad/s: inside the URDF limit, beyond 3
  EXPECT_EQ(JointLimitTerm(limits, 0.05, 1, 10.0, true).value(t.ref()), 0.0);
  EXPECT_NEAR(JointLimitTerm(limits, 0.05, 1, 10.0, true, 0.0, 0.25).value(t.ref()), 5.0 * 0.5 * 0.5, 1e-9);
}

TEST(Objective, SumsTermsAndReportsThemByName) {
  const TrajectoryStore t = random_trajectory(3, 2, 3, 6);
  Objective o;
  o.add("target", std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean({0, 1}, 3, Vec3(1, 2, 3), 5.0)));
  for (int k = 0; k < 3; ++k) o.add("acceleration", std::make_shared<JointAccelerationTerm>(k, 1e-3));
  o.add("speed", std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::maximize({1}, 2, Vec3::UnitX(), 1.0)));
  EXPECT_EQ(o.size(), 5);
  double sum = 0;
  for (const auto& e : o.terms()) sum += e.term->value(t.ref());
  EXPECT_DOUBLE_EQ(o.value(t.ref()), sum);
  const auto by_name = o.values_by_name(t.ref());
  ASSERT_EQ(by_name.size(), 3u);
  EXPECT_EQ(by_name[0].first, "target");
  EXPECT_EQ(by_name[1].first, "acceleration");
  EXPECT_EQ(by_name[2].first, "speed");
  double acc = 0;
  for (int k = 0; k < 3; ++k) acc += JointAccelerationTerm(k, 1e-3).value(t.ref());
  EXPECT_NEAR(by_name[1].second, acc, 1e-12 * acc);
  EXPECT_EQ(o.max_state_step(), 3);
  EXPECT_EQ(o.max_control_step(), 2);
}

}  // namespace
}  // namespace fling::testing
