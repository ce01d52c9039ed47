// SPDX-License-Identifier: MIT
#include "fling/scene/refined_scene.hpp"

#include <cassert>

namespace fling {
namespace {

void scale_step(StepSpec& when, int factor) {
  if (when.kind == StepSpec::Kind::step) when.step *= factor;
}

}  // namespace

SceneSpec refined_spec(const SceneSpec& spec, int factor) {
  assert(factor >= 1);
  SceneSpec fine = spec;
  fine.time_step = spec.time_step / factor;
  fine.steps = spec.steps * factor;
  if (fine.objective) {
    for (TargetSpec& t : fine.objective->targets) scale_step(t.when, factor);
    for (VelocitySpec& v : fine.objective->velocities) scale_step(v.when, factor);
    for (PlacementSpec& p : fine.objective->placements) scale_step(p.when, factor);
  }
  return fine;
}

MatX refined_controls(const Scene& scene, const MatX& controls, int factor) {
  assert(factor >= 1);
  const auto knot = [&](Eigen::Index k) -> VecX {  // k = 0: before t = 0; k ≥ 1: u_{k−1}, at t = k·h
    return k == 0 ? scene.initial_controls : VecX(controls.row(k - 1).transpose());
  };
  MatX fine(controls.rows() * factor, controls.cols());
  for (Eigen::Index j = 0; j < fine.rows(); ++j) {
    const Eigen::Index k = (j + 1) / factor;  // the knot at or before t = (j + 1)h/factor
    const double r = static_cast<double>((j + 1) % factor) / factor;
    const VecX u = r == 0.0 ? knot(k) : VecX((1.0 - r) * knot(k) + r * knot(k + 1));
    fine.row(j) = u.transpose();
  }
  return fine;
}

}  // namespace fling
