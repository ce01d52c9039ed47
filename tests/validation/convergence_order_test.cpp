// SPDX-License-Identifier: MIT
// Convergence under step refinement: the error at a fixed time against a much finer reference falls like
// h¹ for BDF1 and h² for BDF2 (measured slopes).
#include <gtest/gtest.h>

#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

TEST(ConvergenceOrder, Bdf1IsFirstOrderAndBdf2SecondOrder) {
  // A soft bar clamped at one end, released from rest under gravity; the state at T.
  const TetMesh mesh = box_mesh(5, 2, 2, Vec3(0.3, 0.04, 0.04));
  ElasticBodySpec spec;
  spec.clamped = nodes_at_min_x(mesh);
  const MechanicalSystem system = elastic_body(mesh, spec);
  const VecX x0 = flatten(mesh.rest);
  const VecX anchors = rest_anchors(mesh, spec);
  const double T = 0.4;
  auto final_state = [&](const BdfScheme& scheme, int n) {
    StepModel model(system, scheme, T / n);
    const Trajectory traj = rollout(model, history_at_rest(x0, scheme), std::vector<VecX>(n, anchors));
    EXPECT_TRUE(traj.ok());
    return traj.states.back();
  };
  const VecX reference = final_state(BdfScheme::bdf2(), 8192);
  for (const auto& [scheme, expected_order] : {std::pair{BdfScheme::bdf1(), 1.0}, std::pair{BdfScheme::bdf2(), 2.0}}) {
    std::vector<double> errors;
    for (int n : {64, 128, 256, 512}) errors.push_back((final_state(scheme, n) - reference).norm());
    const double slope = std::log2(errors[errors.size() - 2] / errors.back());
    const double fitted = std::log2(errors.front() / errors.back()) / (errors.size() - 1);
    std::printf("[order] %s: errors %.3e %.3e %.3e %.3e (n = 64…512); last slope %.2f, mean slope %.2f\n",
                scheme.name.c_str(), errors[0], errors[1], errors[2], errors[3], slope, fitted);
    EXPECT_NEAR(slope, expected_order, 0.25) << scheme.name;
  }
}

}  // namespace
}  // namespace fling::testing
