// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/core/limits.hpp"
#include "fling/mesh/box_mesh.hpp"
#include "fling/scene/material_override.hpp"
#include "fling/mesh/read_mesh.hpp"
#include "fling/physics/cable_energy.hpp"
#include "fling/physics/coupling_energy.hpp"
#include "fling/physics/elastic_energy.hpp"
#include "fling/physics/gravity_energy.hpp"
#include "fling/physics/plane_contact_energy.hpp"
#include "fling/physics/viscous_damping.hpp"
#include "fling/scene/handle_path.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/material_override.hpp"
#include "fling/io/csv.hpp"
#include "fling/robot/urdf_loader.hpp"

namespace fling {
namespace {

TetMesh make_mesh(const SceneSpec& spec) {
  const ObjectSpec& o = spec.object;
  if (o.point_mass) {
    TetMesh m;
    m.rest = o.point_position.transpose();
    return m;
  }
  if (o.box) {
    try {
      return box_mesh(o.box->nodes[0], o.box->nodes[1], o.box->nodes[2], o.box->size, o.box->origin);
    } catch (const InputError& e) {
      throw e.located(spec.file, "/object");
    }
  }
  std::filesystem::path file(o.mesh_file);
  if (file.is_relative()) file = std::filesystem::path(spec.folder) / file;
  const std::string problem = input_file_problem(file.string());
  FLING_CHECK(problem.empty(), spec.file, "/object/mesh/file", o.mesh_file, "mesh file ", problem, " (looked for ",
              file.string(), ")");
  try {
    return read_mesh(file.string());
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.located(spec.file, "/object/mesh/file");
    throw;
  }
}

int find_handle(const SceneSpec& spec, const std::string& name, const std::string& where) {
  for (size_t h = 0; h < spec.handles.size(); ++h)
    if (spec.handles[h].name == name) return static_cast<int>(h);
  std::string known;
  for (const auto& h : spec.handles) known += (known.empty() ? "" : ", ") + h.name;
  throw InputError(spec.file, where + "/handle", name, "no such handle (known: " + (known.empty() ? "none" : known) + ")");
}

std::vector<int> select(const Scene& scene, const NodeSelector& sel, const std::string& where) {
  try {
    return select_nodes(scene.mesh, sel, scene.node_sets, where);
  } catch (const InputError& e) {
    throw e.located(scene.spec.file);
  }
}

/// Loads the robot, sets its controls and fixed joints, and returns u0 (controlled order), with errors
/// that name the scene file and the field.
VecX setup_robot(const SceneSpec& spec, RobotModel& robot) {
  const RobotSpec& r = *spec.robot;
  const std::string problem = input_file_problem(r.urdf);
  FLING_CHECK(problem.empty(), spec.file, r.where + "/urdf", r.urdf, "URDF file ", problem);
  robot = load_urdf(r.urdf);  // its errors name the URDF file and the item
  auto relocate = [&](const InputError& e, const std::string& field) {
    return InputError(spec.file, r.where + "/" + field, e.value(), e.what());
  };
  try {
    set_controlled_joints(robot, r.controlled_joints);
  } catch (const InputError& e) {
    throw relocate(e, "controlled_joints");
  }
  for (const auto& [joint, value] : r.fixed) {
    try {
      set_fixed_position(robot, joint, value);
    } catch (const InputError& e) {
      throw relocate(e, "fixed_joints/" + joint);
    }
  }
  const std::vector<std::string> names = controlled_names(robot);
  const ControlLimits limits = controlled_limits(robot);
  VecX u0 = VecX::Constant(robot.num_controlled(), std::numeric_limits<double>::quiet_NaN());
  for (const auto& [joint, value] : r.initial) {
    const auto it = std::find(names.begin(), names.end(), joint);
    FLING_CHECK(it != names.end(), spec.file, r.where + "/initial_configuration/" + joint, std::to_string(value),
                "not a controlled joint");
    const int i = static_cast<int>(it - names.begin());
    FLING_CHECK(std::isnan(u0[i]), spec.file, r.where + "/initial_configuration/" + joint, std::to_string(value),
                "given twice");
    FLING_CHECK(value >= limits.lower[i] && value <= limits.upper[i], spec.file,
                r.where + "/initial_configuration/" + joint, std::to_string(value), "outside the joint's limits [",
                limits.lower[i], ", ", limits.upper[i], "] of ", r.urdf);
    u0[i] = value;
  }
  std::string missing;
  for (int i = 0; i < u0.size(); ++i)
    if (std::isnan(u0[i])) missing += (missing.empty() ? "" : ", ") + names[i];
  FLING_CHECK(missing.empty(), spec.file, r.where + "/initial_configuration", "",
              "no initial value for the controlled joint(s) ", missing);
  return u0;
}

}  // namespace

VecX Scene::anchors_for(const VecX& u) const {
  RobotPointsData data(*robot_points);
  robot_points_forward(*robot_points, u, data);
  return data.a;
}

VecX Scene::anchors_at(double t) const {
  if (has_robot()) return anchors_for(initial_controls);
  const std::vector<Eigen::Isometry3d> frames = handle_frames(t);
  VecX a(3 * anchor_points.size());
  for (size_t j = 0; j < anchor_points.size(); ++j) a.segment<3>(3 * j) = frames[anchor_points[j].handle] * anchor_points[j].local;
  return a;
}

std::vector<VecX> Scene::step_anchors(const MatX* controls) const {
  std::vector<VecX> out(spec.steps);
  if (has_robot()) {
    FLING_CHECK(controls && controls->rows() == spec.steps && controls->cols() == robot->num_controlled(), spec.file,
                "/controls", "", "a robot scene needs one row of ", robot->num_controlled(), " joint values per step");
    RobotPointsData data(*robot_points);
    for (int i = 0; i < spec.steps; ++i) {
      robot_points_forward(*robot_points, controls->row(i).transpose(), data);
      out[i] = data.a;
    }
    return out;
  }
  for (int i = 0; i < spec.steps; ++i) out[i] = anchors_at((i + 1) * spec.time_step);
  return out;
}

std::vector<int> scene_nodes(const Scene& scene, const NodeSelector& selector, const std::string& where) {
  try {
    return select_nodes(scene.mesh, selector, scene.node_sets, where);
  } catch (const InputError& e) {
    throw e.located(scene.spec.file);
  }
}

Vec3 mean_position(const VecX& x, const std::vector<int>& nodes) {
  Vec3 m = Vec3::Zero();
  for (int i : nodes) m += x.segment<3>(3 * i);
  return m / static_cast<double>(nodes.size());
}

MatX scene_controls(const Scene& scene, const std::string& csv_override, bool& held) {
  const int n = scene.spec.steps, nc = scene.robot->num_controlled();
  const std::string csv = csv_override.empty() ? scene.spec.controls_csv : csv_override;
  MatX U(n, nc);
  held = csv.empty();
  if (held) {
    for (int i = 0; i < n; ++i) U.row(i) = scene.initial_controls.transpose();
    return U;
  }
  const JointTrajectory traj = read_joint_trajectory_csv(csv);
  const std::vector<std::string> names = controlled_names(*scene.robot);
  std::vector<int> column(nc, -1);
  for (size_t c = 0; c < traj.joint_names.size(); ++c) {
    const auto it = std::find(names.begin(), names.end(), traj.joint_names[c]);
    FLING_CHECK(it != names.end(), csv, "header", traj.joint_names[c], "not a controlled joint of the scene's robot");
    column[it - names.begin()] = static_cast<int>(c);
  }
  for (int i = 0; i < nc; ++i)
    FLING_CHECK(column[i] >= 0, csv, "header", "", "no column for the controlled joint ", names[i]);
  std::vector<double> times(n);
  for (int i = 0; i < n; ++i) times[i] = (i + 1) * scene.spec.time_step;
  const MatX samples = sample_joint_trajectory(traj, times);
  for (int i = 0; i < nc; ++i) U.col(i) = samples.col(column[i]);
  // Before any rollout: a plan beyond the URDF's position limits is not one the robot can run (a rollout of
  // it would fail later, in Newton's terms). Soft limits in an objective keep a margin inside these bounds.
  const ControlLimits limits = controlled_limits(*scene.robot);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < nc; ++j) {
      const double q = U(i, j), lo = limits.lower[j], hi = limits.upper[j];
      const double tol = 1e-9 * std::max(1.0, std::max(std::abs(lo), std::abs(hi)));
      FLING_CHECK(q >= lo - tol && q <= hi + tol, csv, names[j] + " at step " + std::to_string(i + 1),
                  detail::concat(q), "outside the joint's position limits [", lo, ", ", hi, "] of ",
                  scene.robot->source_file, " (t = ", (i + 1) * scene.spec.time_step, " s)");
    }
  if (std::abs(traj.times.front()) <= 1e-12) {  // a sample at t = 0 must be the initial configuration
    for (int i = 0; i < nc; ++i)
      FLING_CHECK(std::abs(traj.positions(0, column[i]) - scene.initial_controls[i]) <= 1e-9, csv, names[i] + " at t = 0",
                  std::to_string(traj.positions(0, column[i])), "differs from the scene's initial configuration ",
                  scene.initial_controls[i]);
  }
  return U;
}

std::vector<Eigen::Isometry3d> Scene::handle_frames(double t) const {
  std::vector<Eigen::Isometry3d> frames;
  for (const auto& h : spec.handles) frames.push_back(handle_pose(h, t));
  return frames;
}

Scene build_scene(const SceneSpec& spec) {
  Scene scene;
  scene.spec = spec;
  FLING_CHECK(spec.steps >= 1, spec.file, "/integrator/steps", std::to_string(spec.steps), "must be at least 1");
  check_count(spec.steps, kMaxSteps, spec.file, "/integrator/steps", std::to_string(spec.steps), "the number of steps");
  scene.mesh = make_mesh(spec);
  {  // before the step model and the equilibrium: does a trajectory of this size fit at all?
    // The optimizers stack all states in one vector indexed by int (X, #steps·3·#nodes).
    check_count((spec.steps + std::int64_t{1}) * 3 * scene.mesh.num_nodes(), 0x7fffffff, spec.file,
                "/integrator/steps", std::to_string(spec.steps),
                detail::concat("the size of the whole trajectory (3 x ", scene.mesh.num_nodes(), " nodes x ",
                               spec.steps, " steps + 1)"));
    const double nodes = scene.mesh.num_nodes(), tets = scene.mesh.num_tets();
    check_memory(nodes * kBytesPerNode + tets * kBytesPerTet + (spec.steps + 1.0) * nodes * kBytesPerNodeStep,
                 spec.file, "/integrator/steps", std::to_string(spec.steps),
                 detail::concat("a trajectory of ", spec.steps, " steps of ", scene.mesh.num_nodes(), " nodes"));
  }
  const ObjectSpec& o = spec.object;
  for (const auto& [name, sel] : o.node_sets) scene.node_sets[name] = select(scene, sel, "/object/node_sets/" + name);

  MechanicalSystem system;
  if (o.point_mass) {
    system.node_mass = VecX::Constant(1, *o.point_mass);
  } else {
    system.node_mass = lumped_node_masses(scene.mesh, o.density);
    try {
      system.terms.push_back(std::make_shared<ElasticEnergy>(scene.mesh, o.shear_modulus, o.bulk_modulus));
      if (o.viscosity > 0) system.viscosity = std::make_shared<const ViscousDamping>(scene.mesh, o.viscosity);
      if (o.strain_rate_viscosity > 0)
        system.strain_rate_damping = std::make_shared<const StrainRateDamping>(scene.mesh, o.strain_rate_viscosity);
    } catch (const InputError& e) {
      throw e.located(spec.file, "/object");
    }
  }
  if (spec.gravity.norm() > 0) system.terms.push_back(std::make_shared<GravityEnergy>(system.node_mass, spec.gravity));
  for (const ContactSpec& c : spec.contacts) {
    std::vector<int> nodes;
    if (c.nodes) {
      nodes = select(scene, *c.nodes, c.where + "/nodes");
    } else {
      for (int i = 0; i < scene.mesh.num_nodes(); ++i) nodes.push_back(i);
    }
    system.terms.push_back(std::make_shared<PlaneContactEnergy>(c.plane, nodes));
  }

  // Anchor points: each attached node's point coincides with the node at t = 0 (its rest position).
  std::vector<Eigen::Isometry3d> frames0;
  std::vector<int> handle_links;
  std::shared_ptr<RobotModel> robot;
  RobotData robot_data;
  if (spec.robot) {
    robot = std::make_shared<RobotModel>();
    scene.initial_controls = setup_robot(spec, *robot);
    robot_data = RobotData(*robot);
    forward_kinematics(*robot, scene.initial_controls, robot_data);
  }
  for (const auto& h : spec.handles) {
    if (h.link.empty()) {
      FLING_CHECK(!robot, spec.file, h.where, h.name,
                  "in a robot scene every handle is a robot link (\"link\"); prescribed paths and robot links "
                  "cannot be mixed yet");
      frames0.push_back(handle_pose(h, 0.0));
      handle_links.push_back(-1);
    } else {
      FLING_CHECK(robot, spec.file, h.where + "/link", h.link, "a robot-link handle needs a \"robot\"");
      int link = -1;
      try {
        link = link_id(*robot, h.link);
      } catch (const InputError& e) {
        throw InputError(spec.file, h.where + "/link", h.link, e.what());
      }
      frames0.push_back(link_frame(robot_data, link));
      handle_links.push_back(link);
    }
  }
  std::vector<Coupling> couplings;
  for (const AttachmentSpec& a : spec.attachments) {
    const int h = find_handle(spec, a.handle, a.where);
    for (int node : select(scene, a.nodes, a.where + "/nodes")) {
      const Vec3 p = scene.mesh.rest.row(node).transpose();
      couplings.push_back({node, static_cast<int>(scene.anchor_points.size()), a.weight});
      scene.anchor_points.push_back({h, frames0[h].inverse() * p});
    }
  }
  if (!couplings.empty()) system.terms.push_back(std::make_shared<CouplingEnergy>(couplings));
  std::vector<Cable> cables;
  for (const CableSpec& c : spec.cables) {
    const int h = find_handle(spec, c.handle, c.where);
    FLING_CHECK(c.node >= 0 && c.node < scene.mesh.num_nodes(), spec.file, c.where + "/node", std::to_string(c.node),
                "node index out of range [0, ", scene.mesh.num_nodes(), ")");
    const double length = c.rest_length.value_or((scene.mesh.rest.row(c.node).transpose() - c.anchor).norm());
    FLING_CHECK(length > 0, spec.file, c.where + "/rest_length", std::to_string(length), "must be positive");
    cables.push_back({c.node, static_cast<int>(scene.anchor_points.size()), length, c.stiffness, c.transition});
    scene.anchor_points.push_back({h, frames0[h].inverse() * c.anchor});
  }
  if (!cables.empty()) system.terms.push_back(std::make_shared<CableEnergy>(cables));
  system.num_anchors = static_cast<int>(scene.anchor_points.size());
  if (robot) {
    std::vector<RobotPoint> points;
    for (const AnchorPoint& p : scene.anchor_points) points.push_back({handle_links[p.handle], p.local});
    scene.robot = robot;
    scene.robot_points = std::make_shared<const RobotPoints>(robot, points);
  }

  try {
    scene.model = std::make_shared<const StepModel>(
        std::move(system), spec.scheme.with_damping(spec.damping, spec.time_step), spec.time_step, spec.newton);
  } catch (const InputError& e) {
    throw e.located(spec.file);
  }

  VecX x0(scene.mesh.rest.size());
  for (int i = 0; i < scene.mesh.num_nodes(); ++i) x0.segment<3>(3 * i) = scene.mesh.rest.row(i).transpose();
  if (spec.initial_state == InitialState::equilibrium) {
    StepData data(*scene.model);
    const StepStatus status = solve_static_equilibrium(*scene.model, x0, scene.anchors_at(0.0), data);
    FLING_CHECK(status == StepStatus::converged, spec.file, "/initial_state", "equilibrium",
                "the static equilibrium did not converge (", to_string(status), " after ", data.iterations,
                " Newton iterations, |g| = ", data.residual_norm,
                " N); is the object held or supported? Use \"rest\" to start from the rest shape");
    x0 = data.x;
    scene.equilibrium_iterations = data.iterations;
  }
  scene.initial_history = history_at_rest(x0, spec.scheme);
  return scene;
}

Scene load_scene(const std::string& path) { return build_scene(read_scene(path)); }

Scene load_scene(const std::string& path, const std::string& material) {
  SceneSpec spec = read_scene(path);
  if (!material.empty()) apply_material_override(spec, material);
  return build_scene(spec);
}

}  // namespace fling
