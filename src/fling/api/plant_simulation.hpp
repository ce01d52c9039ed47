// SPDX-License-Identifier: MIT
#pragma once
/// The plant's motion one step at a time (execute_plan, closed_loop): the plant scene's implicit steps at its
/// own h, each from the anchors the robot's joints give, and the plant's disturbances. A push (ImpulseSpec)
/// at t_j changes the pushed nodes' velocity by Δv = J / Σm: the steps after it see the states before t_j
/// shifted by −(t_j − t)·Δv, which raises every BDF velocity stencil at t_j by Δv and leaves the
/// accelerations as they were (Σ c_l = Σ l c_l = 0).
#include <string>
#include <vector>

#include "fling/scene/plant_spec.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

/// A push resolved on the plant's grid: at step `step` (t = step·h), Δv on `nodes`.
struct ResolvedImpulse {
  int step = 0;
  std::vector<int> nodes;
  Vec3 velocity_change = Vec3::Zero();  ///< m/s
};

/// The disturbances on the plant scene's grid. InputError naming the plant file and the field for a time off
/// the grid or outside (0, n·h), or a selection the mesh does not have.
std::vector<ResolvedImpulse> resolve_disturbances(const Scene& plant_scene, const PlantSpec& spec);

class PlantSimulation {
 public:
  PlantSimulation(const Scene& plant_scene, std::vector<ResolvedImpulse> impulses);

  /// One step x_j → x_{j+1} with the anchors at t_{j+1}; false (and failure() says why) when it fails.
  bool step(const VecX& anchors);
  int steps_done() const { return static_cast<int>(states_.size()) - 1; }
  double time() const { return steps_done() * h_; }
  /// x_0 … x_j: where the object is (pushes do not move it, they change its velocity).
  const std::vector<VecX>& states() const { return states_; }
  /// x_k for any k ≤ j (before 0: at rest at x_0).
  const VecX& state(int k) const { return states_[static_cast<size_t>(k < 0 ? 0 : k)]; }
  const std::string& failure() const { return failure_; }

 private:
  const Scene& scene_;
  std::vector<ResolvedImpulse> impulses_;
  double h_;
  std::vector<VecX> states_;
  std::vector<VecX> window_;  ///< x_j, x_{j−1}, … as the next step reads them (with the pushes' shifts)
  VecX previous_anchors_;
  StepData data_;
  std::string failure_;
};

}  // namespace fling
