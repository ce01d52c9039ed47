// SPDX-License-Identifier: MIT
#include "fling/api/plant_simulation.hpp"

#include <cmath>
#include <cstdio>

#include "fling/core/error.hpp"

namespace fling {

std::vector<ResolvedImpulse> resolve_disturbances(const Scene& plant_scene, const PlantSpec& spec) {
  std::vector<ResolvedImpulse> out;
  const double h = plant_scene.spec.time_step;
  const int n = plant_scene.spec.steps;
  const VecX& mass = plant_scene.model->mass_diagonal();
  for (const ImpulseSpec& d : spec.disturbances) {
    const double steps = d.time / h;
    const double nearest = std::round(steps);
    FLING_CHECK(std::abs(steps - nearest) <= 1e-9 * std::max(1.0, steps), spec.file, d.where + "/time",
                std::to_string(d.time), "not on the plant's step grid: a multiple of its step h/refine = ", h, " s");
    FLING_CHECK(nearest >= 1 && nearest < n, spec.file, d.where + "/time", std::to_string(d.time),
                "must lie inside the motion, (0, ", n * h, ") s");
    ResolvedImpulse r;
    r.step = static_cast<int>(nearest);
    r.nodes = scene_nodes(plant_scene, d.nodes, d.where + "/nodes");
    double total = 0;
    for (int node : r.nodes) total += mass[3 * node];
    FLING_CHECK(total > 0, spec.file, d.where + "/nodes", "", "the selected nodes carry no mass");
    r.velocity_change = d.impulse / total;
    out.push_back(r);
  }
  return out;
}

PlantSimulation::PlantSimulation(const Scene& plant_scene, std::vector<ResolvedImpulse> impulses)
    : scene_(plant_scene),
      impulses_(std::move(impulses)),
      h_(plant_scene.spec.time_step),
      window_(plant_scene.initial_history),
      data_(*plant_scene.model) {
  window_.resize(static_cast<size_t>(plant_scene.model->scheme().history_size()), window_.back());
  states_.push_back(window_[0]);
}

bool PlantSimulation::step(const VecX& anchors) {
  const int j = steps_done();
  for (const ResolvedImpulse& p : impulses_) {
    if (p.step != j) continue;
    for (size_t l = 1; l < window_.size(); ++l)
      for (int node : p.nodes) window_[l].segment<3>(3 * node) -= static_cast<double>(l) * h_ * p.velocity_change;
  }
  std::vector<const VecX*> history(window_.size());
  for (size_t l = 0; l < window_.size(); ++l) history[l] = &window_[l];
  solve_step(*scene_.model, history, anchors, data_, false, nullptr, j > 0 ? &previous_anchors_ : nullptr);
  if (data_.status != StepStatus::converged) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "plant step %d (t = %.4g s): %s, |g| = %.3e N", j, (j + 1) * h_,
                  std::string(to_string(data_.status)).c_str(), data_.residual_norm);
    failure_ = buffer;
    return false;
  }
  previous_anchors_ = anchors;
  for (size_t l = window_.size() - 1; l > 0; --l) window_[l] = window_[l - 1];
  window_[0] = data_.x;
  states_.push_back(data_.x);
  return true;
}

}  // namespace fling
