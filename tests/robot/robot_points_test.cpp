// SPDX-License-Identifier: MIT
// Points carried by a robot (support/robot_cases: the YuMi's left gripper, planar3): a(u), ∂a/∂u, the
// λ-contraction and the per-point Hessian against central differences at random configurations inside the
// limits; attach_points reproduces the world points at u0; the data's buffers are reused.
#include <gtest/gtest.h>

#include "fling/core/error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/robot/robot_points.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/random.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

using testing::RobotPointsCase;
using testing::uniform_vector;

constexpr double kTolerance = 1e-6;
constexpr int kSamples = 6;

class RobotPointsDerivatives : public ::testing::TestWithParam<RobotPointsCase> {
 protected:
  const RobotPoints& points() const { return *GetParam().points; }

  VecX positions(const VecX& u) const {
    RobotPointsData data(points());
    robot_points_forward(points(), u, data);
    return data.a;
  }
  MatX jacobian(const VecX& u) const {
    RobotPointsData data(points());
    robot_points_forward(points(), u, data);
    robot_points_jacobian(points(), data);
    return data.da_du;
  }
};

TEST_P(RobotPointsDerivatives, PositionsAreTheKinematicsOfEachPoint) {
  const VecX u = testing::random_configuration(points().robot());
  RobotPointsData data(points());
  robot_points_forward(points(), u, data);
  ASSERT_EQ(data.a.size(), points().num_coordinates());
  for (int k = 0; k < points().num_points(); ++k) {
    const RobotPoint& p = points().points()[k];
    const Vec3 expected = link_frame(data.robot, p.link) * p.local;
    EXPECT_TRUE(data.a.segment<3>(3 * k).isApprox(expected, 1e-14)) << "point " << k;
  }
}

TEST_P(RobotPointsDerivatives, JacobianMatchesFiniteDifferences) {
  for (int s = 0; s < kSamples; ++s) {
    const VecX u = testing::random_configuration(points().robot());
    const FdReport r = check_jacobian([&](const VecX& v) { return positions(v); }, u, jacobian(u));
    EXPECT_TRUE(r.passes(kTolerance)) << "sample " << s << ": " << r.summary();
  }
}

TEST_P(RobotPointsDerivatives, HessianContractionMatchesFiniteDifferences) {
  const int nc = points().num_controls();
  for (int s = 0; s < kSamples; ++s) {
    const VecX u = testing::random_configuration(points().robot());
    VecX lambda = uniform_vector(points().num_coordinates(), -1.0, 1.0);
    if (s == 0) lambda.head<3>().setZero();  // the skipped-point path
    RobotPointsData data(points());
    robot_points_forward(points(), u, data);
    MatX H = MatX::Constant(nc, nc, 7.0);  // stale contents must be overwritten
    robot_points_hessian_contract(points(), data, lambda, H);
    // H is the Hessian of λᵀa(u): the Jacobian of (∂a/∂u)ᵀλ.
    auto gradient = [&](const VecX& v) -> VecX { return jacobian(v).transpose() * lambda; };
    const FdReport r = check_jacobian(gradient, u, H);
    EXPECT_TRUE(r.passes(kTolerance)) << "sample " << s << ": " << r.summary();
    EXPECT_LE((H - H.transpose()).norm(), 1e-12 * (1.0 + H.norm()));
  }
}

TEST_P(RobotPointsDerivatives, PointHessianMatchesFiniteDifferencesAndTheContraction) {
  const VecX u = testing::random_configuration(points().robot());
  const VecX lambda = uniform_vector(points().num_coordinates(), -1.0, 1.0);
  RobotPointsData data(points());
  robot_points_forward(points(), u, data);
  MatX sum = MatX::Zero(points().num_controls(), points().num_controls());
  for (int k = 0; k < points().num_points(); ++k) {
    const std::array<MatX, 3> H = robot_point_hessian(points(), data, k);
    for (int d = 0; d < 3; ++d) {
      auto row = [&](const VecX& v) -> VecX { return jacobian(v).row(3 * k + d).transpose(); };
      const FdReport r = check_jacobian(row, u, H[d]);
      EXPECT_TRUE(r.passes(kTolerance)) << "point " << k << ", component " << d << ": " << r.summary();
      sum += lambda[3 * k + d] * H[d];
    }
  }
  MatX H = MatX::Zero(points().num_controls(), points().num_controls());
  robot_points_hessian_contract(points(), data, lambda, H);
  EXPECT_LE((H - sum).norm(), 1e-12 * (1.0 + sum.norm()));
}

TEST_P(RobotPointsDerivatives, EvaluationReusesTheDataBuffers) {
  RobotPointsData data(points());
  const double* a = data.a.data();
  const double* J = data.da_du.data();
  const double* scratch = data.hessian_scratch.data();
  MatX H(points().num_controls(), points().num_controls());
  const VecX lambda = uniform_vector(points().num_coordinates(), -1.0, 1.0);
  for (int s = 0; s < 3; ++s) {
    robot_points_forward(points(), testing::random_configuration(points().robot()), data);
    robot_points_jacobian(points(), data);
    robot_points_hessian_contract(points(), data, lambda, H);
  }
  EXPECT_EQ(a, data.a.data());
  EXPECT_EQ(J, data.da_du.data());
  EXPECT_EQ(scratch, data.hessian_scratch.data());
}

TEST_P(RobotPointsDerivatives, AttachedPointsCoincideWithTheWorldPointsAtTheInitialPose) {
  const RobotModel& robot = points().robot();
  const VecX u0 = testing::random_configuration(robot);
  RobotData data0(robot);
  forward_kinematics(robot, u0, data0);
  const std::vector<Vec3> world = testing::point_cloud(uniform_vector(3, -0.5, 0.5), 0.05);
  std::vector<RobotPoint> attached;
  for (const RobotPoint& p : points().points()) {  // the same cloud on every link the case uses
    const std::vector<RobotPoint> one = attach_points(robot, data0, p.link, world);
    attached.insert(attached.end(), one.begin(), one.end());
  }
  const RobotPoints carried(points().robot_ptr(), attached);
  RobotPointsData data(carried);
  robot_points_forward(carried, u0, data);
  for (int k = 0; k < carried.num_points(); ++k)
    EXPECT_LE((data.a.segment<3>(3 * k) - world[k % world.size()]).norm(), 1e-12) << "point " << k;

  // Elsewhere each cloud moves rigidly with its link.
  robot_points_forward(carried, testing::random_configuration(robot), data);
  for (int k = 0; k < carried.num_points(); ++k) {
    const int first = k - k % static_cast<int>(world.size());
    const double moved = (data.a.segment<3>(3 * k) - data.a.segment<3>(3 * first)).norm();
    EXPECT_NEAR(moved, (world[k % world.size()] - world[0]).norm(), 1e-12) << "point " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(AllRobots, RobotPointsDerivatives, ::testing::ValuesIn(testing::all_robot_points_cases()),
                         [](const ::testing::TestParamInfo<RobotPointsCase>& info) { return info.param.name; });

TEST(RobotPoints, BadInputIsReportedWithTheRobotsFile) {
  auto planar3 = std::make_shared<const RobotModel>(load_urdf(testing::planar3_urdf()));
  EXPECT_THROW(RobotPoints(planar3, {{99, Vec3::Zero()}}), InputError);
  EXPECT_THROW(RobotPoints(nullptr, {}), InputError);
  RobotData data(*planar3);
  forward_kinematics(*planar3, neutral_configuration(*planar3), data);
  EXPECT_THROW(attach_points(*planar3, data, -1, {Vec3::Zero()}), InputError);

  const RobotPoints points(planar3, {{link_id(*planar3, "tool"), Vec3::Zero()}});
  RobotPointsData pdata(points);
  try {
    robot_points_forward(points, VecX::Zero(points.num_controls() + 1), pdata);
    ADD_FAILURE() << "a wrong-sized u was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planar3.urdf"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fling
