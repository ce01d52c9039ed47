// SPDX-License-Identifier: MIT
#include "fling/scene/scene_spline.hpp"

#include <cassert>
#include <sstream>

#include "fling/core/error.hpp"

namespace fling {

ControlSpline scene_spline(const Scene& scene) {
  assert(scene.spec.solver.spline && scene.has_robot());
  const SplineSpec& s = *scene.spec.solver.spline;
  const std::string& file = scene.spec.file;
  std::ostringstream value;
  value.precision(12);
  value << s.knot_spacing;
  const double h = scene.spec.time_step;
  const double T = h * scene.spec.steps;
  FLING_CHECK(s.knot_spacing > 0, file, s.where, value.str(), "the knot spacing must be > 0 (s)");
  FLING_CHECK(s.knot_spacing >= h * (1 - 1e-9), file, s.where, value.str(),
              "the knot spacing must be at least the time step h = ", h,
              " s: a knot between two steps would be seen by no step's control");
  const ControlSpline spline(s.knot_spacing, T, scene.initial_controls);
  FLING_CHECK(spline.num_knots() >= kMinimumFreeKnots, file, s.where, value.str(), "the spline has ",
              spline.num_knots(), " knot intervals over the horizon T = ", T, " s but needs at least ",
              kMinimumFreeKnots, " (its first three control points are fixed by the start at rest): use a knot spacing of at most ",
              T / kMinimumFreeKnots, " s");
  return spline;
}

}  // namespace fling
