// SPDX-License-Identifier: MIT
#pragma once
/// The scene's "objective" section as typed structs (docs/scenes.md, `objective`), and build_objective,
/// which turns it into an Objective on a built scene. No JSON type appears here.
#include <optional>
#include <string>
#include <vector>

#include "fling/mesh/node_set.hpp"
#include "fling/opt/objective.hpp"
#include "fling/opt/spline/control_spline.hpp"
#include "fling/opt/spline/spline_term.hpp"

namespace fling {

struct Scene;

/// When a state term applies: a step index k (state x_k, t = k·h), a time t (a multiple of h), or the
/// final step n. Resolved by build_objective against the scene's integrator.
struct StepSpec {
  enum class Kind { step, time, final };
  Kind kind = Kind::final;
  int step = 0;     ///< for Kind::step
  double time = 0;  ///< for Kind::time, s
  std::string where;  ///< JSON pointer of the "step" or "time" field, for errors
};

/// A node set's mean to one point: w/2 ‖mean − p‖².
struct TargetSpec {
  std::string name = "target";  ///< name in the objective's report
  NodeSelector nodes;
  StepSpec when;
  Vec3 position = Vec3::Zero();  ///< m
  double weight = 1.0;           ///< w, 1/m²
  std::string where;
};

/// Each node of a set to its own point: w/2 Σ_j ‖x_j − p_j‖² (the cloth's end laid on the table).
struct PlacementSpec {
  std::string name = "placement";
  NodeSelector nodes;
  StepSpec when;
  std::vector<Vec3> positions;  ///< one per selected node, in ascending node index order, m
  double weight = 1.0;          ///< w, 1/m²
  std::string where;
};

/// The velocity of a node set's mean (backward difference): towards `target` (w/2 ‖v − v*‖²) or
/// maximized along `maximize_along` (−w d·v, d normalized); exactly one of the two.
struct VelocitySpec {
  std::string name = "velocity";
  NodeSelector nodes;
  StepSpec when;
  std::optional<Vec3> target;          ///< v*, m/s
  std::optional<Vec3> maximize_along;  ///< d, non-zero
  double weight = 1.0;
  std::string where;
};

/// A weight for a per-step joint regularizer (acceleration or velocity, one term per control step).
struct JointRegularizerSpec {
  double weight = 0.0;  ///< ≥ 0; 0 adds no terms
  std::string where;
};

/// Soft joint limits on every control step (robot scenes only).
struct JointLimitSpec {
  double weight = 1e3;   ///< w, per rad² (and per (rad/s)² for velocities)
  double margin = 0.0;   ///< kept from each URDF position bound, rad or m
  bool velocity = false; ///< also the URDF velocity limits
  double velocity_margin = 0.0; ///< fraction of each velocity limit kept free, [0, 1)
  double transition = 0.02; ///< τ, rad (rad/s for velocities): the penalty's curvature ramps up over it (C³)
  std::string where;
};

struct ObjectiveSpec {
  std::vector<TargetSpec> targets;
  std::vector<PlacementSpec> placements;
  std::vector<VelocitySpec> velocities;
  std::optional<JointRegularizerSpec> joint_acceleration;
  std::optional<JointRegularizerSpec> joint_velocity;
  std::optional<JointLimitSpec> joint_limits;
  std::string where = "/objective";
};

/// The stencil b of the velocity targets' v = Σ_l b_l x_{k−l} / h: the backward difference (1, −1) with
/// per-step controls (today's objective, unchanged), the scheme's own velocity BdfScheme::b (BDF2: second
/// order) with spline controls (docs/derivatives.md, "Velocities").
std::vector<double> velocity_stencil(const Scene& scene);

/// Builds the objective on `scene` (its mesh, node sets, robot, time step h and step count n). Terms are
/// named as in the spec; joint terms are named "joint_acceleration", "joint_velocity", "joint_limits", one
/// per control step k = 0…n−1.
/// @throws InputError naming scene.spec.file, the field and the value: a time not on the step grid
///         (within 1e-9 relative), a step outside [1, n], an empty or unknown node selection, a positions
///         count different from the node count, a joint term without a robot, a margin of at least half a
///         joint's range.
/// With first_step > 0: the objective of the remaining horizon from x_{first_step} (fixed) on, in its own step
/// numbering (step k of the scene is step k − first_step; terms at earlier steps are left out), for a
/// Problem whose start carries the controls before it (Problem::control_before_start).
Objective build_objective(const ObjectiveSpec& spec, const Scene& scene, int first_step = 0);

/// The joint terms of `spec` on the scene's control spline (spline_regularizer_term, spline_joint_limit_term),
/// named "joint_acceleration", "joint_velocity", "joint_limits"; build_objective leaves them out of the
/// per-step objective when the scene has spline controls. Errors as build_objective's.
std::vector<std::pair<std::string, std::shared_ptr<const SplineTerm>>> build_spline_terms(const ObjectiveSpec& spec,
                                                                                          const Scene& scene,
                                                                                          const ControlSpline& spline);

/// The state step k ∈ [1, n] of `when` for time step h and n steps; throws InputError (naming `file`).
int resolve_step(const StepSpec& when, double time_step, int num_steps, const std::string& file);

}  // namespace fling
