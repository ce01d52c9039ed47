// SPDX-License-Identifier: MIT
#pragma once
/// A scene built and ready to simulate: the mesh, the step model, the initial history and the anchor
/// points of every step.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/robot/robot_points.hpp"
#include "fling/scene/scene_spec.hpp"
#include "fling/sim/rollout.hpp"

namespace fling {

/// One anchor point: a point fixed in a handle's frame (the point l of Eq. 3).
struct AnchorPoint {
  int handle;
  Vec3 local;  ///< in the handle's frame (for a robot handle: its link's frame), m
};

struct Scene {
  SceneSpec spec;
  TetMesh mesh;  ///< a point mass is a mesh of one node and no tets
  NamedNodeSets node_sets;
  std::shared_ptr<const StepModel> model;
  std::vector<AnchorPoint> anchor_points;
  History initial_history;      ///< x_0 at rest (at static equilibrium when the scene asks for it)
  int equilibrium_iterations = 0;

  /// With a robot: every anchor point is carried by it (the anchors are a(u), Eq. 3), in anchor order.
  std::shared_ptr<const RobotModel> robot;
  std::shared_ptr<const RobotPoints> robot_points;
  VecX initial_controls;  ///< u before t = 0 (n_c), rad or m

  bool has_robot() const { return robot != nullptr; }
  /// Stacked anchor positions (#anchors·3) of prescribed handles at time t; with a robot, at u_{−1}.
  VecX anchors_at(double t) const;
  /// Stacked anchor positions a(u) of a robot scene. Requires has_robot().
  VecX anchors_for(const VecX& u) const;
  /// What step i → i+1 reads, for every step: the paths at t_{i+1} = (i + 1)h or, with a robot, a(u_i) for
  /// the rows u_i of `controls` (#steps × n_c).
  std::vector<VecX> step_anchors(const MatX* controls = nullptr) const;
  /// Handle frames at time t (one per spec.handles), for prescribed handles.
  std::vector<Eigen::Isometry3d> handle_frames(double t) const;
};

/// The controls of a robot scene for every step (#steps × n_c; row i is u_i, the configuration at
/// t_{i+1}): sampled from the scene's (or `csv_override`'s) joint trajectory, or the initial configuration
/// held when there is none (`held` reports it). Errors name the CSV file.
MatX scene_controls(const Scene& scene, const std::string& csv_override, bool& held);

/// The nodes a selection (docs/scenes.md, "Node selections") names in the scene's mesh; InputError naming the
/// scene file and `where` otherwise.
std::vector<int> scene_nodes(const Scene& scene, const NodeSelector& selector, const std::string& where);

/// The mean position of `nodes` in the stacked positions x (3·#nodes).
Vec3 mean_position(const VecX& x, const std::vector<int>& nodes);

/// Builds the scene. Throws InputError (naming spec.file and the field) for inconsistent input — unknown
/// handle or node set, empty selection, a bad mesh — and when the initial static equilibrium fails.
Scene build_scene(const SceneSpec& spec);

/// read_scene + build_scene.
Scene load_scene(const std::string& path);
/// The same with the parameters of `material` (a parameter file as `fling identify` writes it) over the scene's
/// own and its "material_override"; "" : load_scene(path).
Scene load_scene(const std::string& path, const std::string& material);

}  // namespace fling
