// SPDX-License-Identifier: MIT
// The controlled-joint map (set_controlled_joints, set_fixed_position, controlled_limits) and input checks.
#include <gtest/gtest.h>

#include "fling/core/error.hpp"
#include "fling/robot/kinematics.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

void expect_mentions(const std::string& message, const std::vector<std::string>& parts) {
  for (const std::string& part : parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

TEST(RobotModel, ControlledJointsDefineU) {
  RobotModel model = load_urdf(testing::yumi_urdf());
  EXPECT_EQ(model.num_controlled(), 16);  // 14 arm joints + one finger per gripper (the other mimics it)
  const std::vector<std::string> arm = testing::yumi_arm_joints("r");
  set_controlled_joints(model, arm);
  EXPECT_EQ(controlled_names(model), arm);
  for (int c = 0; c < 7; ++c) EXPECT_EQ(model.control_index[model.controlled[c]], c);
  EXPECT_LT(model.control_index[joint_id(model, "yumi_joint_1_l")], 0);

  const ControlLimits limits = controlled_limits(model);
  ASSERT_EQ(limits.lower.size(), 7);
  EXPECT_EQ(limits.lower[2], model.joints[joint_id(model, "yumi_joint_7_r")].lower);
  EXPECT_EQ(limits.velocity[4], model.joints[joint_id(model, "yumi_joint_4_r")].velocity);
}

TEST(RobotModel, FixedPositionsMoveTheUncontrolledJoints) {
  RobotModel model = testing::yumi_with_controlled_arms("r");
  RobotData data(model);
  const VecX u = testing::random_configuration(model);
  forward_kinematics(model, u, data);
  const Vec3 tcp_before = link_frame(data, link_id(model, "yumi_tcp_l")).translation();
  set_fixed_position(model, "yumi_joint_2_l", -1.0);
  set_fixed_position(model, "gripper_l_joint", 0.02);
  forward_kinematics(model, u, data);
  EXPECT_GT((link_frame(data, link_id(model, "yumi_tcp_l")).translation() - tcp_before).norm(), 0.05);
  EXPECT_EQ(data.q[joint_id(model, "yumi_joint_2_l")], -1.0);
  EXPECT_EQ(data.q[joint_id(model, "gripper_l_joint_m")], 0.02);  // the mimic follows
  // Each finger sits 0.02 m from the centre plane along ∓x of the gripper base: 0.04 m apart.
  const Vec3 fr = link_frame(data, link_id(model, "gripper_l_finger_r")).translation();
  const Vec3 fl = link_frame(data, link_id(model, "gripper_l_finger_l")).translation();
  EXPECT_NEAR((fr - fl).norm(), std::hypot(0.04, 0.013), 1e-12);
}

TEST(RobotModel, MissingControlledJointNamesJointAndFile) {
  RobotModel model = load_urdf(testing::yumi_urdf());
  const std::string message = input_error([&] { set_controlled_joints(model, {"yumi_joint_1_l", "yumi_joint_8_l"}); });
  expect_mentions(message, {testing::yumi_urdf(), "yumi_joint_8_l", "no such joint"});
  EXPECT_EQ(model.num_controlled(), 16);  // unchanged after the error
}

TEST(RobotModel, BadControlledJointsAreRejected) {
  RobotModel model = load_urdf(testing::yumi_urdf());
  expect_mentions(input_error([&] { set_controlled_joints(model, {"yumi_tcp_l_joint"}); }),
                  {testing::yumi_urdf(), "yumi_tcp_l_joint", "fixed"});
  expect_mentions(input_error([&] { set_controlled_joints(model, {"gripper_l_joint_m"}); }),
                  {"gripper_l_joint_m", "mimic", "gripper_l_joint"});
  expect_mentions(input_error([&] { set_controlled_joints(model, {"yumi_joint_2_r", "yumi_joint_2_r"}); }),
                  {"yumi_joint_2_r", "twice"});
}

TEST(RobotModel, BadFixedPositionsAreRejected) {
  RobotModel model = testing::yumi_with_controlled_arms("l");
  expect_mentions(input_error([&] { set_fixed_position(model, "yumi_joint_3_l", 0.1); }),
                  {testing::yumi_urdf(), "yumi_joint_3_l", "controlled"});
  expect_mentions(input_error([&] { set_fixed_position(model, "gripper_r_joint", 0.03); }),
                  {"gripper_r_joint", "0.03", "limits"});
  expect_mentions(input_error([&] { set_fixed_position(model, "no_joint", 0.0); }), {"no_joint", "no such joint"});
  expect_mentions(input_error([&] { set_fixed_position(model, "yumi_link_7_r_joint", 0.0); }), {"fixed"});
}

TEST(RobotModel, WrongControlSizeNamesTheFile) {
  const RobotModel model = testing::yumi_with_controlled_arms("l");
  RobotData data(model);
  expect_mentions(input_error([&] { forward_kinematics(model, VecX::Zero(14), data); }),
                  {testing::yumi_urdf(), "u (controlled joint values)", "size 14", "expected 7"});
}

TEST(RobotModel, UnknownLinkNamesTheFile) {
  const RobotModel model = load_urdf(testing::planar3_urdf());
  expect_mentions(input_error([&] { link_id(model, "gripper"); }),
                  {testing::planar3_urdf(), "gripper", "no such link"});
}

}  // namespace
}  // namespace fling
