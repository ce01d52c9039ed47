// SPDX-License-Identifier: MIT
#include "fling/scene/objective_spec.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fling/core/error.hpp"
#include "fling/opt/terms/joint_acceleration_term.hpp"
#include "fling/opt/terms/joint_limit_term.hpp"
#include "fling/opt/terms/joint_velocity_term.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "fling/opt/spline/spline_joint_limit_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "fling/scene/scene.hpp"

namespace fling {
namespace {

std::string show_number(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::vector<int> nodes_of(const Scene& scene, const NodeSelector& sel, const std::string& where) {
  try {
    return select_nodes(scene.mesh, sel, scene.node_sets, where + "/nodes");
  } catch (const InputError& e) {
    throw e.located(scene.spec.file);
  }
}

/// Requires a robot for a joint term at `where`.
void require_robot(const Scene& scene, const std::string& where) {
  FLING_CHECK(scene.has_robot(), scene.spec.file, where, "", "joint terms need a \"robot\" (the controls are its joints)");
}

/// A margin of at least half a bounded joint's range leaves no room: InputError.
void check_joint_limit_margin(const JointLimitSpec& l, const Scene& scene) {
  const ControlLimits limits = controlled_limits(*scene.robot);
  const std::vector<std::string> names = controlled_names(*scene.robot);
  for (int c = 0; c < limits.lower.size(); ++c) {
    if (!std::isfinite(limits.lower[c]) || !std::isfinite(limits.upper[c])) continue;
    FLING_CHECK(2 * l.margin < limits.upper[c] - limits.lower[c], scene.spec.file, l.where + "/margin",
                show_number(l.margin), "at least half the range of joint ", names[c], " [", limits.lower[c], ", ",
                limits.upper[c], "]");
  }
}

}  // namespace

int resolve_step(const StepSpec& when, double time_step, int num_steps, const std::string& file) {
  int k = num_steps;
  if (when.kind == StepSpec::Kind::step) {
    k = when.step;
  } else if (when.kind == StepSpec::Kind::time) {
    const double steps = when.time / time_step;
    const double nearest = std::round(steps);
    FLING_CHECK(std::abs(steps - nearest) <= 1e-9 * std::max(1.0, std::abs(steps)), file, when.where,
                show_number(when.time), "not on the step grid: a multiple of the time step h = ", time_step, " s");
    FLING_CHECK(std::abs(nearest) <= num_steps + 1.0, file, when.where, show_number(when.time),
                "beyond the last step's time n·h = ", num_steps * time_step, " s");
    k = static_cast<int>(nearest);
  }
  const std::string value = when.kind == StepSpec::Kind::time ? show_number(when.time) : std::to_string(k);
  FLING_CHECK(k <= num_steps, file, when.where, value, "beyond the last step n = ", num_steps,
              " (t = ", num_steps * time_step, " s)");
  FLING_CHECK(k >= 1, file, when.where, value,
              "must be at least step 1 (t = h): the state at t = 0 is fixed, not a decision variable");
  return k;
}

std::vector<double> velocity_stencil(const Scene& scene) {
  return scene.spec.solver.spline ? scene.spec.scheme.b : NodeVelocityTerm::backward_difference();
}

Objective build_objective(const ObjectiveSpec& spec, const Scene& scene, int first_step) {
  const std::string& file = scene.spec.file;
  const double h = scene.spec.time_step;
  const int n = scene.spec.steps;
  FLING_CHECK(first_step >= 0 && first_step < n, file, "/objective", std::to_string(first_step),
              "the remaining horizon must start at a step in [0, n) (n = ", n, ")");
  // Terms of the horizon that starts at first_step: step k becomes k − first_step; state terms at or before
  // it read only fixed states (a constant) and are left out.
  const int local_n = n - first_step;
  Objective objective;

  for (const TargetSpec& t : spec.targets) {
    const std::vector<int> nodes = nodes_of(scene, t.nodes, t.where);
    const int k = resolve_step(t.when, h, n, file) - first_step;
    if (k < 1) continue;
    objective.add(t.name, std::make_shared<NodeTargetTerm>(NodeTargetTerm::mean(nodes, k, t.position, t.weight)));
  }
  for (const PlacementSpec& p : spec.placements) {
    const std::vector<int> nodes = nodes_of(scene, p.nodes, p.where);
    FLING_CHECK(p.positions.size() == nodes.size(), file, p.where + "/positions", std::to_string(p.positions.size()),
                "one position per selected node: the selection has ", nodes.size(), " nodes");
    const int k = resolve_step(p.when, h, n, file) - first_step;
    if (k < 1) continue;
    MatX3 targets(static_cast<int>(nodes.size()), 3);
    for (size_t j = 0; j < nodes.size(); ++j) targets.row(static_cast<int>(j)) = p.positions[j].transpose();
    objective.add(p.name, std::make_shared<NodeTargetTerm>(NodeTargetTerm::per_node(nodes, k, targets, p.weight)));
  }
  // Velocity targets: the backward difference with per-step controls (as it always was), the scheme's own
  // second-order velocity with spline controls (docs/derivatives.md, "Velocities").
  const std::vector<double> velocity_b = velocity_stencil(scene);
  for (const VelocitySpec& v : spec.velocities) {
    const std::vector<int> nodes = nodes_of(scene, v.nodes, v.where);
    const int k = resolve_step(v.when, h, n, file) - first_step;
    FLING_CHECK(v.target.has_value() != v.maximize_along.has_value(), file, v.where, "",
                "give exactly one of \"target\" and \"maximize_along\"");
    if (k < 1) continue;
    if (v.target) {
      objective.add(v.name, std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::towards(nodes, k, *v.target, v.weight, velocity_b)));
    } else {
      FLING_CHECK(v.maximize_along->norm() > 1e-12, file, v.where + "/maximize_along", "", "must be a non-zero vector");
      objective.add(v.name,
                    std::make_shared<NodeVelocityTerm>(NodeVelocityTerm::maximize(nodes, k, *v.maximize_along, v.weight, velocity_b)));
    }
  }
  // With spline controls the joint terms live on the spline (build_spline_terms).
  const bool spline = scene.spec.solver.spline.has_value();
  if (spec.joint_acceleration && spec.joint_acceleration->weight > 0) {
    require_robot(scene, spec.joint_acceleration->where);
    for (int k = 0; k < local_n && !spline; ++k)
      objective.add("joint_acceleration", std::make_shared<JointAccelerationTerm>(k, spec.joint_acceleration->weight));
  }
  if (spec.joint_velocity && spec.joint_velocity->weight > 0) {
    require_robot(scene, spec.joint_velocity->where);
    for (int k = 0; k < local_n && !spline; ++k)
      objective.add("joint_velocity", std::make_shared<JointVelocityTerm>(k, spec.joint_velocity->weight));
  }
  if (spec.joint_limits) {
    const JointLimitSpec& l = *spec.joint_limits;
    require_robot(scene, l.where);
    check_joint_limit_margin(l, scene);
    if (l.weight > 0 && !spline) {
      const ControlLimits limits = controlled_limits(*scene.robot);
      for (int k = 0; k < local_n; ++k)
        objective.add("joint_limits", std::make_shared<JointLimitTerm>(limits, l.margin, k, l.weight, l.velocity,
                                                                          l.transition, l.velocity_margin));
    }
  }
  return objective;
}

std::vector<std::pair<std::string, std::shared_ptr<const SplineTerm>>> build_spline_terms(const ObjectiveSpec& spec,
                                                                                          const Scene& scene,
                                                                                          const ControlSpline& spline) {
  std::vector<std::pair<std::string, std::shared_ptr<const SplineTerm>>> out;
  if (spec.joint_acceleration && spec.joint_acceleration->weight > 0) {
    require_robot(scene, spec.joint_acceleration->where);
    out.emplace_back("joint_acceleration",
                     std::make_shared<SplineRegularizerTerm>(spline, 2, spec.joint_acceleration->weight));
  }
  if (spec.joint_velocity && spec.joint_velocity->weight > 0) {
    require_robot(scene, spec.joint_velocity->where);
    out.emplace_back("joint_velocity", std::make_shared<SplineRegularizerTerm>(spline, 1, spec.joint_velocity->weight));
  }
  if (spec.joint_limits && spec.joint_limits->weight > 0) {
    const JointLimitSpec& l = *spec.joint_limits;
    require_robot(scene, l.where);
    check_joint_limit_margin(l, scene);
    out.emplace_back("joint_limits",
                     std::make_shared<SplineJointLimitTerm>(spline, controlled_limits(*scene.robot), l.margin, l.weight,
                                                            l.velocity, l.transition, l.velocity_margin));
  }
  return out;
}

}  // namespace fling
