// SPDX-License-Identifier: MIT
// Convergence under step refinement: the error at a fixed time against a much finer reference falls like
// h¹ for BDF1 and h² for BDF2 (measured slopes).
//
// The start matters. "At rest before t = 0" (x_{−1} = x_{−2} = x_0) is exact for a body in static
// equilibrium. A body released out of equilibrium (gravity switched on at t = 0) has an acceleration jump
// there; through the double root ζ = 1 of both schemes' characteristic polynomial the O(h²) start-up error
// acts like an O(h) velocity error, and both schemes converge at first order only (the free-fall test
// shows it for BDF2). So this test starts from static equilibrium and drives the clamp along a path that
// starts C²-smoothly.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

TEST(ConvergenceOrder, Bdf1IsFirstOrderAndBdf2SecondOrder) {
  // A soft bar clamped at one end, hanging in equilibrium; the clamp then moves by A sin³(ωt) along z.
  // Soft enough that every mode is resolved at the step sizes measured, so the slopes are asymptotic.
  const TetMesh mesh = box_mesh(5, 2, 2, Vec3(0.3, 0.04, 0.04));
  ElasticBodySpec spec;
  spec.mu = 300;
  spec.kappa = 1000;
  spec.clamp_weight = 10;
  spec.clamped = nodes_at_min_x(mesh);
  const MechanicalSystem system = elastic_body(mesh, spec);
  const VecX rest_clamp = rest_anchors(mesh, spec);
  const double T = 0.4, amplitude = 0.05, omega = 2 * M_PI / T;

  StepModel statics(system, BdfScheme::bdf1(), 1.0);
  StepData equilibrium(statics);
  ASSERT_EQ(solve_static_equilibrium(statics, flatten(mesh.rest), rest_clamp, equilibrium), StepStatus::converged);
  const VecX x0 = equilibrium.x;

  auto final_state = [&](const BdfScheme& scheme, int n) {
    const double h = T / n;
    std::vector<VecX> anchors(n, rest_clamp);
    for (int i = 0; i < n; ++i)
      for (size_t j = 0; j < spec.clamped.size(); ++j) anchors[i][3 * j + 2] += amplitude * std::pow(std::sin(omega * (i + 1) * h), 3);
    StepModel model(system, scheme, h);
    const Trajectory traj = rollout(model, history_at_rest(x0, scheme), anchors);
    EXPECT_TRUE(traj.ok()) << traj.failure_message(h);
    return traj.states.back();
  };
  const VecX reference = final_state(BdfScheme::bdf2(), 16384);
  for (const auto& [scheme, expected_order] : {std::pair{BdfScheme::bdf1(), 1.0}, std::pair{BdfScheme::bdf2(), 2.0}}) {
    std::vector<double> errors;
    for (int n : {128, 256, 512, 1024}) errors.push_back((final_state(scheme, n) - reference).norm());
    const double slope = std::log2(errors[errors.size() - 2] / errors.back());
    const double fitted = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
    std::printf("[order] %s: errors %.3e %.3e %.3e %.3e (n = 128…1024); last slope %.2f, mean slope %.2f\n",
                scheme.name.c_str(), errors[0], errors[1], errors[2], errors[3], slope, fitted);
    EXPECT_NEAR(slope, expected_order, 0.25) << scheme.name;
  }
}

}  // namespace
}  // namespace fling::testing
