// SPDX-License-Identifier: MIT
#include "fling/sim/bdf.hpp"

#include "fling/core/error.hpp"

namespace fling {

BdfScheme BdfScheme::bdf1() { return {"bdf1", {1.0, -2.0, 1.0}}; }
BdfScheme BdfScheme::bdf2() { return {"bdf2", {2.0, -5.0, 4.0, -1.0}}; }

BdfScheme parse_bdf_scheme(const std::string& name, const std::string& field) {
  if (name == "bdf1") return BdfScheme::bdf1();
  if (name == "bdf2") return BdfScheme::bdf2();
  throw InputError("", field, name, "unknown integrator (bdf1, bdf2; explicit Euler is `fling simulate --explicit`)");
}

}  // namespace fling
