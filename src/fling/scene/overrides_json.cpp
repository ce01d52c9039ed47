// SPDX-License-Identifier: MIT
// JSON → SceneOverrides, RobustSpec, PlantSpec.
#include <cmath>

#include "fling/scene/overrides_reader.hpp"
#include "fling/scene/plant_spec.hpp"
#include "fling/scene/scene_readers.hpp"

namespace fling {
namespace scene_detail {
namespace {

/// A number, or {"scale": s} with s > 0.
ParameterOverride read_parameter(const JsonObject& parent, const std::string& key) {
  const json& v = parent.raw(key);
  ParameterOverride p;
  if (v.is_number()) {
    p.value = v.get<double>();
    if (!std::isfinite(*p.value)) throw parent.error(key, "must be a finite number");
    return p;
  }
  if (!v.is_object()) throw parent.error(key, "expected a number (the plant's value) or {\"scale\": s}");
  const JsonObject o(v, parent.file(), parent.field(key));
  p.scale = o.positive("scale");
  o.finish();
  return p;
}

/// One number or a list of numbers, each > 0.
std::vector<double> read_positive_list(const JsonObject& o, const std::string& key) {
  const json& v = o.raw(key);
  std::vector<double> out;
  if (v.is_number()) out.push_back(v.get<double>());
  else if (v.is_array()) out = o.numbers(key);
  else throw o.error(key, "expected a number or a list of numbers, s");
  if (out.empty()) throw o.error(key, "the list is empty");
  for (double d : out)
    if (!(d > 0) || !std::isfinite(d)) throw o.error(key, "every value must be a finite number > 0 (s)");
  return out;
}

}  // namespace

SceneOverrides read_overrides(const JsonObject& o, bool allow_name) {
  SceneOverrides s;
  s.where = o.pointer();
  if (allow_name) s.name = o.string("name", "");
  if (o.has("density")) s.density = read_parameter(o, "density");
  if (o.has("shear_modulus")) s.shear_modulus = read_parameter(o, "shear_modulus");
  if (o.has("bulk_modulus")) s.bulk_modulus = read_parameter(o, "bulk_modulus");
  if (o.has("stiffness")) {
    const JsonObject st = o.object("stiffness");
    s.stiffness_scale = st.positive("scale");
    st.finish();
  }
  if (o.has("damping")) s.damping = read_parameter(o, "damping");
  if (o.has("coupling_weight")) s.coupling_weight = read_parameter(o, "coupling_weight");
  if (o.has("cable_stiffness")) s.cable_stiffness = read_parameter(o, "cable_stiffness");
  if (o.has("gravity")) s.gravity = o.vec3("gravity");
  o.finish();
  return s;
}

RobustSpec read_robust(const JsonObject& o) {
  RobustSpec r;
  r.where = o.pointer();
  if (!o.has("variants") || !o.raw("variants").is_array())
    throw o.error("variants", "expected a list of override objects (at least one; {} is the nominal model)");
  const std::vector<JsonObject> variants = o.array_of_objects("variants");
  if (variants.empty()) throw o.error("variants", "the variant list is empty: give at least one ({} is the nominal model)");
  for (size_t i = 0; i < variants.size(); ++i) {
    r.variants.push_back(read_overrides(variants[i], true));
    if (r.variants.back().name.empty()) r.variants.back().name = "variant_" + std::to_string(i);
  }
  const std::string aggregate = o.string("aggregate", "mean");
  if (aggregate == "mean") r.aggregate = RobustAggregate::mean;
  else if (aggregate == "smooth_max") r.aggregate = RobustAggregate::smooth_max;
  else throw o.error("aggregate", "expected \"mean\" or \"smooth_max\"");
  r.sharpness = o.positive("sharpness", r.sharpness);
  o.finish();
  return r;
}

namespace {

double fraction(const JsonObject& o, const std::string& key) {
  const double v = o.number(key, 0.0);
  if (!(v >= 0 && v < 0.5)) throw o.error(key, "must lie in [0, 0.5) (the fraction of samples lost)");
  return v;
}

double non_negative(const JsonObject& o, const std::string& key, double fallback, const char* unit) {
  const double v = o.number(key, fallback);
  if (!(v >= 0) || !std::isfinite(v)) throw o.error(key, std::string("must be a finite number >= 0 (") + unit + ")");
  return v;
}

RecordingSpec read_recording(const JsonObject& o) {
  RecordingSpec r;
  if (o.has("mocap")) {
    const JsonObject m = o.object("mocap");
    r.mocap.rate = m.positive("rate", r.mocap.rate);
    r.mocap.rotation = m.vec3("rotation", r.mocap.rotation);
    r.mocap.translation = m.vec3("translation", r.mocap.translation);
    if (!r.mocap.rotation.allFinite()) throw m.error("rotation", "must be three finite numbers (a rotation vector, rad)");
    if (!r.mocap.translation.allFinite()) throw m.error("translation", "must be three finite numbers (m)");
    r.mocap.clock_offset = m.number("clock_offset", 0.0);
    if (!std::isfinite(r.mocap.clock_offset)) throw m.error("clock_offset", "must be a finite number (s)");
    r.mocap.noise = non_negative(m, "noise", 0.0, "m");
    r.mocap.dropout = fraction(m, "dropout");
    r.mocap.gap = m.positive("gap", r.mocap.gap);
    m.finish();
  }
  if (o.has("encoders")) {
    const JsonObject e = o.object("encoders");
    r.encoders.rate = e.positive("rate", r.encoders.rate);
    r.encoders.noise = non_negative(e, "noise", 0.0, "rad");
    r.encoders.dropout = fraction(e, "dropout");
    e.finish();
  }
  r.before = non_negative(o, "before", r.before, "s");
  o.finish();
  return r;
}

PlantSpec read_plant_document(const json& doc, const std::string& file) {
  const JsonObject root(doc, file, "");
  PlantSpec p;
  p.file = file;
  p.name = root.string("name", "plant");
  if (root.has("overrides")) p.overrides = read_overrides(root.object("overrides"), false);
  if (root.has("tracking")) {
    const JsonObject t = root.object("tracking");
    if (t.has("delay")) p.tracking.delay = read_positive_list(t, "delay");
    if (t.has("lag")) p.tracking.lag = read_positive_list(t, "lag");
    t.finish();
  }
  if (root.has("noise")) {
    const JsonObject n = root.object("noise");
    p.noise.position = n.number("position", 0.0);
    if (!(p.noise.position >= 0) || !std::isfinite(p.noise.position)) throw n.error("position", "must be a finite number >= 0 (m)");
    const int seed = n.integer("seed", 1);
    if (seed < 0) throw n.error("seed", "must be >= 0");
    p.noise.seed = static_cast<std::uint64_t>(seed);
    n.finish();
  }
  p.refine = root.integer("refine", p.refine);
  if (p.refine < 1) throw root.error("refine", "must be at least 1 (the plant's step is h/refine)");
  if (root.has("recording")) p.recording = read_recording(root.object("recording"));
  if (root.has("disturbances")) {
    if (!root.raw("disturbances").is_array()) throw root.error("disturbances", "expected a list of impulses");
    for (const JsonObject& d : root.array_of_objects("disturbances")) {
      ImpulseSpec s;
      s.where = d.pointer();
      s.nodes = read_selector(d, "nodes");
      s.time = d.positive("time");
      s.impulse = d.vec3("impulse");
      if (!s.impulse.allFinite()) throw d.error("impulse", "must be three finite numbers (N·s)");
      d.finish();
      p.disturbances.push_back(s);
    }
  }
  root.finish();
  return p;
}

}  // namespace
}  // namespace scene_detail

PlantSpec read_plant(const std::string& path) {
  try {
    return scene_detail::read_plant_document(scene_detail::parse_json_file(path), path);
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.located(path);
    throw;
  }
}

PlantSpec read_plant_text(const std::string& text, const std::string& name) {
  try {
    return scene_detail::read_plant_document(scene_detail::parse_json_text(text, name), name);
  } catch (const InputError& e) {
    if (e.file().empty()) throw e.located(name);
    throw;
  }
}

}  // namespace fling
