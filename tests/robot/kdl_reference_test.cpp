// SPDX-License-Identifier: MIT
// fling's kinematics against an independent implementation: KDL (orocos_kdl, URDF read by kdl_parser), on the
// YuMi at random configurations. Frames of every arm link, the TCP and the fingers; point Jacobians.
#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "fling/robot/kinematics.hpp"
#include "support/random.hpp"
#include "support/robot_cases.hpp"

namespace fling {
namespace {

constexpr int kConfigurations = 60;
constexpr double kPositionTolerance = 1e-10;  // m

// A KDL chain from the root to one link, with fling's joint index for each of its movable joints.
struct ReferenceChain {
  KDL::Chain chain;
  std::vector<int> joints;
};

ReferenceChain reference_chain(const KDL::Tree& tree, const RobotModel& model, const std::string& link) {
  ReferenceChain r;
  EXPECT_TRUE(tree.getChain(model.links[0], link, r.chain)) << link;
  for (unsigned s = 0; s < r.chain.getNrOfSegments(); ++s) {
    const KDL::Joint& joint = r.chain.getSegment(s).getJoint();
    if (joint.getType() != KDL::Joint::None) r.joints.push_back(joint_id(model, joint.getName()));
  }
  return r;
}

// KDL's joint array for fling's current configuration (mimic joints take the value fling computed).
KDL::JntArray reference_positions(const ReferenceChain& r, const RobotData& data) {
  KDL::JntArray q(r.chain.getNrOfJoints());
  for (std::size_t k = 0; k < r.joints.size(); ++k) q(k) = data.q[r.joints[k]];
  return q;
}

class KdlReference : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(kdl_parser::treeFromFile(testing::yumi_urdf(), tree));
    set_fixed_position(model, "gripper_l_joint", 0.017);
    set_fixed_position(model, "gripper_r_joint", 0.004);
  }
  KDL::Tree tree;
  RobotModel model = testing::yumi_with_controlled_arms("lr");
  RobotData data{model};
};

TEST_F(KdlReference, LinkFramesAndPointsAgree) {
  std::vector<std::string> links;
  for (const std::string side : {"l", "r"}) {
    for (int k = 1; k <= 7; ++k) links.push_back("yumi_link_" + std::to_string(k) + "_" + side);
    for (const char* l : {"gripper_%_base", "gripper_%_finger_l", "gripper_%_finger_r", "yumi_tcp_%"}) {
      std::string name = l;
      name.replace(name.find('%'), 1, side);
      links.push_back(name);
    }
  }
  double worst = 0.0;
  for (const std::string& link : links) {
    const ReferenceChain r = reference_chain(tree, model, link);
    KDL::ChainFkSolverPos_recursive fk(r.chain);
    const int id = link_id(model, link);
    for (int s = 0; s < kConfigurations; ++s) {
      forward_kinematics(model, testing::random_configuration(model, 0.0), data);
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(reference_positions(r, data), frame), 0);
      const Eigen::Isometry3d& ours = link_frame(data, id);
      const Vec3 l = testing::uniform_vector(3, -0.3, 0.3);
      const KDL::Vector theirs = frame * KDL::Vector(l.x(), l.y(), l.z());
      const double error = (point_position(model, data, id, l) - Vec3(theirs.x(), theirs.y(), theirs.z())).norm();
      worst = std::max(worst, error);
      EXPECT_LE(error, kPositionTolerance) << link << ", configuration " << s;
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(ours.translation()[i], frame.p(i), kPositionTolerance) << link;
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(ours.linear()(i, j), frame.M(i, j), 1e-12) << link;
      }
    }
  }
  std::cout << "largest point distance to KDL: " << worst << " m\n";
}

TEST_F(KdlReference, PointJacobiansAgree) {
  for (const std::string side : {"l", "r"}) {
    const std::vector<std::string> links{"yumi_tcp_" + side, "yumi_link_4_" + side, "yumi_link_6_" + side};
    for (const std::string& link : links) {
      const ReferenceChain r = reference_chain(tree, model, link);
      KDL::ChainJntToJacSolver solver(r.chain);
      const int id = link_id(model, link);
      for (int s = 0; s < kConfigurations; ++s) {
        forward_kinematics(model, testing::random_configuration(model, 0.0), data);
        const Vec3 l = testing::uniform_vector(3, -0.3, 0.3);
        KDL::Jacobian reference(r.chain.getNrOfJoints());
        ASSERT_GE(solver.JntToJac(reference_positions(r, data), reference), 0);
        // KDL refers the linear part to the link origin; move it to the point p = origin + R·l.
        const Vec3 offset = link_frame(data, id).linear() * l;
        reference.changeRefPoint(KDL::Vector(offset.x(), offset.y(), offset.z()));

        const Mat3X J = point_jacobian(model, data, id, l);
        MatX expected = MatX::Zero(3, model.num_controlled());
        for (std::size_t k = 0; k < r.joints.size(); ++k) {
          const int c = model.control_index[r.joints[k]];
          if (c >= 0) expected.col(c) = reference.data.block<3, 1>(0, k);
        }
        EXPECT_LE((J - expected).cwiseAbs().maxCoeff(), 1e-12) << link << ", configuration " << s;
      }
    }
  }
}

}  // namespace
}  // namespace fling
