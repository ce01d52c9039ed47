// SPDX-License-Identifier: MIT
// The paper's claim (Section II-A): on the 68-node foam rod with Table I's material at h = 0.025 s, explicit
// Euler blows up after a few steps while BDF1 and BDF2 stay bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "fling/mesh/box_mesh.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/sim/explicit_euler.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

TEST(ExplicitEuler, BlowsUpOnTheRodWhereBdfStaysBounded) {
  const TetMesh rod = box_mesh(17, 2, 2, Vec3(0.5, 0.03, 0.03));
  ASSERT_EQ(rod.num_nodes(), 68);
  ElasticBodySpec spec;
  spec.clamped = nodes_at_min_x(rod);
  const MechanicalSystem system = elastic_body(rod, spec);
  const VecX x0 = flatten(rod.rest);
  const double h = 0.025;
  const std::vector<VecX> anchors(40, rest_anchors(rod, spec));

  const ExplicitEulerResult euler = explicit_euler_rollout(system, x0, VecX::Zero(x0.size()), anchors, h);
  double euler_max = 0;
  for (const auto& x : euler.states) euler_max = std::max(euler_max, (x - x0).cwiseAbs().maxCoeff());
  std::printf("[explicit] explicit Euler: %s at step %d (max displacement before: %.3e m)\n",
              euler.blew_up ? "blew up" : "bounded", euler.blow_up_step, euler_max);
  EXPECT_TRUE(euler.blew_up || euler_max > 10.0);

  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    StepModel model(system, scheme, h);
    const Trajectory traj = rollout(model, history_at_rest(x0, scheme), anchors);
    ASSERT_TRUE(traj.ok()) << scheme.name << ": " << traj.failure_message(h);
    double max_disp = 0;
    for (const auto& x : traj.states) max_disp = std::max(max_disp, (x - x0).cwiseAbs().maxCoeff());
    std::printf("[explicit] %s: 40 steps, max displacement %.3f m\n", scheme.name.c_str(), max_disp);
    EXPECT_LT(max_disp, 0.5) << scheme.name << ": a 0.5 m rod held at one end moves less than its length";
  }
}

TEST(ExplicitEuler, WithDampingAFreeMassFallsAtTheExactDiscreteVelocity) {
  // A point mass under gravity: v_{i+1} = v_i + h (g − ζ v_i) exactly, so v_n = (g/ζ)(1 − (1 − ζh)^n).
  // (An elastic body would blow up from round-off here — which is this file's point.)
  MechanicalSystem system;
  system.node_mass = VecX::Constant(1, 0.045);
  const Vec3 gravity(0, 0, -9.81);
  system.terms.push_back(std::make_shared<GravityEnergy>(system.node_mass, gravity));
  const double h = 0.01, zeta = 4.0;
  const int n = 50;
  const ExplicitEulerResult r =
      explicit_euler_rollout(system, VecX::Zero(3), VecX::Zero(3), std::vector<VecX>(n, VecX()), h, zeta);
  ASSERT_FALSE(r.blew_up);
  ASSERT_EQ(static_cast<int>(r.states.size()), n + 1);
  const double g = gravity.norm();
  const double v_last = (g / zeta) * (1.0 - std::pow(1.0 - zeta * h, n - 1));  // x_n − x_{n−1} = h v_{n−1}
  EXPECT_NEAR((r.states[n - 1][2] - r.states[n][2]) / h, v_last, 1e-9);
  EXPECT_LT(v_last, g / zeta);  // below the terminal velocity, approaching it
}

}  // namespace
}  // namespace fling::testing
