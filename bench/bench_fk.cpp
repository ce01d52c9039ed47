// SPDX-License-Identifier: MIT
// Cost per call of the robot kinematics on one YuMi arm (7 controlled joints, TCP point): forward
// kinematics of the whole tree, the point Jacobian, the Hessian contraction, and all three together.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "fling/robot/kinematics.hpp"
#include "fling/robot/urdf_loader.hpp"

namespace {

struct YumiArm {
  fling::RobotModel model;
  int tcp = -1;
  std::vector<fling::VecX> configurations;  // cycled through, so each call sees a new u

  YumiArm() : model(fling::load_urdf(std::string(FLING_SOURCE_DIR) + "/robots/yumi/yumi.urdf")) {
    fling::set_controlled_joints(model, {"yumi_joint_1_l", "yumi_joint_2_l", "yumi_joint_7_l", "yumi_joint_3_l",
                                         "yumi_joint_4_l", "yumi_joint_5_l", "yumi_joint_6_l"});
    tcp = fling::link_id(model, "yumi_tcp_l");
    const fling::ControlLimits limits = fling::controlled_limits(model);
    std::mt19937 rng(7);
    for (int s = 0; s < 64; ++s) {
      fling::VecX u(7);
      for (int c = 0; c < 7; ++c) u[c] = std::uniform_real_distribution<double>(limits.lower[c], limits.upper[c])(rng);
      configurations.push_back(u);
    }
  }
  const fling::VecX& u(std::size_t i) const { return configurations[i % configurations.size()]; }
};

const YumiArm& arm() {
  static const YumiArm instance;
  return instance;
}

const fling::Vec3 kPoint(0.01, -0.02, 0.03);  // a point near the TCP, TCP frame (m)
const fling::Vec3 kWeight(0.3, -1.2, 0.7);

void BM_ForwardKinematics(benchmark::State& state) {
  const YumiArm& a = arm();
  fling::RobotData data(a.model);
  std::size_t i = 0;
  for (auto _ : state) {
    fling::forward_kinematics(a.model, a.u(i++), data);
    benchmark::DoNotOptimize(data.link_frames[a.tcp]);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_PointJacobian(benchmark::State& state) {
  const YumiArm& a = arm();
  fling::RobotData data(a.model);
  fling::forward_kinematics(a.model, a.u(0), data);
  fling::Mat3X J(3, 7);
  for (auto _ : state) {
    fling::point_jacobian(a.model, data, a.tcp, kPoint, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_PointJacobian);

void BM_PointHessianContract(benchmark::State& state) {
  const YumiArm& a = arm();
  fling::RobotData data(a.model);
  fling::forward_kinematics(a.model, a.u(0), data);
  fling::MatX H(7, 7);
  for (auto _ : state) {
    fling::point_hessian_contract(a.model, data, a.tcp, kPoint, kWeight, H);
    benchmark::DoNotOptimize(H.data());
  }
}
BENCHMARK(BM_PointHessianContract);

void BM_FkJacobianHessianContract(benchmark::State& state) {
  const YumiArm& a = arm();
  fling::RobotData data(a.model);
  fling::Mat3X J(3, 7);
  fling::MatX H(7, 7);
  std::size_t i = 0;
  for (auto _ : state) {
    fling::forward_kinematics(a.model, a.u(i++), data);
    const fling::Vec3 p = fling::point_position(a.model, data, a.tcp, kPoint);
    fling::point_jacobian(a.model, data, a.tcp, kPoint, J);
    fling::point_hessian_contract(a.model, data, a.tcp, kPoint, kWeight, H);
    benchmark::DoNotOptimize(p.data());
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(H.data());
  }
}
BENCHMARK(BM_FkJacobianHessianContract);

}  // namespace

BENCHMARK_MAIN();
