// SPDX-License-Identifier: MIT
// Loading URDF: the tree that comes out (order, types, origins, limits, mimics) and the errors for bad files.
#include <gtest/gtest.h>

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/robot/urdf_loader.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

std::string data_file(const std::string& name) { return std::string(FLING_SOURCE_DIR) + "/tests/robot/data/" + name; }

// Runs f, expects an InputError, and returns its message.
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

TEST(UrdfLoader, Planar3) {
  const RobotModel model = load_urdf(testing::planar3_urdf());
  EXPECT_EQ(model.name, "planar3");
  EXPECT_EQ(model.source_file, testing::planar3_urdf());
  ASSERT_EQ(model.links.size(), 5u);
  ASSERT_EQ(model.joints.size(), 4u);
  EXPECT_EQ(model.links[0], "base");
  EXPECT_EQ(controlled_names(model), (std::vector<std::string>{"joint_1", "joint_2", "joint_3"}));
  const Joint& j2 = model.joints[joint_id(model, "joint_2")];
  EXPECT_EQ(j2.type, JointType::revolute);
  EXPECT_EQ(model.links[j2.parent_link], "link_1");
  EXPECT_EQ(model.links[j2.child_link], "link_2");
  EXPECT_TRUE(j2.origin.translation().isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(j2.axis.isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(j2.has_position_limits);
  EXPECT_EQ(j2.lower, -2.5);
  EXPECT_EQ(j2.upper, 2.5);
  EXPECT_EQ(j2.velocity, 3.0);
  EXPECT_EQ(model.joints[joint_id(model, "tool_joint")].type, JointType::fixed);
  EXPECT_EQ(model.support[link_id(model, "tool")].size(), 4u);
}

TEST(UrdfLoader, MixedJointTypesAndMimic) {
  const RobotModel model = load_urdf(testing::mixed_urdf());
  // Topological order: each joint's parent link appears as the child of an earlier joint (or is the root).
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const int parent = model.joints[j].parent_link;
    EXPECT_TRUE(parent == 0 || model.parent_joint[parent] < static_cast<int>(j)) << model.joints[j].name;
  }
  const Joint& roll = model.joints[joint_id(model, "roll")];
  EXPECT_EQ(roll.type, JointType::continuous);
  EXPECT_FALSE(roll.has_position_limits);
  EXPECT_TRUE(std::isinf(roll.lower) && std::isinf(roll.upper) && std::isinf(roll.velocity));
  EXPECT_TRUE(roll.axis.isApprox(Vec3(0, 2, 1).normalized()));
  const Joint& slide = model.joints[joint_id(model, "slide")];
  EXPECT_EQ(slide.type, JointType::prismatic);
  EXPECT_TRUE(slide.axis.isApprox(Vec3(1, 1, 0).normalized()));
  // URDF rpy = Rz(yaw)·Ry(pitch)·Rx(roll).
  const Mat3 R = (Eigen::AngleAxisd(-0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY()) *
                  Eigen::AngleAxisd(0.1, Vec3::UnitX())).toRotationMatrix();
  EXPECT_TRUE(slide.origin.linear().isApprox(R, 1e-15));
  const Joint& mimic = model.joints[joint_id(model, "wrist_mimic")];
  EXPECT_EQ(mimic.mimic_of, joint_id(model, "shoulder"));
  EXPECT_EQ(mimic.mimic_multiplier, -0.7);
  EXPECT_EQ(mimic.mimic_offset, 0.15);
  EXPECT_EQ(model.control_index[joint_id(model, "wrist_mimic")], model.control_index[joint_id(model, "shoulder")]);
  EXPECT_EQ(controlled_names(model),
            (std::vector<std::string>{"slide", "shoulder", "roll", "telescope", "wrist_joint", "side_joint"}));
}

TEST(UrdfLoader, MissingFileNamesTheFile) {
  const std::string path = data_file("does_not_exist.urdf");
  const std::string message = input_error([&] { load_urdf(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
}

TEST(UrdfLoader, UnparsableFileNamesTheFile) {
  const std::string path = data_file("broken.urdf");
  const std::string message = input_error([&] { load_urdf(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not a valid URDF"), std::string::npos) << message;
}

TEST(UrdfLoader, FloatingJointNamesTheJoint) {
  const std::string path = data_file("floating.urdf");
  const std::string message = input_error([&] { load_urdf(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("free_base"), std::string::npos) << message;
  EXPECT_NE(message.find("floating"), std::string::npos) << message;
}

TEST(UrdfLoader, RevoluteJointWithoutLimitsNamesTheJoint) {
  const std::string path = data_file("no_limits.urdf");
  const std::string message = input_error([&] { load_urdf(path); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("elbow"), std::string::npos) << message;
}

TEST(UrdfLoader, BadMimicNamesTheJoint) {
  const std::string urdf = R"(<robot name="m"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="continuous"><parent link="a"/><child link="b"/></joint>
    <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><mimic joint="nope"/></joint></robot>)";
  const std::string message = input_error([&] { load_urdf_string(urdf, "mimic.urdf"); });
  EXPECT_NE(message.find("mimic.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("j2"), std::string::npos) << message;
  EXPECT_NE(message.find("nope"), std::string::npos) << message;
}

TEST(UrdfLoader, PlanarJointIsRejected) {
  const std::string urdf = R"(<robot name="p"><link name="a"/><link name="b"/>
    <joint name="table" type="planar"><parent link="a"/><child link="b"/></joint></robot>)";
  const std::string message = input_error([&] { load_urdf_string(urdf, "planar.urdf"); });
  EXPECT_NE(message.find("planar.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("table"), std::string::npos) << message;
}

}  // namespace
}  // namespace fling
