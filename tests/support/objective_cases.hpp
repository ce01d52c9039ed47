// SPDX-License-Identifier: MIT
#pragma once
/// The factory of every objective term in configurations worth testing (random trajectories of a few
/// nodes, n_c = 3 and 7, steps that read the fixed x_0 and u_{−1}, joints inside and outside their limits).
/// Registering a case here is all it takes to get it finite-difference tested.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fling/opt/objective_term.hpp"

namespace fling::testing {

/// An owned trajectory (what TrajectoryRef points into).
struct TrajectoryStore {
  std::vector<VecX> states;  ///< x_0 … x_n, each 3·#nodes
  VecX state_before_start;   ///< x_{−1}
  MatX controls;             ///< n × n_c
  VecX initial_controls;     ///< u_{−1}
  double time_step = 0.05;

  TrajectoryRef ref() const { return {&states, &state_before_start, &controls, &initial_controls, time_step}; }
  int num_steps() const { return static_cast<int>(controls.rows()); }
};

/// A random trajectory: n steps, #nodes nodes in [−1, 1]³, controls in [−1, 1]. x_{−1} ≠ x_0 (not at
/// rest), so that reading it by mistake shows.
TrajectoryStore random_trajectory(int num_steps, int num_nodes, int num_controls, unsigned seed);

struct ObjectiveCase {
  std::string name;
  std::shared_ptr<const ObjectiveTerm> term;
  std::shared_ptr<const TrajectoryStore> trajectory;
  double fd_step = 1e-6;
};

/// gtest prints the case by name.
inline void PrintTo(const ObjectiveCase& c, std::ostream* os) { *os << c.name; }

std::vector<ObjectiveCase> all_objective_cases();

/// The stencil's variables of `t` stacked in stencil order, z = [x_{s_1}; …; u_{c_1}; …].
VecX gather(const Stencil& s, const TrajectoryStore& t);
/// `t` with the stencil's variables replaced by z (the inverse of gather).
TrajectoryStore scatter(const Stencil& s, const TrajectoryStore& t, const VecX& z);
/// The term's Hessian as a dense matrix (triplets summed), size of z.
MatX dense_hessian(const ObjectiveTerm& term, const TrajectoryStore& t);

}  // namespace fling::testing
