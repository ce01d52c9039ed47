// SPDX-License-Identifier: MIT
#include "fling/scene/scene_problem.hpp"

#include <algorithm>

#include "fling/core/error.hpp"
#include "fling/scene/scene_spline.hpp"

namespace fling {

Objective scene_objective(const Scene& scene) {
  FLING_CHECK(scene.spec.objective.has_value(), scene.spec.file, "/objective", "",
              "the scene has no objective to optimize (see docs/scenes.md)");
  return build_objective(*scene.spec.objective, scene);
}

Problem build_problem(const Scene& scene, const Objective& objective) {
  FLING_CHECK(scene.has_robot(), scene.spec.file, "/robot", "", "trajectory optimization needs a robot: its joint angles are the controls");
  FLING_CHECK(!objective.empty(), scene.spec.file, "/objective", "", "the objective has no terms");
  Problem p;
  p.model = scene.model;
  p.points = scene.robot_points;
  p.initial_history = scene.initial_history;
  p.initial_controls = scene.initial_controls;
  p.num_steps = scene.spec.steps;
  for (const auto& entry : objective.terms()) {
    p.terms.push_back(entry.term);
    p.term_names.push_back(entry.name);
  }
  if (scene.spec.solver.spline) {
    p.spline = std::make_shared<const ControlSpline>(scene_spline(scene));
    if (scene.spec.objective)
      for (auto& [name, term] : build_spline_terms(*scene.spec.objective, scene, *p.spline)) {
        p.spline_terms.push_back(term);
        p.spline_term_names.push_back(name);
      }
  }
  return p;
}

Problem build_remaining_problem(const Scene& scene, const MidMotionStart& start) {
  FLING_CHECK(scene.has_robot(), scene.spec.file, "/robot", "", "re-planning needs a robot: its joint angles are the controls");
  const Objective objective = build_objective(*scene.spec.objective, scene, start.step);
  Problem p;
  p.model = scene.model;
  p.points = scene.robot_points;
  p.initial_history = start.history;
  p.initial_controls = start.last_controls;
  p.control_before_start = start.controls_before;
  p.num_steps = scene.spec.steps - start.step;
  for (const auto& entry : objective.terms()) {
    p.terms.push_back(entry.term);
    p.term_names.push_back(entry.name);
  }
  return p;
}

std::vector<int> task_path_nodes(const Scene& scene) {
  if (!scene.spec.objective) return {};
  const ObjectiveSpec& o = *scene.spec.objective;
  if (!o.targets.empty()) return scene_nodes(scene, o.targets[0].nodes, o.targets[0].where);
  if (!o.velocities.empty()) return scene_nodes(scene, o.velocities[0].nodes, o.velocities[0].where);
  return {};
}

Vec3 mean_velocity(const std::vector<VecX>& states, const std::vector<int>& nodes, int k, const std::vector<double>& b,
                   double h) {
  Vec3 v = b[0] * mean_position(states[k], nodes);
  for (size_t l = 1; l < b.size(); ++l) v += b[l] * mean_position(states[std::max(k - static_cast<int>(l), 0)], nodes);
  return v / h;
}

std::vector<TaskMetric> task_metrics(const Scene& scene, const std::vector<VecX>& states, VelocityEstimate estimate) {
  std::vector<TaskMetric> out;
  if (!scene.spec.objective) return out;
  const ObjectiveSpec& o = *scene.spec.objective;
  const double h = scene.spec.time_step;
  const int n = static_cast<int>(states.size()) - 1;
  auto step_of = [&](const StepSpec& when) { return resolve_step(when, h, scene.spec.steps, scene.spec.file); };
  const std::vector<double> b = estimate == VelocityEstimate::scheme ? scene.spec.scheme.b : velocity_stencil(scene);
  for (const TargetSpec& t : o.targets) {
    const int k = step_of(t.when);
    if (k > n) continue;
    TaskMetric m{t.name, "target", k, k * h};
    m.distance = (mean_position(states[k], scene_nodes(scene, t.nodes, t.where)) - t.position).norm();
    out.push_back(m);
  }
  for (const VelocitySpec& v : o.velocities) {
    const int k = step_of(v.when);
    if (k > n) continue;
    const std::vector<int> nodes = scene_nodes(scene, v.nodes, v.where);
    const Vec3 velocity = mean_velocity(states, nodes, k, b, h);
    TaskMetric m{v.name, "velocity", k, k * h};
    m.speed = velocity.norm();
    if (v.maximize_along) m.speed_along = v.maximize_along->normalized().dot(velocity);
    out.push_back(m);
  }
  for (const PlacementSpec& p : o.placements) {
    const int k = step_of(p.when);
    if (k > n) continue;
    const std::vector<int> nodes = scene_nodes(scene, p.nodes, p.where);
    TaskMetric m{p.name, "placement", k, k * h};
    for (size_t j = 0; j < nodes.size() && j < p.positions.size(); ++j) {
      const double d = (states[k].segment<3>(3 * nodes[j]) - p.positions[j]).norm();
      m.distance += d / static_cast<double>(nodes.size());
      m.max_distance = std::max(m.max_distance, d);
    }
    out.push_back(m);
  }
  return out;
}

}  // namespace fling
