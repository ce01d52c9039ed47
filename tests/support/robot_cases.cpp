// SPDX-License-Identifier: MIT
#include "support/robot_cases.hpp"

#include <cmath>
#include <numbers>

#include "fling/robot/kinematics.hpp"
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

std::vector<Vec3> point_cloud(const Vec3& centre, double radius) {
  const Mat3 R = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Vec3> cloud = {centre};
  for (int d = 0; d < 3; ++d)
    for (double sign : {-1.0, 1.0}) cloud.push_back(centre + sign * radius * R.col(d));
  return cloud;
}

std::vector<RobotPointsCase> all_robot_points_cases() {
  std::vector<RobotPointsCase> cases;
  // Points attached at a configuration u0 (neutral), then evaluated anywhere.
  auto carried = [](const std::shared_ptr<const RobotModel>& model,
                    const std::vector<std::pair<std::string, std::vector<Vec3>>>& link_offsets) {
    RobotData data(*model);
    forward_kinematics(*model, neutral_configuration(*model), data);
    std::vector<RobotPoint> points;
    for (const auto& [link_name, offsets] : link_offsets) {
      const int link = link_id(*model, link_name);
      std::vector<Vec3> world;
      for (const Vec3& o : offsets) world.push_back(link_frame(data, link) * o);
      const std::vector<RobotPoint> attached = attach_points(*model, data, link, world);
      points.insert(points.end(), attached.begin(), attached.end());
    }
    return std::make_shared<const RobotPoints>(model, points);
  };

  auto yumi = std::make_shared<RobotModel>(yumi_with_controlled_arms("l"));
  set_fixed_position(*yumi, "gripper_l_joint", 0.012);
  cases.push_back({"yumi_left_gripper", carried(yumi, {{"yumi_tcp_l", point_cloud(Vec3::Zero(), 0.03)},
                                                       {"gripper_l_finger_l", {Vec3(0.004, 0.0, 0.02)}},
                                                       {"yumi_link_4_l", {Vec3(0.05, -0.02, 0.01)}},
                                                       {"yumi_body", {Vec3(0.1, 0.0, 0.3)}}})});
  cases.push_back({"yumi_left_tcp_only", carried(yumi, {{"yumi_tcp_l", {Vec3::Zero()}}})});

  auto planar3 = std::make_shared<const RobotModel>(load_urdf(planar3_urdf()));
  cases.push_back({"planar3", carried(planar3, {{"tool", point_cloud(Vec3(0.02, 0.0, 0.0), 0.05)},
                                                {"link_2", {Vec3(0.1, 0.02, -0.01)}}})});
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
