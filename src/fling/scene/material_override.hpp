// SPDX-License-Identifier: MIT
#pragma once
/// Material parameters as scene fields: the one place that maps each identifiable parameter
/// (ident/material_parameters.hpp) to the SceneSpec field it sets, used by `fling identify` (to simulate with
/// a trial θ) and by scenes that include an identified parameter file (`"material_override": "FILE"`, whose
/// JSON is `{"parameters": {"shear_modulus": …, …}}`, as `fling identify` writes it).
#include <string>
#include <utility>
#include <vector>

#include "fling/ident/material_parameters.hpp"
#include "fling/scene/scene_spec.hpp"

namespace fling {

/// The parameter's value in the scene: density, μ, κ, ζ, η (either viscosity); coupling: the first attachment's weight; cable:
/// the first cable's stiffness. Throws InputError (naming the scene) when the scene has no such field
/// (a point mass has no density, no attachment means no coupling).
double material_parameter(const SceneSpec& spec, MaterialParameter p);
/// Sets it; coupling (cable) scales every attachment's weight (cable's stiffness) by value / the first one's.
void set_material_parameter(SceneSpec& spec, MaterialParameter p, double value);

/// Reads a parameter file {"parameters": {name: value, …}}; errors name the file and the parameter.
std::vector<std::pair<MaterialParameter, double>> read_material_override(const std::string& path);
/// Sets every parameter of the file `path` in `spec` (read_material_override, set_material_parameter).
void apply_material_override(SceneSpec& spec, const std::string& path);

}  // namespace fling
