// SPDX-License-Identifier: MIT
// The fixed-pattern assembly of the Hessian's directional derivative: the sum over terms lands in the
// Hessian's slots, and matches central differences of the assembled Hessian.
#include "fling/physics/assembly.hpp"

#include <gtest/gtest.h>

#include "fling/core/finite_diff.hpp"
#include "support/random.hpp"
#include "support/robot_systems.hpp"

namespace fling::testing {
namespace {

TEST(Assembly, HessianDirectionalMatchesFiniteDifferencesOfTheAssembledHessian) {
  for (const CarriedSystem& c : all_carried_systems()) {
    const SystemPattern pattern(c.system);
    const int n = c.system.num_dofs();
    const VecX x = c.x0 + uniform_vector(n, -2e-3, 2e-3);
    VecX a(3 * c.system.num_anchors);
    RobotPointsData pd(*c.points);
    robot_points_forward(*c.points, c.u0, pd);
    a = pd.a + uniform_vector(static_cast<int>(a.size()), -1e-3, 1e-3);
    const VecX v = uniform_vector(n, -1, 1);
    AssemblyScratch scratch;
    SpMat T = pattern.hessian_structure();
    assemble_hessian_directional(c.system, pattern, x, a, v, T, scratch);
    EXPECT_EQ(T.nonZeros(), pattern.hessian_structure().nonZeros()) << c.name;
    auto H = [&](const VecX& e) -> VecX {
      SpMat h = pattern.hessian_structure();
      assemble_hessian(c.system, pattern, x + e[0] * v, a, HessianMode::exact, h, scratch);
      const MatX dense = MatX(h);
      return Eigen::Map<const VecX>(dense.data(), dense.size());
    };
    const MatX dense = MatX(T);
    const FdReport r = check_jacobian(H, VecX::Zero(1), Eigen::Map<const VecX>(dense.data(), dense.size()));
    EXPECT_TRUE(r.passes(1e-6)) << c.name << ": " << r.summary();
    EXPECT_GT(dense.norm(), 0.0) << c.name;
  }
}

}  // namespace
}  // namespace fling::testing
