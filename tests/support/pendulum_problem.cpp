// SPDX-License-Identifier: MIT
#include "support/pendulum_problem.hpp"

#include "support/robot_systems.hpp"
#include "support/test_objective_terms.hpp"

namespace fling::testing {

Problem pendulum_problem(int steps, const Vec3& target_offset, double smoothing, std::vector<VecX>* reference,
                         double cable_transition) {
  const CarriedSystem c = yumi_tcp_pendulum(cable_transition);
  Problem p = carried_problem(c, BdfScheme::bdf2(), 0.02, steps);
  // Where the bob is at the end when the arm holds still, plus the offset: a target the arm can reach.
  const Trajectory still = simulate(p, hold_controls(p), false);
  if (reference) *reference = still.states;
  p.terms.push_back(test_node_term(0, steps, still.states.back().head<3>() + target_offset, 1e3, 0.0));
  for (int k = 0; k < steps; ++k) p.terms.push_back(test_control_term(k, 0, smoothing, 0.0));
  return p;
}

MatX hold_controls(const Problem& p) {
  MatX U(p.num_steps, p.num_controls());
  for (int k = 0; k < p.num_steps; ++k) U.row(k) = p.initial_controls.transpose();
  return U;
}

}  // namespace fling::testing
