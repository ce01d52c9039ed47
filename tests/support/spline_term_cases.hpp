// SPDX-License-Identifier: MIT
#pragma once
/// The factory of every spline term (opt/spline/) in configurations worth testing: horizons that are and
/// are not a multiple of the knot spacing, joints inside and beyond their position and velocity limits,
/// continuous joints, the C¹ and the C³ penalty. Registering a case here is all it takes to get it
/// finite-difference tested (tests/opt/spline/spline_terms_test.cpp).
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "fling/opt/spline/spline_term.hpp"

namespace fling::testing {

struct SplineTermCase {
  std::string name;
  std::shared_ptr<const SplineTerm> term;
  MatX knots;  ///< m × n_c, where the derivatives are checked
  int num_controls = 0;
};
inline void PrintTo(const SplineTermCase& c, std::ostream* os) { *os << c.name; }

std::vector<SplineTermCase> all_spline_term_cases();

}  // namespace fling::testing
