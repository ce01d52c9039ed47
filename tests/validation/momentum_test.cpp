// SPDX-License-Identifier: MIT
// Without gravity, contact or attachments, a tumbling elastic body's linear momentum is conserved (the
// centre of mass moves on a straight line at constant speed) under BDF1 and BDF2; angular momentum decays
// by the schemes' numerical dissipation, which is reported.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "fling/mesh/box_mesh.hpp"
#include "fling/sim/rollout.hpp"
#include "support/systems.hpp"

namespace fling::testing {
namespace {

TEST(Momentum, LinearConservedAngularDissipationReported) {
  const TetMesh mesh = box_mesh(4, 3, 2, Vec3(0.3, 0.1, 0.05));
  ElasticBodySpec spec;
  spec.gravity = Vec3::Zero();
  const double h = 0.01;
  const int steps = 100;
  const Vec3 omega(1.0, 2.0, 4.0), velocity(0.3, -0.2, 0.5);
  const VecX rest = flatten(mesh.rest);
  const VecX mass = lumped_node_masses(mesh, spec.density);
  Vec3 com0 = Vec3::Zero();
  for (int i = 0; i < mesh.num_nodes(); ++i) com0 += mass[i] * rest.segment<3>(3 * i);
  com0 /= mass.sum();
  auto rigid = [&](double t) {  // rest shape rotated by ωt about the centre of mass and translated by vt
    const Mat3 R = Eigen::AngleAxisd(omega.norm() * t, omega.normalized()).toRotationMatrix();
    VecX x(rest.size());
    for (int i = 0; i < mesh.num_nodes(); ++i) x.segment<3>(3 * i) = com0 + velocity * t + R * (rest.segment<3>(3 * i) - com0);
    return x;
  };
  for (const BdfScheme& scheme : {BdfScheme::bdf1(), BdfScheme::bdf2()}) {
    StepModel model(elastic_body(mesh, spec), scheme, h);
    History hist;
    for (int j = 0; j < scheme.history_size(); ++j) hist.push_back(rigid(-j * h));
    const Trajectory traj = rollout(model, hist, std::vector<VecX>(steps, VecX()));
    ASSERT_TRUE(traj.ok()) << traj.failure_message(h);
    auto com = [&](const VecX& x) {
      Vec3 c = Vec3::Zero();
      for (int i = 0; i < mesh.num_nodes(); ++i) c += mass[i] * x.segment<3>(3 * i);
      return Vec3(c / mass.sum());
    };
    auto angular = [&](int k) {  // Σ m (x − c) × v with backward-difference velocities
      const Vec3 c = com(traj.state(k));
      Vec3 L = Vec3::Zero();
      for (int i = 0; i < mesh.num_nodes(); ++i) {
        const Vec3 v = (traj.state(k).segment<3>(3 * i) - traj.state(k - 1).segment<3>(3 * i)) / h;
        L += mass[i] * (traj.state(k).segment<3>(3 * i) - c).cross(v);
      }
      return L;
    };
    double drift = 0.0;
    const Vec3 v0 = (com(traj.state(0)) - com(traj.state(-1))) / h;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 v = (com(traj.state(k)) - com(traj.state(k - 1))) / h;
      drift = std::max(drift, (v - v0).norm() / v0.norm());
    }
    const double L0 = angular(0).norm(), L1 = angular(steps).norm();
    std::printf("[momentum] %s h = %.2f s, %d steps: linear momentum relative drift %.1e; angular momentum "
                "%.4e -> %.4e kg m²/s (%.3f%% dissipated)\n",
                scheme.name.c_str(), h, steps, drift, L0, L1, 100 * (1 - L1 / L0));
    EXPECT_LT(drift, 1e-7) << scheme.name;
    EXPECT_LT(L1, L0) << scheme.name << ": BDF schemes dissipate";
  }
}

}  // namespace
}  // namespace fling::testing
