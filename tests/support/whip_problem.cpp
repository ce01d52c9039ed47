// SPDX-License-Identifier: MIT
#include "support/whip_problem.hpp"

#include "fling/opt/terms/joint_acceleration_term.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "support/robot_systems.hpp"

namespace fling::testing {

Problem whip_problem(const BdfScheme& scheme, int steps) {
  const CarriedSystem rod = yumi_hanging_rod();
  Problem p;
  p.model = std::make_shared<const StepModel>(rod.system, scheme, 0.025);
  p.points = rod.points;
  p.initial_history = history_at_rest(rod.x0, scheme);
  p.initial_controls = rod.u0;
  p.num_steps = steps;
  const std::vector<int> tip = hanging_rod_tip(rod);
  Vec3 start = Vec3::Zero();
  for (int j : tip) start += rod.x0.segment<3>(3 * j) / static_cast<double>(tip.size());
  p.terms.push_back(std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean(tip, steps, start + Vec3(0.03, 0, 0.01), 1e3)));
  p.term_names.push_back("hit");
  p.terms.push_back(std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::towards(tip, steps, Vec3(0.3, 0, 0), 1.0)));
  p.term_names.push_back("tip_speed");
  for (int k = 0; k < steps; ++k) {
    p.terms.push_back(std::make_shared<JointAccelerationTerm>(k, 1e-4));
    p.term_names.push_back("joint_acceleration");
  }
  return p;
}

}  // namespace fling::testing
