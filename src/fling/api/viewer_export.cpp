// SPDX-License-Identifier: MIT
#include "fling/api/viewer_export.hpp"

#include "fling/core/error.hpp"
#include "fling/io/vtk_robot_series.hpp"
#include "fling/physics/cable_energy.hpp"
#include "fling/scene/objective_spec.hpp"

namespace fling {
namespace {

// The objective's task terms with their steps: markers and hit moments on the timeline.
std::vector<ViewerTarget> task_targets(const Scene& scene) {
  std::vector<ViewerTarget> out;
  if (!scene.spec.objective) return out;
  const ObjectiveSpec& o = *scene.spec.objective;
  const auto step_of = [&](const StepSpec& when) {
    return resolve_step(when, scene.spec.time_step, scene.spec.steps, scene.spec.file);
  };
  for (const TargetSpec& t : o.targets)
    out.push_back({t.name, "target", step_of(t.when), scene_nodes(scene, t.nodes, t.where), {t.position}, Vec3::Zero()});
  for (const VelocitySpec& v : o.velocities) {
    const Vec3 direction = v.target ? *v.target : v.maximize_along->normalized();
    out.push_back({v.name, "velocity", step_of(v.when), scene_nodes(scene, v.nodes, v.where), {}, direction});
  }
  for (const PlacementSpec& p : o.placements)
    out.push_back({p.name, "placement", step_of(p.when), scene_nodes(scene, p.nodes, p.where), p.positions, Vec3::Zero()});
  return out;
}

// Every cable with its anchor at each frame: a(u) of the frame's joint values (u before t = 0 at frame 0), or
// the prescribed handles at t = k·h.
std::vector<ViewerCable> cables_of(const Scene& scene, const MatX& controls, size_t frames) {
  std::vector<Cable> cables;
  for (const auto& term : scene.model->system().terms)
    if (const auto* energy = dynamic_cast<const CableEnergy*>(term.get()))
      cables.insert(cables.end(), energy->cables().begin(), energy->cables().end());
  std::vector<ViewerCable> out;
  for (const Cable& c : cables) out.push_back({c.node, c.rest_length, {}});
  for (size_t k = 0; k < frames && !out.empty(); ++k) {
    const VecX a = k == 0 || !scene.has_robot()
                       ? scene.anchors_at(static_cast<double>(k) * scene.spec.time_step)
                       : scene.anchors_for(controls.row(static_cast<Eigen::Index>(k) - 1).transpose());
    for (size_t i = 0; i < out.size(); ++i) out[i].anchors.push_back(a.segment<3>(3 * cables[i].anchor));
  }
  return out;
}

}  // namespace

ViewerData viewer_data(const Scene& scene, const std::string& command, const std::vector<VecX>& states,
                       const std::vector<std::vector<Eigen::Isometry3d>>& link_frames, const MatX& controls,
                       const std::vector<IterationLog>& convergence) {
  ViewerData d;
  d.name = scene.spec.name;
  d.description = scene.spec.description;
  d.command = command;
  d.time_step = scene.spec.time_step;
  d.surface = scene.mesh.boundary;
  d.states = states;
  d.link_frames = link_frames;
  if (scene.has_robot()) {
    d.link_names = scene.robot->links;
    d.link_parents = parent_links(*scene.robot);
    d.links_are_robot = true;
  } else {
    for (const HandleSpec& h : scene.spec.handles) d.link_names.push_back(h.name);
    d.link_parents.assign(d.link_names.size(), -1);
  }
  for (const ContactSpec& c : scene.spec.contacts) d.planes.push_back({c.plane.normal, c.plane.offset});
  d.cables = cables_of(scene, controls, states.size());
  d.targets = task_targets(scene);
  for (const IterationLog& l : convergence) d.convergence.push_back({l.iteration, l.objective, l.gradient_norm});
  return d;
}

}  // namespace fling
