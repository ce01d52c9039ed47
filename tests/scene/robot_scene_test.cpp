// SPDX-License-Identifier: MIT
// Scenes with a robot: the YuMi holds the rod; the gripped nodes are coupled to the gripper points that
// coincide with them at the initial pose; controls come from a joint-trajectory CSV; bad input is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <fstream>

#include "fling/core/error.hpp"
#include "fling/robot/kinematics.hpp"
#include "fling/scene/scene.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";
const std::string kYumi = std::string(FLING_SOURCE_DIR) + "/robots/yumi/yumi.urdf";

std::string write_temp(const std::string& name, const std::string& text) {
  // One folder per process: ctest runs tests in parallel processes that would race on shared files.
  const auto dir = std::filesystem::temp_directory_path() / ("fling_robot_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// A point mass hanging on a cable from the YuMi's left TCP, with `robot` as the robot block.
std::string pendulum_with(const std::string& robot, const std::string& extra = "") {
  return R"({"object": {"point_mass": {"mass": 0.045, "position": [0.1023, 0.1537, 0.0]}},
             "robot": )" + robot + R"(,
             "handles": [{"name": "g", "link": "yumi_tcp_l"}],
             "cables": [{"handle": "g", "anchor": [0.1023, 0.1537, 0.2396], "stiffness": 1000}],
             "initial_state": "rest")" + extra + "}";
}

std::string yumi_left(const std::string& init) {
  return R"({"urdf": ")" + kYumi + R"(", "arms": ["left"], "initial_configuration": )" + init + "}";
}

const std::string kHome = R"({"left": [0, -2.2689280275926285, 2.356194490192345, 0.5235987755982988, 0, 0.6981317007977318, 0]})";

std::string error_of(const std::string& text, const std::string& controls = "") {
  const std::string path = write_temp("bad.json", text);
  try {
    const Scene s = load_scene(path);
    bool held = false;
    scene_controls(s, controls, held);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotScene, YumiHoldsTheRodAtItsGripperPoints) {
  const Scene s = load_scene(kScenes + "yumi_rod_wave.json");
  ASSERT_TRUE(s.has_robot());
  EXPECT_EQ(s.robot->num_controlled(), 7);
  EXPECT_EQ(s.mesh.num_nodes(), 68);
  // At u0 every anchor coincides with its node's rest position (the gripper touches the node).
  const VecX a0 = s.anchors_for(s.initial_controls);
  const auto& held = s.node_sets.at("held_end");
  ASSERT_EQ(a0.size(), 3 * static_cast<Eigen::Index>(held.size()));
  for (size_t j = 0; j < held.size(); ++j)
    EXPECT_LT((a0.segment<3>(3 * j) - s.mesh.rest.row(held[j]).transpose()).norm(), 1e-12);
  // The controls follow the CSV at t_{i+1}; the anchors move rigidly with the TCP.
  bool hold = true;
  const MatX U = scene_controls(s, "", hold);
  EXPECT_FALSE(hold);
  ASSERT_EQ(U.rows(), 40);
  const std::vector<VecX> anchors = s.step_anchors(&U);
  RobotData data(*s.robot);
  forward_kinematics(*s.robot, U.row(19).transpose(), data);
  const Eigen::Isometry3d tcp = link_frame(data, link_id(*s.robot, "yumi_tcp_l"));
  for (size_t j = 0; j < s.anchor_points.size(); ++j)
    EXPECT_LT((anchors[19].segment<3>(3 * j) - tcp * s.anchor_points[j].local).norm(), 1e-12);
  const Trajectory traj = rollout(*s.model, s.initial_history, anchors);
  EXPECT_TRUE(traj.ok()) << traj.failure_message(s.spec.time_step);
}

TEST(RobotScene, PendulumOnTheTcpHoldsWhenNoControlsAreGiven) {
  const Scene s = load_scene(write_temp("pendulum.json", pendulum_with(yumi_left(kHome))));
  bool held = false;
  const MatX U = scene_controls(s, "", held);
  EXPECT_TRUE(held);
  EXPECT_LT((U.row(5).transpose() - s.initial_controls).norm(), 1e-15);
  EXPECT_LT((s.anchors_for(s.initial_controls) - Vec3(0.1023, 0.1537, 0.2396)).norm(), 1e-3);
}

struct BadRobotScene {
  std::string name, text, controls_csv, expected;
};
void PrintTo(const BadRobotScene& c, std::ostream* os) { *os << c.name; }
class RobotSceneErrors : public ::testing::TestWithParam<BadRobotScene> {};

TEST_P(RobotSceneErrors, AreNamed) {
  const BadRobotScene& c = GetParam();
  const std::string message = error_of(c.text, c.controls_csv);
  ASSERT_FALSE(message.empty()) << c.name;
  EXPECT_NE(message.find(c.expected), std::string::npos) << c.name << ": " << message;
}

std::string csv(const std::string& name, const std::string& text) { return write_temp(name + ".csv", text); }

INSTANTIATE_TEST_SUITE_P(
    All, RobotSceneErrors,
    ::testing::Values(
        BadRobotScene{"urdf_does_not_parse",
                      pendulum_with(R"({"urdf": ")" + write_temp("broken.urdf", "<robot name='x'><link") +
                                    R"(", "controlled_joints": ["a"], "initial_configuration": {"a": 0}})"),
                      "", "broken.urdf"},
        BadRobotScene{"missing_urdf",
                      pendulum_with(R"({"urdf": "/nonexistent/r.urdf", "controlled_joints": ["a"], "initial_configuration": {"a": 0}})"),
                      "", "/robot/urdf = /nonexistent/r.urdf: URDF file not found"},
        BadRobotScene{"unknown_controlled_joint",
                      pendulum_with(R"({"urdf": ")" + kYumi + R"(", "controlled_joints": ["yumi_joint_9_l"], "initial_configuration": {"yumi_joint_9_l": 0}})"),
                      "", "yumi_joint_9_l"},
        BadRobotScene{"outside_limits", pendulum_with(yumi_left(R"({"left": [0, 1.5, 0, 0, 0, 0, 0]})")), "",
                      "/robot/initial_configuration/yumi_joint_2_l = 1.500000: outside the joint's limits"},
        BadRobotScene{"wrong_number_of_values", pendulum_with(yumi_left(R"({"left": [0, 0, 0]})")), "",
                      "arm \"left\" has 7 joints, got 3 values"},
        BadRobotScene{"unknown_arm",
                      pendulum_with(R"({"urdf": ")" + kYumi + R"(", "arms": ["middle"], "initial_configuration": {}})"),
                      "", "no such arm"},
        BadRobotScene{"missing_initial_value",
                      pendulum_with(R"({"urdf": ")" + kYumi + R"(", "controlled_joints": ["yumi_joint_1_l", "yumi_joint_2_l"], "initial_configuration": {"yumi_joint_1_l": 0}})"),
                      "", "no initial value for the controlled joint(s) yumi_joint_2_l"},
        BadRobotScene{"unknown_link",
                      "{\"object\": {\"point_mass\": {\"mass\": 1, \"position\": [0, 0, 0]}}, \"robot\": " + yumi_left(kHome) +
                          ", \"handles\": [{\"name\": \"g\", \"link\": \"yumi_hand\"}], \"initial_state\": \"rest\"}",
                      "", "/handles/0/link = yumi_hand"},
        BadRobotScene{"csv_missing_joint", pendulum_with(yumi_left(kHome)),
                      csv("missing_joint", "time,yumi_joint_1_l\n0,0\n1,0\n"), "no column for the controlled joint yumi_joint_2_l"},
        BadRobotScene{"csv_too_short", pendulum_with(yumi_left(kHome)),
                      csv("too_short", "time,yumi_joint_1_l,yumi_joint_2_l,yumi_joint_7_l,yumi_joint_3_l,yumi_joint_4_l,yumi_joint_5_l,"
                          "yumi_joint_6_l\n0.025,0,-2.2,2.3,0.5,0,0.7,0\n0.5,0,-2.2,2.3,0.5,0,0.7,0\n"),
                      "outside the joint trajectory's time range"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace fling
