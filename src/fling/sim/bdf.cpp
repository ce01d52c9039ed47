// SPDX-License-Identifier: MIT
#include "fling/sim/bdf.hpp"

#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

BdfScheme BdfScheme::bdf1() { return {"bdf1", {1.0, -2.0, 1.0}, {1.0, -1.0}}; }
BdfScheme BdfScheme::bdf2() { return {"bdf2", {2.0, -5.0, 4.0, -1.0}, {1.5, -2.0, 0.5}}; }

BdfScheme BdfScheme::with_damping(double zeta, double h) const {
  FLING_CHECK(zeta >= 0 && std::isfinite(zeta), "", "integrator/damping", std::to_string(zeta),
              "must be a finite number >= 0 (1/s)");
  FLING_CHECK(damping == 0.0, "", "integrator/damping", std::to_string(zeta), "the scheme is already damped");
  BdfScheme damped = *this;
  for (size_t j = 0; j < b.size(); ++j) damped.c[j] += zeta * h * b[j];
  damped.damping = zeta;
  return damped;
}

BdfScheme parse_bdf_scheme(const std::string& name, const std::string& field) {
  if (name == "bdf1") return BdfScheme::bdf1();
  if (name == "bdf2") return BdfScheme::bdf2();
  throw InputError("", field, name, "unknown integrator (bdf1, bdf2; explicit Euler is `fling simulate --explicit`)");
}

}  // namespace fling
