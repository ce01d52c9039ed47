// SPDX-License-Identifier: MIT
#include "fling/scene/scene_overrides.hpp"

#include <cmath>

#include "fling/core/error.hpp"
#include "fling/scene/scene_spec.hpp"

namespace fling {
namespace {

double checked(double v, bool positive, const std::string& file, const std::string& field) {
  FLING_CHECK(std::isfinite(v) && (positive ? v > 0 : v >= 0), file, field, std::to_string(v),
              positive ? "the overridden value must be a finite number > 0" : "the overridden value must be a finite number >= 0");
  return v;
}

}  // namespace

SceneSpec apply_overrides(const SceneSpec& spec, const SceneOverrides& o, const std::string& file) {
  SceneSpec s = spec;
  const std::string& w = o.where;
  if (o.density) {
    if (s.object.point_mass) {
      // A point mass has no density: a scale applies to its mass.
      FLING_CHECK(!o.density->value, file, w + "/density", std::to_string(o.density->value.value_or(0)),
                  "a point-mass object has no density: give {\"scale\": s}");
      s.object.point_mass = checked(o.density->scale * *s.object.point_mass, true, file, w + "/density");
    } else {
      s.object.density = checked(o.density->applied_to(s.object.density), true, file, w + "/density");
    }
  }
  const bool material = o.shear_modulus || o.bulk_modulus || o.stiffness_scale;
  FLING_CHECK(!material || !s.object.point_mass, file, w, "", "a point-mass object has no material to override");
  if (o.shear_modulus)
    s.object.shear_modulus = checked(o.shear_modulus->applied_to(s.object.shear_modulus), true, file, w + "/shear_modulus");
  if (o.bulk_modulus)
    s.object.bulk_modulus = checked(o.bulk_modulus->applied_to(s.object.bulk_modulus), false, file, w + "/bulk_modulus");
  if (o.stiffness_scale) {
    s.object.shear_modulus = checked(*o.stiffness_scale * s.object.shear_modulus, true, file, w + "/stiffness");
    s.object.bulk_modulus = checked(*o.stiffness_scale * s.object.bulk_modulus, false, file, w + "/stiffness");
  }
  if (o.damping) s.damping = checked(o.damping->applied_to(s.damping), false, file, w + "/damping");
  if (o.coupling_weight) {
    FLING_CHECK(!s.attachments.empty(), file, w + "/coupling_weight", "", "the scene has no attachments");
    for (AttachmentSpec& a : s.attachments)
      a.weight = checked(o.coupling_weight->applied_to(a.weight), true, file, w + "/coupling_weight");
  }
  if (o.cable_stiffness) {
    FLING_CHECK(!s.cables.empty(), file, w + "/cable_stiffness", "", "the scene has no cables");
    for (CableSpec& c : s.cables) c.stiffness = checked(o.cable_stiffness->applied_to(c.stiffness), true, file, w + "/cable_stiffness");
  }
  if (o.gravity) s.gravity = *o.gravity;
  return s;
}

}  // namespace fling
