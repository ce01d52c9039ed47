// SPDX-License-Identifier: MIT
#include "support/objective_cases.hpp"

#include <limits>
#include <random>

#include "fling/opt/terms/joint_acceleration_term.hpp"
#include "fling/opt/terms/joint_limit_term.hpp"
#include "fling/opt/terms/joint_velocity_term.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "fling/sim/bdf.hpp"

namespace fling::testing {
namespace {

VecX uniform(std::mt19937& gen, int n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = d(gen);
  return v;
}

MatX3 random_points(std::mt19937& gen, int m) {
  MatX3 p(m, 3);
  for (int j = 0; j < m; ++j) p.row(j) = uniform(gen, 3, -1, 1).transpose();
  return p;
}

/// Limits for n_c joints: alternately [−1, 1] with velocity limit 3, a continuous joint (infinite bounds and
/// no velocity limit), and [−0.5, 2] with velocity limit 6.
ControlLimits test_limits(int nc) {
  const double inf = std::numeric_limits<double>::infinity();
  ControlLimits l{VecX(nc), VecX(nc), VecX(nc)};
  for (int c = 0; c < nc; ++c) {
    switch (c % 3) {
      case 0: l.lower[c] = -1; l.upper[c] = 1; l.velocity[c] = 3; break;
      case 1: l.lower[c] = -inf; l.upper[c] = inf; l.velocity[c] = inf; break;
      default: l.lower[c] = -0.5; l.upper[c] = 2; l.velocity[c] = 6; break;
    }
  }
  return l;
}

/// A trajectory whose u_k (and u_{k−1}) put the joints of test_limits (margin 0.05) at chosen places: inside,
/// below and above the bounds, with velocities inside and beyond their limit, each ≥ 0.01 from a kink.
TrajectoryStore limit_trajectory(int nc, int k, unsigned seed) {
  TrajectoryStore t = random_trajectory(6, 3, nc, seed);
  const double positions[] = {1.2, 0.3, -0.6, -1.3, 5.0, 2.5, 0.0};       // relative to the joint kinds above
  const double velocities[] = {-4.5, 1.0, 7.5, 2.0, -20.0, -3.5, 5.0};  // rad/s
  for (int c = 0; c < nc; ++c) {
    const double u = positions[c % 7];
    const double v = velocities[(c + 1) % 7];
    t.controls(k, c) = u;
    if (k >= 1) t.controls(k - 1, c) = u - t.time_step * v;
    else t.initial_controls[c] = u - t.time_step * v;
  }
  return t;
}

}  // namespace

TrajectoryStore random_trajectory(int num_steps, int num_nodes, int num_controls, unsigned seed) {
  std::mt19937 gen(seed);
  TrajectoryStore t;
  for (int k = 0; k <= num_steps; ++k) t.states.push_back(uniform(gen, 3 * num_nodes, -1, 1));
  t.state_before_start = uniform(gen, 3 * num_nodes, -1, 1);
  t.controls.resize(num_steps, num_controls);
  for (int k = 0; k < num_steps; ++k) t.controls.row(k) = uniform(gen, num_controls, -1, 1).transpose();
  t.initial_controls = uniform(gen, num_controls, -1, 1);
  return t;
}

std::vector<ObjectiveCase> all_objective_cases() {
  std::vector<ObjectiveCase> cases;
  std::mt19937 gen(777);
  const int n = 6, num_nodes = 5;
  auto traj = [&](int nc, unsigned seed) {
    return std::make_shared<const TrajectoryStore>(random_trajectory(n, num_nodes, nc, seed));
  };
  const auto t3 = traj(3, 11);
  const auto t7 = traj(7, 12);
  const std::vector<int> some_nodes{0, 2, 3};
  const std::vector<int> one_node{4};

  for (int k : {1, 3, n}) {
    const std::string s = std::to_string(k);
    cases.push_back({"node_target_per_node_k" + s,
                     std::make_shared<NodeTargetTerm>(NodeTargetTerm::per_node(some_nodes, k, random_points(gen, 3), 7.0)), t3});
    cases.push_back({"node_target_mean_k" + s,
                     std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean(some_nodes, k, uniform(gen, 3, -1, 1), 3.0)), t7});
  }
  cases.push_back({"node_target_one_node_final",
                   std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean(one_node, n, Vec3(0.1, 0.2, 0.3), 1e3)), t3});
  for (int k : {1, 2, n}) {
    const std::string s = std::to_string(k);
    cases.push_back({"node_velocity_towards_k" + s,
                     std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::towards(some_nodes, k, Vec3(1, -2, 0.5), 2.0)), t3});
    cases.push_back({"node_velocity_maximize_k" + s,
                     std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::maximize(some_nodes, k, Vec3(0, 1, -2), 1.5)), t7});
  }
  // The scheme's own velocity (BDF2, docs/derivatives.md "Velocities"): x_{k−2} fixed at k = 1, 2.
  const std::vector<double> bdf2_velocity = BdfScheme::bdf2().b;
  for (int k : {1, 2, 3, n}) {
    const std::string s = std::to_string(k);
    cases.push_back({"node_velocity_bdf2_towards_k" + s,
                     std::make_shared<NodeVelocityTerm>(
                         NodeVelocityTerm::towards(some_nodes, k, Vec3(1, -2, 0.5), 2.0, bdf2_velocity)), t3});
    cases.push_back({"node_velocity_bdf2_maximize_k" + s,
                     std::make_shared<NodeVelocityTerm>(
                         NodeVelocityTerm::maximize(some_nodes, k, Vec3(0, 1, -2), 1.5, bdf2_velocity)), t7});
  }
  cases.push_back({"node_velocity_towards_one_node",
                   std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::towards(one_node, 4, Vec3::Zero(), 1.0)), t7});

  for (const auto& [nc, t] : {std::pair{3, t3}, std::pair{7, t7}}) {
    const std::string c = "_nc" + std::to_string(nc);
    for (int k : {0, 1, 2, n - 1}) {
      const std::string s = "_k" + std::to_string(k);
      cases.push_back({"joint_acceleration" + c + s, std::make_shared<JointAccelerationTerm>(k, 1e-3), t});
      cases.push_back({"joint_velocity" + c + s, std::make_shared<JointVelocityTerm>(k, 0.1), t});
    }
    for (int k : {0, 1, 4}) {
      const std::string s = "_k" + std::to_string(k);
      const auto lt = std::make_shared<const TrajectoryStore>(limit_trajectory(nc, k, 100 + k));
      cases.push_back({"joint_limit" + c + s, std::make_shared<JointLimitTerm>(test_limits(nc), 0.05, k, 50.0, false), lt});
      cases.push_back({"joint_limit_velocity" + c + s,
                       std::make_shared<JointLimitTerm>(test_limits(nc), 0.05, k, 50.0, true), lt});
      // A transition τ = 0.3 puts some excesses inside the smooth ramp, some beyond it.
      cases.push_back({"joint_limit_smooth" + c + s,
                       std::make_shared<JointLimitTerm>(test_limits(nc), 0.05, k, 50.0, true, 0.3), lt});
      // A velocity margin of 10 %: the limits 3 and 6 rad/s become 2.7 and 5.4 (the velocities stay ≥ 0.3 away).
      cases.push_back({"joint_limit_velocity_margin" + c + s,
                       std::make_shared<JointLimitTerm>(test_limits(nc), 0.05, k, 50.0, true, 0.3, 0.1), lt});
    }
  }
  return cases;
}

VecX gather(const Stencil& s, const TrajectoryStore& t) {
  const int nx = static_cast<int>(t.states[0].size()), nc = static_cast<int>(t.controls.cols());
  VecX z(nx * static_cast<int>(s.states.size()) + nc * static_cast<int>(s.controls.size()));
  int off = 0;
  for (int k : s.states) {
    z.segment(off, nx) = t.states[k];
    off += nx;
  }
  for (int k : s.controls) {
    z.segment(off, nc) = t.controls.row(k).transpose();
    off += nc;
  }
  return z;
}

TrajectoryStore scatter(const Stencil& s, const TrajectoryStore& t, const VecX& z) {
  TrajectoryStore out = t;
  const int nx = static_cast<int>(t.states[0].size()), nc = static_cast<int>(t.controls.cols());
  int off = 0;
  for (int k : s.states) {
    out.states[k] = z.segment(off, nx);
    off += nx;
  }
  for (int k : s.controls) {
    out.controls.row(k) = z.segment(off, nc).transpose();
    off += nc;
  }
  return out;
}

MatX dense_hessian(const ObjectiveTerm& term, const TrajectoryStore& t) {
  const int size = static_cast<int>(gather(term.stencil(), t).size());
  Triplets H;
  term.hessian(t.ref(), H);
  MatX D = MatX::Zero(size, size);
  for (const Triplet& e : H) D(e.row(), e.col()) += e.value();
  return D;
}

}  // namespace fling::testing
