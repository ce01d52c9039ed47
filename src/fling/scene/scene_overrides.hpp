// SPDX-License-Identifier: MIT
#pragma once
/// Changes to a scene's physical parameters: what a plant (reality, execute_plan) or a robust plan's model
/// variant differs in from the nominal scene. Each parameter is either set to a value or scaled; unset
/// parameters stay as the scene has them. No JSON here (scene_overrides_json.cpp reads them).
#include <optional>
#include <string>

#include "fling/core/types.hpp"

namespace fling {

struct SceneSpec;

/// One parameter: `value` replaces it, else it is multiplied by `scale`.
struct ParameterOverride {
  std::optional<double> value;
  double scale = 1.0;
  double applied_to(double nominal) const { return value ? *value : scale * nominal; }
};

struct SceneOverrides {
  std::string name;                                ///< for reports (a robust variant's name)
  std::optional<ParameterOverride> density;        ///< kg/m³ (a point mass: its mass, by the same scale)
  std::optional<ParameterOverride> shear_modulus;  ///< μ, Pa
  std::optional<ParameterOverride> bulk_modulus;   ///< κ, Pa
  std::optional<double> stiffness_scale;           ///< scales μ and κ together (after the two above)
  std::optional<ParameterOverride> damping;        ///< ζ, 1/s (mass-proportional)
  std::optional<ParameterOverride> coupling_weight;  ///< every attachment's w of Eq. 3, N/m
  std::optional<ParameterOverride> cable_stiffness;  ///< every cable's stiffness, N/m
  std::optional<Vec3> gravity;                     ///< m/s²
  std::string where;                               ///< JSON pointer, for errors
  bool empty() const {
    return !density && !shear_modulus && !bulk_modulus && !stiffness_scale && !damping && !coupling_weight &&
           !cable_stiffness && !gravity;
  }
};

/// `spec` with `overrides` applied. Throws InputError (naming `file` and the field under overrides.where) when
/// a result is not a valid parameter (non-positive density or modulus, negative damping, ...).
SceneSpec apply_overrides(const SceneSpec& spec, const SceneOverrides& overrides, const std::string& file);

}  // namespace fling
