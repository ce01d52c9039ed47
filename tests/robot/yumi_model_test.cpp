// SPDX-License-Identifier: MIT
// The YuMi model against the independent facts of the kinematics note (/work/shared/robots/yumi-kinematics.md):
// joint-1 axes and mount rotations (§3), zero-pose flange positions (§6.3), TCP offset (§4), limits (§5).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fling/robot/kinematics.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class YumiModel : public ::testing::Test {
 protected:
  RobotModel model = testing::yumi_with_controlled_arms("lr");
  RobotData data{model};

  // Pose of a link relative to yumi_body (the physical base, where the note reports positions).
  Eigen::Isometry3d in_body(const std::string& link) const {
    return link_frame(data, link_id(model, "yumi_body")).inverse() * link_frame(data, link_id(model, link));
  }
};

TEST_F(YumiModel, TreeStructure) {
  EXPECT_EQ(model.links[0], "world");
  EXPECT_EQ(model.num_controlled(), 14);
  // world → yumi_base_link is the 0.1 m lift; yumi_body coincides with yumi_base_link.
  forward_kinematics(model, VecX::Zero(14), data);
  const Eigen::Isometry3d body = link_frame(data, link_id(model, "yumi_body"));
  EXPECT_TRUE(body.linear().isIdentity(1e-15));
  EXPECT_TRUE(body.translation().isApprox(Vec3(0, 0, 0.1), 1e-15));
  for (const std::string side : {"l", "r"}) {
    EXPECT_EQ(model.links[model.joints[joint_id(model, "yumi_joint_1_" + side)].parent_link], "yumi_body");
    // Fingers are movable but not controlled; the *_joint_m finger mimics the other.
    const int finger = joint_id(model, "gripper_" + side + "_joint");
    EXPECT_EQ(model.joints[finger].type, JointType::prismatic);
    EXPECT_LT(model.control_index[finger], 0);
    EXPECT_EQ(model.joints[joint_id(model, "gripper_" + side + "_joint_m")].mimic_of, finger);
  }
}

TEST_F(YumiModel, JointOneAxesAndMountRotations) {
  forward_kinematics(model, VecX::Zero(14), data);
  const Eigen::Isometry3d body_inv = link_frame(data, link_id(model, "yumi_body")).inverse();
  const Vec3 axis_l = body_inv.linear() * data.joint_axes[joint_id(model, "yumi_joint_1_l")];
  const Vec3 axis_r = body_inv.linear() * data.joint_axes[joint_id(model, "yumi_joint_1_r")];
  EXPECT_LE((axis_l - Vec3(0.813834, 0.341993, 0.469803)).norm(), 1.5e-6) << axis_l.transpose();
  EXPECT_LE((axis_r - Vec3(0.813754, -0.342122, 0.469848)).norm(), 1.5e-6) << axis_r.transpose();

  Mat3 mount_l, mount_r;
  mount_l << -0.571560, -0.104847, 0.813834, 0.616978, -0.708787, 0.341993, 0.540978, 0.697587, 0.469803;
  mount_r << -0.571259, 0.107089, 0.813754, -0.619754, -0.706299, -0.342122, 0.538116, -0.699767, 0.469848;
  EXPECT_LE((model.joints[joint_id(model, "yumi_joint_1_l")].origin.linear() - mount_l).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LE((model.joints[joint_id(model, "yumi_joint_1_r")].origin.linear() - mount_r).cwiseAbs().maxCoeff(), 1e-6);

  // ABB's arm mounting direction (cos20·cos30, ±sin20, cos20·sin30): within 0.004° (left), 0.006° (right).
  const Vec3 abb_l(std::cos(20 * kDeg) * std::cos(30 * kDeg), std::sin(20 * kDeg),
                   std::cos(20 * kDeg) * std::sin(30 * kDeg));
  const Vec3 abb_r(abb_l.x(), -abb_l.y(), abb_l.z());
  EXPECT_NEAR(std::acos(std::min(1.0, axis_l.dot(abb_l))) / kDeg, 0.004, 0.0006);
  EXPECT_NEAR(std::acos(std::min(1.0, axis_r.dot(abb_r))) / kDeg, 0.006, 0.0006);
}

TEST_F(YumiModel, ZeroPoseFlangePositionsInBody) {
  forward_kinematics(model, VecX::Zero(14), data);
  const Vec3 flange_l = in_body("gripper_l_base").translation();
  const Vec3 flange_r = in_body("gripper_r_base").translation();
  // Note §6.3, yumi_body coordinates, 6 decimals.
  std::cout.precision(9);
  std::cout << "zero-pose flange in yumi_body: left " << flange_l.transpose() << ", right " << flange_r.transpose()
            << "\n";
  EXPECT_LE((flange_l - Vec3(0.568598, -0.004967, 0.413620)).norm(), 1e-6) << flange_l.transpose();
  EXPECT_LE((flange_r - Vec3(0.568464, 0.005869, 0.414620)).norm(), 1e-6) << flange_r.transpose();
  // The same points in the world frame carry the 0.1 m lift.
  const Vec3 world_l = link_frame(data, link_id(model, "gripper_l_base")).translation();
  EXPECT_NEAR(world_l.z() - flange_l.z(), 0.1, 1e-15);
}

TEST_F(YumiModel, TcpIsOnTheFlangeAxis) {
  for (int s = 0; s < 10; ++s) {
    forward_kinematics(model, testing::random_configuration(model), data);
    for (const std::string side : {"l", "r"}) {
      const Eigen::Isometry3d flange = link_frame(data, link_id(model, "gripper_" + side + "_base"));
      const Eigen::Isometry3d tcp = link_frame(data, link_id(model, "yumi_tcp_" + side));
      EXPECT_TRUE(tcp.linear().isApprox(flange.linear(), 1e-14));
      EXPECT_LE((tcp.translation() - flange * Vec3(0, 0, 0.130)).norm(), 1e-14);
      // link_7 → TCP: translation (0, 0, 0.137), rotation Rz(π) (§4).
      const Eigen::Isometry3d rel = link_frame(data, link_id(model, "yumi_link_7_" + side)).inverse() * tcp;
      EXPECT_LE((rel.translation() - Vec3(0, 0, 0.137)).norm(), 1e-14);
      EXPECT_TRUE(rel.linear().isApprox(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitZ()).toRotationMatrix(), 1e-14));
    }
  }
}

TEST_F(YumiModel, LimitsAndSpeedsAreAbbs) {
  // Physical order 1, 2, 7, 3, 4, 5, 6 (§5 table, deg and deg/s).
  const double lower[] = {-168.5, -143.5, -168.5, -123.5, -290, -88, -229};
  const double upper[] = {168.5, 43.5, 168.5, 80, 290, 138, 229};
  const double speed[] = {180, 180, 180, 180, 400, 400, 400};
  const ControlLimits limits = controlled_limits(model);
  for (int arm = 0; arm < 2; ++arm) {
    for (int k = 0; k < 7; ++k) {
      EXPECT_NEAR(limits.lower[7 * arm + k], lower[k] * kDeg, 1e-15);
      EXPECT_NEAR(limits.upper[7 * arm + k], upper[k] * kDeg, 1e-15);
      EXPECT_NEAR(limits.velocity[7 * arm + k], speed[k] * kDeg, 1e-15);
    }
  }
}

TEST_F(YumiModel, HomePoseIsInsideTheLimits) {
  // Source F's home state, ABB order [0, −130, 30, 0, 40, 0, ±135] → physical [0, −130, ±135, 30, 0, 40, 0].
  VecX home(14);
  home << 0, -130, 135, 30, 0, 40, 0, 0, -130, -135, 30, 0, 40, 0;
  home *= kDeg;
  const ControlLimits limits = controlled_limits(model);
  EXPECT_TRUE((home.array() > limits.lower.array()).all() && (home.array() < limits.upper.array()).all());
  forward_kinematics(model, home, data);
  const Vec3 tcp_l = in_body("yumi_tcp_l").translation();
  const Vec3 tcp_r = in_body("yumi_tcp_r").translation();
  EXPECT_GT(tcp_l.y(), 0.0);  // the left hand is on the left at home
  EXPECT_LT(tcp_r.y(), 0.0);
  std::cout << "home TCP in yumi_body: left " << tcp_l.transpose() << ", right " << tcp_r.transpose() << "\n";
}

TEST_F(YumiModel, AbbElbowOffsetMovesTheFlangeByExactly1p38mm) {
  // Note §6.1: replacing the published −0.04188 by ABB's −0.0405 is a pure translation inside link_3, so
  // every flange moves by 1.38 mm and no orientation changes.
  RobotModel abb = model;
  for (const std::string side : {"l", "r"})
    abb.joints[joint_id(abb, "yumi_joint_3_" + side)].origin.translation().x() = -0.0405;
  RobotData abb_data(abb);
  for (int s = 0; s < 20; ++s) {
    const VecX u = testing::random_configuration(model);
    forward_kinematics(model, u, data);
    forward_kinematics(abb, u, abb_data);
    for (const std::string side : {"l", "r"}) {
      const int flange = link_id(model, "gripper_" + side + "_base");
      const double shift = (link_frame(data, flange).translation() - link_frame(abb_data, flange).translation()).norm();
      EXPECT_NEAR(shift, 0.00138, 1e-12);
      EXPECT_TRUE(link_frame(data, flange).linear().isApprox(link_frame(abb_data, flange).linear(), 1e-14));
    }
  }
}

}  // namespace
}  // namespace fling
