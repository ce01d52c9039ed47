// SPDX-License-Identifier: MIT
#pragma once
/// A scene built and ready to simulate: the mesh, the step model, the initial history and the anchor
/// points of every step.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "fling/mesh/tet_mesh.hpp"
#include "fling/scene/scene_spec.hpp"
#include "fling/sim/rollout.hpp"

namespace fling {

/// One anchor point: a point fixed in a handle's frame (the point l of Eq. 3).
struct AnchorPoint {
  int handle;
  Vec3 local;  ///< in the handle's frame, m
};

struct Scene {
  SceneSpec spec;
  TetMesh mesh;  ///< a point mass is a mesh of one node and no tets
  NamedNodeSets node_sets;
  std::shared_ptr<const StepModel> model;
  std::vector<AnchorPoint> anchor_points;
  History initial_history;      ///< x_0 at rest (at static equilibrium when the scene asks for it)
  int equilibrium_iterations = 0;

  /// Stacked anchor positions at time t (#anchors·3).
  VecX anchors_at(double t) const;
  /// anchors[i] = anchors_at((i + 1)h): what step i → i+1 reads, for all spec.steps steps.
  std::vector<VecX> step_anchors() const;
  /// Handle frames at time t (one per spec.handles).
  std::vector<Eigen::Isometry3d> handle_frames(double t) const;
};

/// Builds the scene. Throws InputError (naming spec.file and the field) for inconsistent input — unknown
/// handle or node set, empty selection, a bad mesh — and when the initial static equilibrium fails.
Scene build_scene(const SceneSpec& spec);

/// read_scene + build_scene.
Scene load_scene(const std::string& path);

}  // namespace fling
