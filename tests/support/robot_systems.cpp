// SPDX-License-Identifier: MIT
#include "support/robot_systems.hpp"

#include <algorithm>

#include "fling/mesh/box_mesh.hpp"
#include "fling/physics/viscous_damping.hpp"
#include "fling/physics/cable_energy.hpp"
#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/sim/rollout.hpp"
#include "support/robot_cases.hpp"
#include "support/systems.hpp"

namespace fling::testing {

Problem carried_problem(const CarriedSystem& c, const BdfScheme& scheme, double h, int steps) {
  Problem p;
  p.model = std::make_shared<const StepModel>(c.system, scheme, h);
  p.points = c.points;
  p.initial_history = history_at_rest(c.x0, scheme);
  p.initial_controls = c.u0;
  p.num_steps = steps;
  return p;
}
namespace {

const Vec3 kGravity(0, 0, -9.81);

/// The YuMi with its left arm controlled, its gripper partly open, and the forward kinematics at u0.
struct LeftArm {
  std::shared_ptr<RobotModel> model = std::make_shared<RobotModel>(yumi_with_controlled_arms("l"));
  VecX u0;
  RobotData data;
  int tcp = -1;

  LeftArm() {
    set_fixed_position(*model, "gripper_l_joint", 0.012);
    u0 = neutral_configuration(*model);
    data = RobotData(*model);
    forward_kinematics(*model, u0, data);
    tcp = link_id(*model, "yumi_tcp_l");
  }
};

}  // namespace

CarriedSystem yumi_gripped_bar() {
  const LeftArm arm;
  const Vec3 size(0.2, 0.03, 0.03);
  const Vec3 centre = link_frame(arm.data, arm.tcp).translation();
  const TetMesh mesh = box_mesh(5, 2, 2, size, centre - 0.5 * size);
  ElasticBodySpec spec;
  spec.gravity = kGravity;
  MechanicalSystem system = elastic_body(mesh, spec);

  // Both end faces of the bar: the nodes at min x and at max x.
  std::vector<int> gripped;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (mesh.rest(i, 0) < centre.x() - 0.49 * size.x() || mesh.rest(i, 0) > centre.x() + 0.49 * size.x())
      gripped.push_back(i);
  std::vector<Vec3> world;
  std::vector<Coupling> couplings;
  for (size_t j = 0; j < gripped.size(); ++j) {
    world.push_back(mesh.rest.row(gripped[j]).transpose());
    couplings.push_back({gripped[j], static_cast<int>(j), 1e4});
  }
  system.terms.push_back(std::make_shared<CouplingEnergy>(couplings));
  system.num_anchors = static_cast<int>(gripped.size());

  auto points = std::make_shared<const RobotPoints>(arm.model, attach_points(*arm.model, arm.data, arm.tcp, world));
  return {"yumi_gripped_bar", std::move(system), points, arm.u0, flatten(mesh.rest), mesh};
}

CarriedSystem yumi_tcp_pendulum(double cable_transition) {
  const LeftArm arm;
  const double mass = 0.1, length = 0.3, stiffness = 1e3;
  MechanicalSystem system;
  system.node_mass = VecX::Constant(1, mass);
  system.num_anchors = 1;
  system.terms.push_back(std::make_shared<GravityEnergy>(system.node_mass, kGravity));
  system.terms.push_back(std::make_shared<CableEnergy>(std::vector<Cable>{{0, 0, length, stiffness, cable_transition}}));

  const Vec3 tcp = link_frame(arm.data, arm.tcp).translation();
  // Hanging at rest: stretched by m g / k below the TCP, slightly off the vertical so it swings in 3-D.
  const Vec3 down = Vec3(0.1, -0.05, -1.0).normalized();
  VecX x0 = tcp + (length + mass * kGravity.norm() / stiffness) * down;
  auto points = std::make_shared<const RobotPoints>(arm.model, std::vector<RobotPoint>{{arm.tcp, Vec3::Zero()}});
  return {"yumi_tcp_pendulum", std::move(system), points, arm.u0, x0, TetMesh{}};
}

CarriedSystem yumi_hanging_rod() {
  const LeftArm arm;
  const Vec3 size(0.02, 0.02, 0.2);
  const Vec3 tcp = link_frame(arm.data, arm.tcp).translation();
  const Vec3 origin = tcp - Vec3(0.5 * size.x(), 0.5 * size.y(), size.z());  // top face centred on the TCP
  const TetMesh mesh = box_mesh(2, 2, 5, size, origin);
  ElasticBodySpec spec;
  spec.gravity = kGravity;
  MechanicalSystem system = elastic_body(mesh, spec);
  std::vector<Vec3> world;
  std::vector<Coupling> couplings;
  for (int i = 0; i < mesh.num_nodes(); ++i)
    if (mesh.rest(i, 2) > tcp.z() - 1e-9) {
      couplings.push_back({i, static_cast<int>(world.size()), 1e3});
      world.push_back(mesh.rest.row(i).transpose());
    }
  system.terms.push_back(std::make_shared<CouplingEnergy>(couplings));
  system.num_anchors = static_cast<int>(world.size());
  auto points = std::make_shared<const RobotPoints>(arm.model, attach_points(*arm.model, arm.data, arm.tcp, world));
  return {"yumi_hanging_rod", std::move(system), points, arm.u0, flatten(mesh.rest), mesh};
}

std::vector<int> hanging_rod_tip(const CarriedSystem& rod) {
  double bottom = rod.x0[2];
  for (Eigen::Index i = 0; i < rod.x0.size() / 3; ++i) bottom = std::min(bottom, rod.x0[3 * i + 2]);
  std::vector<int> tip;
  for (Eigen::Index i = 0; i < rod.x0.size() / 3; ++i)
    if (rod.x0[3 * i + 2] < bottom + 1e-9) tip.push_back(static_cast<int>(i));
  return tip;
}

Problem with_viscosity(const Problem& p, const TetMesh& mesh, double eta) {
  MechanicalSystem system = p.model->system();
  system.viscosity = std::make_shared<const ViscousDamping>(mesh, eta);
  Problem out = p;
  out.model = std::make_shared<const StepModel>(system, p.model->scheme(), p.model->time_step(), p.model->options());
  return out;
}

Problem with_strain_rate_viscosity(const Problem& p, const TetMesh& mesh, double eta) {
  MechanicalSystem system = p.model->system();
  system.strain_rate_damping = std::make_shared<const StrainRateDamping>(mesh, eta);
  Problem out = p;
  out.model = std::make_shared<const StepModel>(system, p.model->scheme(), p.model->time_step(), p.model->options());
  return out;
}

std::vector<CarriedSystem> all_carried_systems() { return {yumi_gripped_bar(), yumi_tcp_pendulum(), yumi_hanging_rod()}; }

}  // namespace fling::testing
