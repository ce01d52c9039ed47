// SPDX-License-Identifier: MIT
#pragma once
/// Small objective terms for testing the trajectory derivatives independently of the real terms: a
/// node at a point at step k, a node's backward-difference velocity along a direction, and a control
/// smoothness term that reads the fixed u_{−1}.
#include <memory>
#include <vector>

#include "fling/opt/objective_term.hpp"

namespace fling::testing {

/// w/2 ‖x_k[node] − p‖² + c·(x_k[node]_z)³ (the cubic gives a non-constant Hessian).
std::shared_ptr<const ObjectiveTerm> test_node_term(int node, int step, const Vec3& p, double w, double c);
/// w · d · (x_k[node] − x_{k−1}[node]) / h.
std::shared_ptr<const ObjectiveTerm> test_velocity_term(int node, int step, const Vec3& d, double w);
/// w/2 ‖u_k − u_{k−1}‖² + m/2 · u_k[0] · x_{k+1}[node]_x (m: a mixed state–control term, indefinite).
std::shared_ptr<const ObjectiveTerm> test_control_term(int step, int node, double w, double m);

}  // namespace fling::testing
