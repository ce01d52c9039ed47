// SPDX-License-Identifier: MIT
#pragma once
/// A scene as typed structs (docs/scenes.md documents every field): filled from JSON at the edge
/// (scene_json.cpp), turned into a simulation by build_scene (scene.hpp). No JSON type appears here.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "fling/mesh/node_set.hpp"
#include "fling/physics/energy_term.hpp"
#include "fling/physics/plane_contact_energy.hpp"
#include "fling/scene/objective_spec.hpp"
#include "fling/scene/control_spec.hpp"
#include "fling/scene/robust_spec.hpp"
#include "fling/sim/bdf.hpp"
#include "fling/sim/newton_options.hpp"

namespace fling {

struct BoxMeshSpec {
  std::array<int, 3> nodes{2, 2, 2};
  Vec3 size = Vec3::Ones();   ///< m
  Vec3 origin = Vec3::Zero();  ///< the box's minimum corner, m
};

/// The deformable object: a tet mesh (generated box or file) with a material, or a single point mass.
struct ObjectSpec {
  std::optional<BoxMeshSpec> box;
  std::string mesh_file;  ///< .msh or .node/.ele, resolved against the scene's folder
  double density = 0;          ///< kg/m³
  double shear_modulus = 0;    ///< μ of Eq. 1, Pa
  double bulk_modulus = 0;     ///< κ of Eq. 1, Pa (acts as Lamé's λ; see physics/neo_hookean.hpp)
  double viscosity = 0;        ///< η, Pa·s: Kelvin–Voigt material damping (physics/viscous_damping.hpp); 0: none
  double strain_rate_viscosity = 0;  ///< η, Pa·s: rotation-free damping (physics/strain_rate_damping.hpp); 0: none
  std::optional<double> point_mass;  ///< kg: the object is one node (the pendulum's bob)
  Vec3 point_position = Vec3::Zero();
  std::vector<std::pair<std::string, NodeSelector>> node_sets;  ///< named, in file order
};

/// A keyframe of a prescribed rigid motion.
struct Keyframe {
  double time = 0;                  ///< s
  Vec3 position = Vec3::Zero();     ///< m
  Vec3 rotation_rpy = Vec3::Zero(); ///< roll, pitch, yaw (URDF convention R = Rz·Ry·Rx), rad
};

/// A rigid frame that holds the object: a robot link (a gripper), or a frame moved along a prescribed path.
struct HandleSpec {
  std::string name;
  std::string link;                 ///< robot link carrying the handle; empty for a prescribed path
  std::vector<Keyframe> keyframes;  ///< times strictly increasing; the pose is held after the last one
  bool smooth = true;               ///< ease in/out between keyframes (zero velocity at each) vs linear
  std::string where;
};

/// The robot: its URDF, which joints are the controls u (in order), and the initial configuration.
struct RobotSpec {
  std::string urdf;  ///< resolved path
  std::vector<std::string> controlled_joints;
  std::vector<std::pair<std::string, double>> initial;  ///< controlled joint → value (rad or m)
  std::vector<std::pair<std::string, double>> fixed;    ///< other movable joints → value (default 0)
  std::string where;
};

struct AttachmentSpec {
  NodeSelector nodes;
  std::string handle;
  double weight = 1e4;  ///< w of Eq. 3, N/m
  std::string where;    ///< JSON pointer, for errors
};

struct CableSpec {
  int node = 0;              ///< the node on the cable's end (0 for a point mass)
  std::string handle;
  Vec3 anchor = Vec3::Zero();        ///< world position of the cable's fixed end at t = 0, m
  std::optional<double> rest_length;  ///< m; default: the distance at t = 0
  double stiffness = 1e4;    ///< N/m
  double transition = 1e-3;  ///< δ, m: the stretch over which the cable's stiffness ramps up (C³)
  std::string where;
};

struct ContactSpec {
  ContactPlane plane;
  std::optional<NodeSelector> nodes;  ///< default: every node
  std::string where;
};

enum class InitialState { equilibrium, rest };

/// One option handed to an external solver as text, with its JSON pointer for errors.
struct SolverOptionSpec {
  std::string name;
  std::string value;  ///< numbers in full precision, booleans as "yes"/"no"
  std::string field;  ///< e.g. "/solver/ipopt/tol"
};

/// "solver": {"controls": {"spline": {…}}}: the joint trajectory as a cubic B-spline with knots every
/// `knot_spacing` (opt/spline/control_spline.hpp) instead of one control per step.
struct SplineSpec {
  double knot_spacing = 0.025;  ///< Δ, s, > 0
  std::string where;            ///< JSON pointer of knot_spacing, for errors
};

/// The "solver" section: settings of particular trajectory optimizers.
struct SolverSpec {
  /// Spline controls (unset: one control per step, u_i at t_{i+1}).
  std::optional<SplineSpec> spline;
  /// `fling solve --accuracy`: halve h until every task metric of the plan at h and at h/2 agrees within this
  /// (m; m/s for velocities), > 0.
  std::optional<double> accuracy;
  /// The accuracy loop's most levels (h, h/2, …, h/2^(levels−1)), ≥ 1; unset: AccuracyOptions' 6.
  std::optional<int> accuracy_levels;
  /// Rate of the exported joint trajectory (spline controls), Hz, > 0; unset: 10 samples per knot interval.
  std::optional<double> export_rate;
  /// Ipopt's own options for `fling solve --solver ipopt` (validated against Ipopt's registry there).
  std::vector<SolverOptionSpec> ipopt;
  /// ρ₀ of fling's adaptive proximal term on the collocation Hessian (IpoptProximal; 0: off).
  double ipopt_proximal = 0;
  /// Ipopt's Hessian of the Lagrangian: the exact one ("ipopt_hessian": "full") instead of Gauss–Newton;
  /// `--hessian` overrides it.
  bool ipopt_exact_hessian = false;
  /// Newton's and DDP's iteration cap for this scene (`--max-iterations` wins); unset: the solver's default.
  std::optional<int> max_iterations;
};

struct SceneSpec {
  std::string file;  ///< where it was read from (for errors), and `folder` for relative paths
  std::string folder;
  std::string name;
  std::string description;
  ObjectSpec object;
  Vec3 gravity = Vec3(0, 0, -9.81);
  std::vector<ContactSpec> contacts;
  std::optional<RobotSpec> robot;
  std::string controls_csv;  ///< joint trajectory (time + one column per controlled joint), resolved path
  std::vector<HandleSpec> handles;
  std::vector<AttachmentSpec> attachments;
  std::vector<CableSpec> cables;
  BdfScheme scheme = BdfScheme::bdf2();  ///< undamped; the step model gets scheme.with_damping(damping, h)
  double damping = 0.0;      ///< ζ, 1/s: mass-proportional damping force −ζ M ẋ (0: none)
  double time_step = 0.025;  ///< h, s
  int steps = 40;
  NewtonOptions newton;
  InitialState initial_state = InitialState::equilibrium;
  std::optional<ObjectiveSpec> objective;  ///< the "objective" section (build it with build_objective)
  SolverSpec solver;
  std::optional<RobustSpec> robust;  ///< the "robust" section: optimize over model variants (docs/robustness.md)
  std::optional<ControlSpec> control;  ///< the "control" section: the closed loop's defaults (docs/feedback.md)
};

/// Reads and validates a scene file; every error names the file, the JSON pointer and the value. The file
/// must be a regular file of at most kMaxTextInputBytes (core/input_file.hpp).
SceneSpec read_scene(const std::string& path);
/// A scene from JSON text: `name` stands for the file in errors (and is the default scene name's source);
/// relative paths inside resolve against `folder`.
SceneSpec read_scene_text(const std::string& text, const std::string& name, const std::string& folder);

}  // namespace fling
