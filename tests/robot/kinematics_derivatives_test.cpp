// SPDX-License-Identifier: MIT
// One generic derivative test over every robot and link of the factory (support/robot_cases): the analytic
// ∂K/∂u, ∂²K/∂u² and w·∂²K/∂u² against central differences of the analytic lower order.
#include <gtest/gtest.h>

#include "fling/core/finite_diff.hpp"
#include "fling/robot/kinematics.hpp"
#include "support/random.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

using testing::KinematicsCase;
using testing::uniform_vector;

constexpr double kTolerance = 1e-6;
constexpr int kSamples = 8;

class KinematicsDerivatives : public ::testing::TestWithParam<KinematicsCase> {
 protected:
  const RobotModel& model() const { return *GetParam().model; }
  int link() const { return link_id(model(), GetParam().link); }

  // K(l, u) for one u: runs forward kinematics on a scratch data.
  Vec3 position(const VecX& u, const Vec3& l) const {
    RobotData data(model());
    forward_kinematics(model(), u, data);
    return point_position(model(), data, link(), l);
  }
  Mat3X jacobian(const VecX& u, const Vec3& l) const {
    RobotData data(model());
    forward_kinematics(model(), u, data);
    return point_jacobian(model(), data, link(), l);
  }
};

TEST_P(KinematicsDerivatives, JacobianMatchesFiniteDifferences) {
  for (int s = 0; s < kSamples; ++s) {
    const VecX u = testing::random_configuration(model());
    const Vec3 l = uniform_vector(3, -0.2, 0.2);
    const MatX J = jacobian(u, l);
    const FdReport r = check_jacobian([&](const VecX& v) -> VecX { return position(v, l); }, u, J);
    EXPECT_TRUE(r.passes(kTolerance)) << "sample " << s << ": " << r.summary();
  }
}

TEST_P(KinematicsDerivatives, HessianTensorMatchesFiniteDifferences) {
  for (int s = 0; s < kSamples; ++s) {
    const VecX u = testing::random_configuration(model());
    const Vec3 l = uniform_vector(3, -0.2, 0.2);
    RobotData data(model());
    forward_kinematics(model(), u, data);
    const std::array<MatX, 3> H = point_hessian(model(), data, link(), l);
    for (int k = 0; k < 3; ++k) {
      // H[k](i, j) = ∂(∂K_k/∂u_i)/∂u_j: the Jacobian of row k of J.
      auto row = [&](const VecX& v) -> VecX { return jacobian(v, l).row(k).transpose(); };
      const FdReport r = check_jacobian(row, u, H[k]);
      EXPECT_TRUE(r.passes(kTolerance)) << "sample " << s << ", component " << k << ": " << r.summary();
      EXPECT_LE((H[k] - H[k].transpose()).norm(), 1e-12 * (1.0 + H[k].norm()));
    }
  }
}

TEST_P(KinematicsDerivatives, HessianContractionMatchesFiniteDifferences) {
  for (int s = 0; s < kSamples; ++s) {
    const VecX u = testing::random_configuration(model());
    const Vec3 l = uniform_vector(3, -0.2, 0.2);
    const Vec3 w = uniform_vector(3, -1.0, 1.0);
    RobotData data(model());
    forward_kinematics(model(), u, data);
    const MatX Hw = point_hessian_contract(model(), data, link(), l, w);
    auto gradient = [&](const VecX& v) -> VecX { return jacobian(v, l).transpose() * w; };
    const FdReport r = check_jacobian(gradient, u, Hw);
    EXPECT_TRUE(r.passes(kTolerance)) << "sample " << s << ": " << r.summary();

    const std::array<MatX, 3> H = point_hessian(model(), data, link(), l);
    const MatX sum = w[0] * H[0] + w[1] * H[1] + w[2] * H[2];
    EXPECT_LE((Hw - sum).norm(), 1e-12 * (1.0 + sum.norm()));
  }
}

TEST_P(KinematicsDerivatives, PreallocatedOverloadsMatchReturningOnes) {
  const VecX u = testing::random_configuration(model());
  const Vec3 l = uniform_vector(3, -0.2, 0.2);
  const Vec3 w = uniform_vector(3, -1.0, 1.0);
  RobotData data(model());
  forward_kinematics(model(), u, data);
  const int n = model().num_controlled();
  Mat3X J = Mat3X::Constant(3, n, 7.0);  // stale contents must be overwritten
  MatX H = MatX::Constant(n, n, 7.0);
  point_jacobian(model(), data, link(), l, J);
  point_hessian_contract(model(), data, link(), l, w, H);
  EXPECT_EQ(J, point_jacobian(model(), data, link(), l));
  EXPECT_EQ(H, point_hessian_contract(model(), data, link(), l, w));
  EXPECT_TRUE(point_position(model(), data, link(), l).isApprox(link_frame(data, link()) * l, 1e-15));
}

INSTANTIATE_TEST_SUITE_P(AllRobots, KinematicsDerivatives, ::testing::ValuesIn(testing::all_kinematics_cases()),
                         [](const ::testing::TestParamInfo<KinematicsCase>& info) { return info.param.name; });

}  // namespace
}  // namespace fling
