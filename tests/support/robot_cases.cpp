// SPDX-License-Identifier: MIT
#include "support/robot_cases.hpp"

#include <cmath>
#include <numbers>

#include "fling/robot/urdf_loader.hpp"
#include "support/random.hpp"

namespace fling::testing {

std::string yumi_urdf() { return std::string(FLING_SOURCE_DIR) + "/robots/yumi/yumi.urdf"; }
std::string planar3_urdf() { return std::string(FLING_SOURCE_DIR) + "/robots/planar3/planar3.urdf"; }
std::string mixed_urdf() { return std::string(FLING_SOURCE_DIR) + "/tests/robot/data/mixed.urdf"; }

std::vector<std::string> yumi_arm_joints(const std::string& side) {
  std::vector<std::string> names;
  for (int k : {1, 2, 7, 3, 4, 5, 6}) names.push_back("yumi_joint_" + std::to_string(k) + "_" + side);
  return names;
}

RobotModel yumi_with_controlled_arms(const std::string& sides) {
  RobotModel model = load_urdf(yumi_urdf());
  std::vector<std::string> names;
  for (char side : sides) {
    const std::vector<std::string> arm = yumi_arm_joints(std::string(1, side));
    names.insert(names.end(), arm.begin(), arm.end());
  }
  set_controlled_joints(model, names);
  return model;
}

std::vector<KinematicsCase> all_kinematics_cases() {
  std::vector<KinematicsCase> cases;
  auto add = [&](const std::string& name, const std::shared_ptr<const RobotModel>& model,
                 const std::vector<std::string>& links) {
    for (const std::string& link : links) cases.push_back({name + "_" + link, model, link});
  };

  for (const std::string side : {"l", "r"}) {
    auto arm = std::make_shared<RobotModel>(yumi_with_controlled_arms(side));
    set_fixed_position(*arm, "gripper_" + side + "_joint", 0.012);  // a partly open gripper
    add("yumi_arm_" + side, arm,
        {"yumi_tcp_" + side, "yumi_link_2_" + side, "yumi_link_4_" + side, "yumi_link_7_" + side,
         "gripper_" + side + "_finger_l", "yumi_body"});
  }
  add("yumi_both", std::make_shared<RobotModel>(yumi_with_controlled_arms("lr")), {"yumi_tcp_l", "yumi_tcp_r"});
  // The default control vector: both arms and the finger joints (the *_joint_m fingers follow as mimics).
  add("yumi_all", std::make_shared<RobotModel>(load_urdf(yumi_urdf())),
      {"gripper_l_finger_l", "gripper_r_finger_r", "yumi_tcp_r"});

  add("planar3", std::make_shared<RobotModel>(load_urdf(planar3_urdf())), {"tool", "link_2"});

  auto mixed = std::make_shared<RobotModel>(load_urdf(mixed_urdf()));
  add("mixed", mixed, {"hand", "extend", "side_tip", "bracket"});
  auto shuffled = std::make_shared<RobotModel>(load_urdf(mixed_urdf()));
  set_controlled_joints(*shuffled, {"wrist_joint", "side_joint", "shoulder", "slide"});  // roll, telescope fixed
  set_fixed_position(*shuffled, "roll", 2.5);
  set_fixed_position(*shuffled, "telescope", 0.1);
  add("mixed_shuffled", shuffled, {"hand", "side_tip"});
  return cases;
}

VecX random_configuration(const RobotModel& model, double margin) {
  const ControlLimits limits = controlled_limits(model);
  VecX u(model.num_controlled());
  for (int c = 0; c < u.size(); ++c) {
    double lo = std::isfinite(limits.lower[c]) ? limits.lower[c] : -std::numbers::pi;
    double hi = std::isfinite(limits.upper[c]) ? limits.upper[c] : std::numbers::pi;
    const double shrink = margin * (hi - lo);
    u[c] = uniform(lo + shrink, hi - shrink);
  }
  return u;
}

}  // namespace fling::testing
