// SPDX-License-Identifier: MIT
// JSON → ObjectiveSpec (the scene's "objective" section). Checks types and ranges; what needs the built
// scene (the step grid, node selections, the robot) is checked by build_objective.
#include "fling/scene/json_reader.hpp"
#include "fling/scene/scene_readers.hpp"

namespace fling::scene_detail {
namespace {

double weight_of(const JsonObject& o, double fallback) {
  const double w = o.number("weight", fallback);
  if (w < 0) throw o.error("weight", "must be non-negative");
  return w;
}

/// "step": k | "final", or "time": t | "final" (exactly one).
StepSpec read_when(const JsonObject& o) {
  if (o.has("step") == o.has("time"))
    throw InputError(o.file(), o.pointer(), "", "give exactly one of \"step\" and \"time\"");
  const std::string key = o.has("step") ? "step" : "time";
  StepSpec when;
  when.where = o.field(key);
  const json& v = o.raw(key);
  if (v.is_string()) {
    if (v.get<std::string>() != "final") throw o.error(key, "expected a number or \"final\"");
    when.kind = StepSpec::Kind::final;
  } else if (key == "step") {
    if (!scene_detail::fits_int(v, when.step)) throw o.error(key, "expected an integer step index or \"final\"");
    when.kind = StepSpec::Kind::step;
  } else {
    when.kind = StepSpec::Kind::time;
    when.time = o.number(key);
  }
  return when;
}

std::vector<Vec3> read_points(const JsonObject& o, const std::string& key) {
  const json& a = o.raw(key);
  if (!a.is_array() || a.empty()) throw o.error(key, "expected a non-empty array of [x, y, z]");
  std::vector<Vec3> out;
  for (const json& p : a) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputError(o.file(), o.field(key) + "/" + std::to_string(out.size()), show(p), "expected [x, y, z]");
    out.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return out;
}

JointRegularizerSpec read_regularizer(const JsonObject& o) {
  JointRegularizerSpec r;
  r.where = o.pointer();
  r.weight = weight_of(o, r.weight);
  o.finish();
  return r;
}

}  // namespace

ObjectiveSpec read_objective(const JsonObject& o) {
  ObjectiveSpec spec;
  spec.where = o.pointer();
  if (o.has("targets")) {
    for (const JsonObject& t : o.array_of_objects("targets")) {
      TargetSpec s;
      s.where = t.pointer();
      s.name = t.string("name", s.name);
      s.nodes = read_selector(t, "nodes");
      s.when = read_when(t);
      s.position = t.vec3("position");
      s.weight = weight_of(t, s.weight);
      t.finish();
      spec.targets.push_back(s);
    }
  }
  if (o.has("placements")) {
    for (const JsonObject& p : o.array_of_objects("placements")) {
      PlacementSpec s;
      s.where = p.pointer();
      s.name = p.string("name", s.name);
      s.nodes = read_selector(p, "nodes");
      s.when = read_when(p);
      s.positions = read_points(p, "positions");
      s.weight = weight_of(p, s.weight);
      p.finish();
      spec.placements.push_back(s);
    }
  }
  if (o.has("velocities")) {
    for (const JsonObject& v : o.array_of_objects("velocities")) {
      VelocitySpec s;
      s.where = v.pointer();
      s.name = v.string("name", s.name);
      s.nodes = read_selector(v, "nodes");
      s.when = read_when(v);
      if (v.has("target") == v.has("maximize_along"))
        throw InputError(v.file(), v.pointer(), "", "give exactly one of \"target\" and \"maximize_along\"");
      if (v.has("target")) s.target = v.vec3("target");
      if (v.has("maximize_along")) {
        s.maximize_along = v.vec3("maximize_along");
        if (s.maximize_along->norm() < 1e-12) throw v.error("maximize_along", "must be a non-zero vector");
      }
      s.weight = weight_of(v, s.weight);
      v.finish();
      spec.velocities.push_back(s);
    }
  }
  if (o.has("joint_acceleration")) spec.joint_acceleration = read_regularizer(o.object("joint_acceleration"));
  if (o.has("joint_velocity")) spec.joint_velocity = read_regularizer(o.object("joint_velocity"));
  if (o.has("joint_limits")) {
    const JsonObject l = o.object("joint_limits");
    JointLimitSpec s;
    s.where = l.pointer();
    s.weight = weight_of(l, s.weight);
    s.margin = l.number("margin", s.margin);
    if (s.margin < 0) throw l.error("margin", "must be non-negative");
    s.velocity = l.boolean("velocity", s.velocity);
    s.velocity_margin = l.number("velocity_margin", s.velocity_margin);
    if (!(s.velocity_margin >= 0 && s.velocity_margin < 1))
      throw l.error("velocity_margin", "must be in [0, 1) (a fraction of each velocity limit)");
    s.transition = l.number("transition", s.transition);
    if (!(s.transition >= 0)) throw l.error("transition", "must be non-negative (0: the plain quadratic, C1)");
    l.finish();
    spec.joint_limits = s;
  }
  o.finish();
  return spec;
}

}  // namespace fling::scene_detail
