// SPDX-License-Identifier: MIT
// JSON → SceneSpec. The only place (with apps/) that sees JSON.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "fling/core/input_file.hpp"
#include "fling/core/limits.hpp"
#include "fling/scene/json_reader.hpp"
#include "fling/scene/material_override.hpp"
#include "fling/scene/overrides_reader.hpp"
#include "fling/scene/scene_readers.hpp"
#include "fling/scene/scene_spec.hpp"

namespace fling {

NodeSelector scene_detail::read_selector(const JsonObject& parent, const std::string& key) {
  const json& v = parent.raw(key);
  if (v.is_string()) return NodeSetName{v.get<std::string>()};
  if (v.is_array()) {
    NodeIndexList list;
    for (const auto& e : v) {
      int index = 0;
      if (!scene_detail::fits_int(e, index)) throw parent.error(key, "a node list holds integer node indices");
      list.indices.push_back(index);
    }
    return list;
  }
  const JsonObject o(v, parent.file(), parent.field(key));
  NodeSelector sel;
  if (o.has("indices")) {
    sel = NodeIndexList{o.integers("indices")};
  } else if (o.has("box")) {
    const JsonObject box = o.object("box");
    sel = NodeBox{box.vec3("min"), box.vec3("max")};
    box.finish();
  } else if (o.has("set")) {
    sel = NodeSetName{o.string("set")};
  } else {
    throw InputError(parent.file(), parent.field(key), show(v),
                     "a node selection is a set name, a list of indices, {\"indices\": [...]}, "
                     "{\"box\": {\"min\": [...], \"max\": [...]}} or {\"set\": name}");
  }
  o.finish();
  return sel;
}

namespace {

using scene_detail::json;
using scene_detail::JsonObject;
using scene_detail::read_selector;
using scene_detail::show;

void read_object(const JsonObject& o, ObjectSpec& spec) {
  if (o.has("point_mass")) {
    const JsonObject p = o.object("point_mass");
    spec.point_mass = p.positive("mass");
    spec.point_position = p.vec3("position");
    p.finish();
  } else {
    const JsonObject mesh = o.object("mesh");
    if (mesh.has("box") == mesh.has("file"))
      throw InputError(o.file(), mesh.pointer(), "", "give exactly one of \"box\" and \"file\"");
    if (mesh.has("box")) {
      const JsonObject box = mesh.object("box");
      const std::vector<int> n = box.integers("nodes");
      if (n.size() != 3 || n[0] < 2 || n[1] < 2 || n[2] < 2)
        throw box.error("nodes", "expected [nx, ny, nz], each at least 2");
      // Before anything is allocated: the node and tet counts must fit the int indices, the mesh the memory.
      const std::int64_t nodes = std::int64_t{n[0]} * n[1] * n[2];
      const std::int64_t tets = 6 * (std::int64_t{n[0]} - 1) * (n[1] - 1) * (n[2] - 1);
      const std::string shown_nodes = show(box.raw("nodes"));
      check_count(nodes, kMaxNodes, box.file(), box.field("nodes"), shown_nodes, "the number of nodes");
      check_count(tets, kMaxCount, box.file(), box.field("nodes"), shown_nodes, "the number of tets (6 per cell)");
      check_memory(static_cast<double>(nodes) * kBytesPerNode + static_cast<double>(tets) * kBytesPerTet, box.file(),
                   box.field("nodes"), shown_nodes, "a box mesh of " + std::to_string(nodes) + " nodes");
      BoxMeshSpec b;
      b.nodes = {n[0], n[1], n[2]};
      b.size = box.vec3("size");
      if ((b.size.array() <= 0).any()) throw box.error("size", "every extent must be positive");
      b.origin = box.vec3("origin", Vec3::Zero());
      box.finish();
      spec.box = b;
    } else {
      spec.mesh_file = mesh.string("file");
    }
    mesh.finish();
    spec.density = o.positive("density");
    const JsonObject mat = o.object("material");
    spec.shear_modulus = mat.positive("shear_modulus");
    spec.bulk_modulus = mat.number("bulk_modulus");
    if (spec.bulk_modulus < 0) throw mat.error("bulk_modulus", "must be non-negative");
    spec.viscosity = mat.number("viscosity", 0.0);
    if (!(spec.viscosity >= 0) || !std::isfinite(spec.viscosity)) throw mat.error("viscosity", "must be a finite number >= 0 (Pa·s)");
    spec.strain_rate_viscosity = mat.number("strain_rate_viscosity", 0.0);
    if (!(spec.strain_rate_viscosity >= 0) || !std::isfinite(spec.strain_rate_viscosity))
      throw mat.error("strain_rate_viscosity", "must be a finite number >= 0 (Pa·s)");
    mat.finish();
  }
  if (o.has("node_sets")) {
    const JsonObject sets = o.object("node_sets");
    for (const auto& [name, v] : sets.value().items()) spec.node_sets.emplace_back(name, read_selector(sets, name));
  }
  o.finish();
}

HandleSpec read_handle(const JsonObject& o) {
  HandleSpec h;
  h.where = o.pointer();
  h.name = o.string("name");
  if (o.has("link")) {  // carried by the robot
    h.link = o.string("link");
  } else if (o.has("position")) {  // a handle that does not move
    Keyframe k;
    k.position = o.vec3("position");
    k.rotation_rpy = o.vec3("rotation_rpy", Vec3::Zero());
    h.keyframes.push_back(k);
  } else {
    for (const JsonObject& k : o.array_of_objects("keyframes")) {
      Keyframe f;
      f.time = k.number("time");
      f.position = k.vec3("position");
      f.rotation_rpy = k.vec3("rotation_rpy", Vec3::Zero());
      k.finish();
      if (!h.keyframes.empty() && f.time <= h.keyframes.back().time)
        throw k.error("time", "keyframe times must increase strictly");
      if (h.keyframes.empty() && f.time != 0.0) throw k.error("time", "the first keyframe must be at time 0");
      h.keyframes.push_back(f);
    }
    if (h.keyframes.empty()) throw o.error("keyframes", "needs at least one keyframe");
    const std::string interpolation = o.string("interpolation", "smooth");
    if (interpolation != "smooth" && interpolation != "linear")
      throw o.error("interpolation", "expected \"smooth\" or \"linear\"");
    h.smooth = interpolation == "smooth";
  }
  o.finish();
  return h;
}

std::string resolve(const std::string& folder, const std::string& file) {
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(folder) / p;
  return p.lexically_normal().string();
}

/// "arms": names resolved through arms.json beside the URDF (arm name → joint names, in control order).
std::vector<std::string> read_arms(const JsonObject& r, const std::string& urdf) {
  const std::string arms_file = (std::filesystem::path(urdf).parent_path() / "arms.json").string();
  if (!is_regular_input_file(arms_file))
    throw r.error("arms", "needs " + arms_file + " (arm name -> joint names); or give \"controlled_joints\"");
  const json doc = scene_detail::parse_json_file(arms_file);
  const JsonObject arms(doc, arms_file, "");
  std::vector<std::string> joints;
  for (const std::string& arm : r.strings("arms")) {
    if (!arms.has(arm)) {
      std::string known;
      for (const auto& [name, v] : doc.items()) known += (known.empty() ? "" : ", ") + name;
      throw InputError(r.file(), r.field("arms"), arm, "no such arm in " + arms_file + " (known: " + known + ")");
    }
    for (const std::string& j : arms.strings(arm)) joints.push_back(j);
  }
  return joints;
}

RobotSpec read_robot(const JsonObject& r, const std::string& folder) {
  RobotSpec spec;
  spec.where = r.pointer();
  spec.urdf = resolve(folder, r.string("urdf"));
  if (r.has("arms") == r.has("controlled_joints"))
    throw InputError(r.file(), r.pointer(), "", "give exactly one of \"arms\" and \"controlled_joints\"");
  spec.controlled_joints = r.has("arms") ? read_arms(r, spec.urdf) : r.strings("controlled_joints");
  // initial_configuration: {joint: value} and/or {arm: [values in the arm's order]}.
  const JsonObject init = r.object("initial_configuration");
  std::vector<std::string> arm_names = r.has("arms") ? r.strings("arms") : std::vector<std::string>{};
  size_t offset = 0;
  std::vector<size_t> arm_offsets;
  if (!arm_names.empty()) {
    const std::string arms_file = (std::filesystem::path(spec.urdf).parent_path() / "arms.json").string();
    const json doc = scene_detail::parse_json_file(arms_file);
    for (const auto& arm : arm_names) {
      arm_offsets.push_back(offset);
      offset += doc.at(arm).size();
    }
  }
  for (const auto& [key, v] : init.value().items()) {
    const auto arm = std::find(arm_names.begin(), arm_names.end(), key);
    if (arm != arm_names.end()) {
      const size_t a = static_cast<size_t>(arm - arm_names.begin());
      const size_t begin = arm_offsets[a];
      const size_t end = a + 1 < arm_offsets.size() ? arm_offsets[a + 1] : spec.controlled_joints.size();
      const std::vector<double> values = init.numbers(key);
      if (values.size() != end - begin)
        throw init.error(key, "arm \"" + key + "\" has " + std::to_string(end - begin) + " joints, got " +
                                  std::to_string(values.size()) + " values");
      for (size_t j = begin; j < end; ++j) spec.initial.emplace_back(spec.controlled_joints[j], values[j - begin]);
    } else {
      spec.initial.emplace_back(key, init.number(key));
    }
  }
  if (r.has("fixed_joints")) {
    const JsonObject fixed = r.object("fixed_joints");
    for (const auto& [key, v] : fixed.value().items()) spec.fixed.emplace_back(key, fixed.number(key));
  }
  r.finish();
  return spec;
}

/// "control": {"tick": s, "iterations": N, "time_budget": s}
ControlSpec read_control(const JsonObject& o) {
  ControlSpec c;
  c.where = o.pointer();
  if (o.has("tick")) c.tick = o.positive("tick");
  if (o.has("iterations")) {
    c.iterations = o.integer("iterations");
    if (*c.iterations < 1) throw o.error("iterations", "must be at least 1");
  }
  if (o.has("time_budget")) {
    c.time_budget = o.number("time_budget");
    if (!(*c.time_budget >= 0) || !std::isfinite(*c.time_budget)) throw o.error("time_budget", "must be a time >= 0 s");
  }
  o.finish();
  return c;
}

/// "solver": {"ipopt": {name: value, …}}: option values as text, typed later by the solver's registry.
SolverSpec read_solver(const JsonObject& o) {
  SolverSpec spec;
  if (o.has("ipopt")) {
    const JsonObject ipopt = o.object("ipopt");
    for (const auto& [name, v] : ipopt.value().items()) {
      if (name == "comment" || name.starts_with("_")) continue;  // notes, as everywhere
      const json& value = ipopt.raw(name);
      std::string text;
      if (value.is_string()) {
        text = value.get<std::string>();
      } else if (value.is_boolean()) {
        text = value.get<bool>() ? "yes" : "no";
      } else if (value.is_number_unsigned()) {
        text = std::to_string(value.get<unsigned long long>());
      } else if (value.is_number_integer()) {
        text = std::to_string(value.get<long long>());
      } else if (value.is_number()) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.17g", value.get<double>());
        text = buffer;
      } else {
        throw ipopt.error(name, "an Ipopt option is a number, a string or a boolean");
      }
      spec.ipopt.push_back({name, text, ipopt.field(name)});
    }
  }
  if (o.has("max_iterations")) {
    spec.max_iterations = o.integer("max_iterations");
    if (*spec.max_iterations < 1) throw o.error("max_iterations", "must be at least 1");
  }
  if (o.has("ipopt_hessian")) {
    const std::string hessian = o.string("ipopt_hessian");
    if (hessian != "gauss_newton" && hessian != "full")
      throw o.error("ipopt_hessian", "expected \"gauss_newton\" or \"full\"");
    spec.ipopt_exact_hessian = hessian == "full";
  }
  if (o.has("ipopt_proximal")) {
    spec.ipopt_proximal = o.number("ipopt_proximal");
    if (spec.ipopt_proximal < 0) throw o.error("ipopt_proximal", "must be >= 0 (0: off)");
  }
  if (o.has("controls")) {
    const JsonObject controls = o.object("controls");
    if (controls.has("spline")) {
      const JsonObject spline = controls.object("spline");
      SplineSpec s;
      s.knot_spacing = spline.number("knot_spacing");
      if (!(s.knot_spacing > 0)) throw spline.error("knot_spacing", "the knot spacing must be > 0 (s)");
      s.where = spline.field("knot_spacing");
      spline.finish();
      spec.spline = s;
    }
    controls.finish();
  }
  if (o.has("accuracy")) {
    spec.accuracy = o.number("accuracy");
    if (!(*spec.accuracy > 0)) throw o.error("accuracy", "the accuracy tolerance must be > 0 (m; m/s for velocities)");
  }
  if (o.has("accuracy_levels")) {
    spec.accuracy_levels = o.integer("accuracy_levels");
    if (*spec.accuracy_levels < 1) throw o.error("accuracy_levels", "the accuracy loop needs at least 1 level");
  }
  if (o.has("export_rate")) {
    spec.export_rate = o.number("export_rate");
    if (!(*spec.export_rate > 0)) throw o.error("export_rate", "the export rate must be > 0 (Hz)");
  }
  o.finish();
  return spec;
}

SceneSpec read_scene_document(const json& doc, const std::string& path, const std::string& folder) {
  SceneSpec s;
  s.file = path;
  s.folder = folder;
  const JsonObject root(doc, path, "");
  s.name = root.string("name", std::filesystem::path(path).stem().string());
  s.description = root.string("description", "");
  read_object(root.object("object"), s.object);
  s.gravity = root.vec3("gravity", s.gravity);

  if (root.has("contact")) {
    for (const JsonObject& c : root.array_of_objects("contact")) {
      ContactSpec spec;
      spec.where = c.pointer();
      const Vec3 normal = c.vec3("normal", Vec3::UnitZ());
      if (normal.norm() < 1e-12) throw c.error("normal", "must be a non-zero vector");
      spec.plane.normal = normal.normalized();
      spec.plane.offset = spec.plane.normal.dot(c.vec3("point", Vec3::Zero()));
      spec.plane.stiffness = c.positive("stiffness", spec.plane.stiffness);
      spec.plane.transition = c.positive("transition", spec.plane.transition);
      if (c.has("nodes")) spec.nodes = read_selector(c, "nodes");
      c.finish();
      s.contacts.push_back(spec);
    }
  }
  if (root.has("robot")) s.robot = read_robot(root.object("robot"), s.folder);
  if (root.has("controls")) {
    const JsonObject c = root.object("controls");
    s.controls_csv = resolve(s.folder, c.string("csv"));
    c.finish();
    if (!s.robot) throw root.error("controls", "joint-angle controls need a \"robot\"");
  }
  if (root.has("handles"))
    for (const JsonObject& h : root.array_of_objects("handles")) s.handles.push_back(read_handle(h));
  if (root.has("attachments")) {
    for (const JsonObject& a : root.array_of_objects("attachments")) {
      AttachmentSpec spec;
      spec.where = a.pointer();
      spec.nodes = read_selector(a, "nodes");
      spec.handle = a.string("handle");
      spec.weight = a.positive("weight", spec.weight);
      a.finish();
      s.attachments.push_back(spec);
    }
  }
  if (root.has("cables")) {
    for (const JsonObject& c : root.array_of_objects("cables")) {
      CableSpec spec;
      spec.where = c.pointer();
      spec.node = c.integer("node", 0);
      spec.handle = c.string("handle");
      spec.anchor = c.vec3("anchor");
      if (c.has("rest_length")) spec.rest_length = c.positive("rest_length");
      spec.stiffness = c.positive("stiffness", spec.stiffness);
      spec.transition = c.number("transition", spec.transition);
      if (!(spec.transition >= 0)) throw c.error("transition", "must be >= 0 (0: the plain quadratic, C1)");
      c.finish();
      s.cables.push_back(spec);
    }
  }
  if (root.has("integrator")) {
    const JsonObject in = root.object("integrator");
    s.scheme = parse_bdf_scheme(in.string("scheme", s.scheme.name), in.field("scheme"));
    s.time_step = in.positive("time_step", s.time_step);
    s.damping = in.number("damping", s.damping);
    if (!(s.damping >= 0) || !std::isfinite(s.damping)) throw in.error("damping", "must be a finite number >= 0 (1/s)");
    s.steps = in.integer("steps", s.steps);
    if (s.steps < 1) throw in.error("steps", "must be at least 1");
    check_count(s.steps, kMaxSteps, path, in.field("steps"), std::to_string(s.steps), "the number of steps");
    in.finish();
  }
  if (root.has("newton")) {
    const JsonObject n = root.object("newton");
    s.newton.tolerance = n.positive("tolerance", s.newton.tolerance);
    s.newton.max_iterations = n.integer("max_iterations", s.newton.max_iterations);
    s.newton.max_line_search = n.integer("max_line_search", s.newton.max_line_search);
    const std::string hessian = n.string("hessian", "exact");
    if (hessian != "exact" && hessian != "projected") throw n.error("hessian", "expected \"exact\" or \"projected\"");
    s.newton.hessian = hessian == "exact" ? HessianMode::exact : HessianMode::projected;
    s.newton.linear_solver = parse_linear_solver(n.string("linear_solver", "automatic"), n.field("linear_solver"));
    s.newton.branch_selection_depth = n.integer("branch_selection_depth", s.newton.branch_selection_depth);
    s.newton.chord_contraction = n.number("chord_contraction", s.newton.chord_contraction);
    n.finish();
    try {
      s.newton.validate("/newton");
    } catch (const InputError& e) {
      throw e.located(path);
    }
  }
  if (root.has("objective")) s.objective = scene_detail::read_objective(root.object("objective"));
  if (root.has("solver")) s.solver = read_solver(root.object("solver"));
  if (root.has("robust")) s.robust = scene_detail::read_robust(root.object("robust"));
  if (root.has("control")) s.control = read_control(root.object("control"));
  const std::string init = root.string("initial_state", "equilibrium");
  if (init != "equilibrium" && init != "rest") throw root.error("initial_state", "expected \"equilibrium\" or \"rest\"");
  s.initial_state = init == "equilibrium" ? InitialState::equilibrium : InitialState::rest;
  if (root.has("material_override")) {  // identified parameters (`fling identify`'s identified.json) win
    const std::string file = resolve(s.folder, root.string("material_override"));
    if (!std::filesystem::is_regular_file(file)) throw root.error("material_override", "file not found: " + file);
    apply_material_override(s, file);
  }
  root.finish();
  return s;
}

}  // namespace

namespace {

constexpr int kMaxExtendsDepth = 8;

/// The scene document of `path` with its "extends" chain applied: the base file's document (its own chain
/// first), then this file's as a JSON merge patch (RFC 7386: objects merge key by key, anything else —
/// arrays included — replaces, null deletes). `chain` holds the files above, to name a cycle.
json extended_document(const std::string& path, std::vector<std::string>& chain) {
  json doc = scene_detail::parse_json_file(path, "scene file");  // regular, bounded
  if (!doc.is_object() || !doc.contains("extends")) return doc;
  const json& base_value = doc["extends"];
  if (!base_value.is_string() || base_value.get<std::string>().empty())
    throw InputError(path, "/extends", base_value.dump(), "must be the path of the base scene file");
  const std::string base = resolve(std::filesystem::path(path).parent_path().string(), base_value.get<std::string>());
  const std::string key = std::filesystem::weakly_canonical(base).string();
  chain.push_back(std::filesystem::weakly_canonical(path).string());
  if (std::find(chain.begin(), chain.end(), key) != chain.end())
    throw InputError(path, "/extends", base, "the scenes extend each other in a cycle");
  if (static_cast<int>(chain.size()) > kMaxExtendsDepth)
    throw InputError(path, "/extends", base, "more than " + std::to_string(kMaxExtendsDepth) + " levels of extends");
  if (!std::filesystem::is_regular_file(base)) throw InputError(path, "/extends", base, "file not found");
  json merged = extended_document(base, chain);
  doc.erase("extends");
  merged.merge_patch(doc);
  return merged;
}

}  // namespace

SceneSpec read_scene(const std::string& path) {
  try {
    std::vector<std::string> chain;
    return read_scene_document(extended_document(path, chain), path, std::filesystem::path(path).parent_path().string());
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.located(path);
    throw;
  }
}

SceneSpec read_scene_text(const std::string& text, const std::string& name, const std::string& folder) {
  try {
    return read_scene_document(scene_detail::parse_json_text(text, name), name, folder);
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.located(name);
    throw;
  }
}

}  // namespace fling
