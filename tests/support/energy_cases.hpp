// SPDX-License-Identifier: MIT
#pragma once
/// The factory of every energy term in configurations worth testing (generic, degenerate-but-valid, and the
/// switching regions of contact and cable). Registering a case here is all it takes to get it
/// finite-difference tested.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fling/physics/energy_term.hpp"

namespace fling::testing {

struct EnergyCase {
  std::string name;
  std::shared_ptr<const EnergyTerm> term;
  VecX x;        ///< evaluation point, #nodes·3
  VecX anchors;  ///< #anchors·3
  double fd_step = 1e-6;  ///< central-difference step: small against the case's smallest length scale
};

/// gtest prints the case by name.
inline void PrintTo(const EnergyCase& c, std::ostream* os) { *os << c.name; }

std::vector<EnergyCase> all_energy_cases();

/// The term's Hessian as a dense matrix, from its pattern and values.
MatX dense_hessian(const EnergyTerm& term, const VecX& x, const VecX& anchors, HessianMode mode);
/// The term's d/dε ∇²E(x + εv) as a dense matrix, placed by the Hessian's pattern.
MatX dense_hessian_directional(const EnergyTerm& term, const VecX& x, const VecX& anchors, const VecX& v);
/// The term's ∂(∇ₓE)/∂a as a dense (#x × #a) matrix.
MatX dense_anchor_jacobian(const EnergyTerm& term, const VecX& x, const VecX& anchors);

}  // namespace fling::testing
