// SPDX-License-Identifier: MIT
#include "fling/scene/material_override.hpp"

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/scene/json_reader.hpp"

namespace fling {
namespace {

void require_mesh(const SceneSpec& spec, MaterialParameter p) {
  FLING_CHECK(!spec.object.point_mass, spec.file, "/object", std::string(to_string(p)),
              "a point mass has no material (its mass is object/point_mass/mass)");
}

}  // namespace

double material_parameter(const SceneSpec& spec, MaterialParameter p) {
  switch (p) {
    case MaterialParameter::density: require_mesh(spec, p); return spec.object.density;
    case MaterialParameter::shear_modulus: require_mesh(spec, p); return spec.object.shear_modulus;
    case MaterialParameter::bulk_modulus: require_mesh(spec, p); return spec.object.bulk_modulus;
    case MaterialParameter::viscosity: require_mesh(spec, p); return spec.object.viscosity;
    case MaterialParameter::strain_rate_viscosity: require_mesh(spec, p); return spec.object.strain_rate_viscosity;
    case MaterialParameter::damping: return spec.damping;
    case MaterialParameter::coupling:
      FLING_CHECK(!spec.attachments.empty(), spec.file, "/attachments", "coupling", "the scene has no attachments");
      return spec.attachments.front().weight;
    case MaterialParameter::cable:
      FLING_CHECK(!spec.cables.empty(), spec.file, "/cables", "cable", "the scene has no cables");
      return spec.cables.front().stiffness;
  }
  return 0;
}

void set_material_parameter(SceneSpec& spec, MaterialParameter p, double value) {
  FLING_CHECK(std::isfinite(value) && value >= 0, spec.file, std::string(to_string(p)), std::to_string(value),
              "must be a finite number >= 0");
  const double old = material_parameter(spec, p);
  switch (p) {
    case MaterialParameter::density: spec.object.density = value; return;
    case MaterialParameter::shear_modulus: spec.object.shear_modulus = value; return;
    case MaterialParameter::bulk_modulus: spec.object.bulk_modulus = value; return;
    case MaterialParameter::viscosity: spec.object.viscosity = value; return;
    case MaterialParameter::strain_rate_viscosity: spec.object.strain_rate_viscosity = value; return;
    case MaterialParameter::damping: spec.damping = value; return;
    case MaterialParameter::coupling:
      for (AttachmentSpec& a : spec.attachments) a.weight *= value / old;
      return;
    case MaterialParameter::cable:
      for (CableSpec& c : spec.cables) c.stiffness *= value / old;
      return;
  }
}

std::vector<std::pair<MaterialParameter, double>> read_material_override(const std::string& path) {
  const scene_detail::json doc = scene_detail::parse_json_file(path);
  const scene_detail::JsonObject root(doc, path, "");
  const scene_detail::JsonObject params = root.object("parameters");
  std::vector<std::pair<MaterialParameter, double>> out;
  for (const auto& [name, value] : params.value().items()) {
    const MaterialParameter p = parse_material_parameter(name, path);
    const double v = params.number(name);
    if (!(v >= 0) || !std::isfinite(v)) throw params.error(name, "must be a finite number >= 0");
    out.emplace_back(p, v);
  }
  // The rest of the file (standard errors, provenance) is for people.
  for (const auto& [key, value] : doc.items())
    if (key != "parameters") root.raw(key);
  root.finish();
  return out;
}

void apply_material_override(SceneSpec& spec, const std::string& path) {
  for (const auto& [p, value] : read_material_override(path)) set_material_parameter(spec, p, value);
}

}  // namespace fling
