// SPDX-License-Identifier: MIT
#pragma once
/// Readers of override objects (plants, robust variants). Internal to scene/.
#include "fling/scene/json_reader.hpp"
#include "fling/scene/robust_spec.hpp"
#include "fling/scene/scene_overrides.hpp"

namespace fling::scene_detail {

/// An override object: density, shear_modulus, bulk_modulus, damping, coupling_weight, cable_stiffness (each a
/// number or {"scale": s}), stiffness ({"scale": s}: both moduli), gravity ([x, y, z]); `allow_name` also
/// accepts "name". Unknown keys are errors.
SceneOverrides read_overrides(const JsonObject& o, bool allow_name);

/// The scene's "robust" section.
RobustSpec read_robust(const JsonObject& o);

}  // namespace fling::scene_detail
