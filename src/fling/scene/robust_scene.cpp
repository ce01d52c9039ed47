// SPDX-License-Identifier: MIT
#include "fling/scene/robust_scene.hpp"

#include "fling/core/error.hpp"
#include "fling/scene/scene_overrides.hpp"

namespace fling {

RobustScene build_robust_scene(const Scene& scene) {
  FLING_CHECK(scene.spec.robust.has_value(), scene.spec.file, "/robust", "", "the scene has no robust section");
  return build_robust_scene(scene, *scene.spec.robust);
}

RobustScene build_robust_scene(const Scene& scene, const RobustSpec& robust) {
  const std::string& file = scene.spec.file;
  FLING_CHECK(!robust.variants.empty(), file, robust.where + "/variants", "", "the variant list is empty");
  FLING_CHECK(scene.spec.objective.has_value(), file, "/objective", "", "a robust plan needs an objective");
  FLING_CHECK(!scene.spec.solver.spline, file, "/solver/controls/spline", "",
              "robust plans are solved on per-step controls; spline controls are not supported with \"robust\"");
  ObjectiveSpec task = *scene.spec.objective, joints = *scene.spec.objective;
  task.joint_acceleration.reset(), task.joint_velocity.reset(), task.joint_limits.reset();
  joints.targets.clear(), joints.placements.clear(), joints.velocities.clear();
  FLING_CHECK(!task.targets.empty() || !task.placements.empty() || !task.velocities.empty(), file, "/objective", "",
              "a robust plan needs a task term (target, velocity or placement)");
  RobustScene r;
  r.problem.aggregate = robust.aggregate;
  r.problem.sharpness = robust.sharpness;
  for (const SceneOverrides& o : robust.variants) {
    SceneSpec spec = apply_overrides(scene.spec, o, file);
    spec.robust.reset();
    auto variant = std::make_shared<const Scene>(build_scene(spec));
    r.problem.variants.push_back(build_problem(*variant, build_objective(task, *variant)));
    r.problem.variant_names.push_back(o.name.empty() ? "variant_" + std::to_string(r.scenes.size()) : o.name);
    r.scenes.push_back(variant);
  }
  r.problem.control_terms = r.problem.variants.front();
  r.problem.control_terms.terms.clear();
  r.problem.control_terms.term_names.clear();
  const Objective joint_terms = build_objective(joints, *r.scenes.front());
  for (const auto& entry : joint_terms.terms()) {
    r.problem.control_terms.terms.push_back(entry.term);
    r.problem.control_terms.term_names.push_back(entry.name);
  }
  return r;
}

}  // namespace fling
