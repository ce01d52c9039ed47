// SPDX-License-Identifier: MIT
#pragma once
/// The parameters material identification fits, and how the step residual g (sim/step_model.hpp) depends on
/// each: ∂g_i/∂θ for every step and ∂(∇W)/∂θ at a static equilibrium. Each is exact:
///   shear / bulk modulus   Eq. 1 is linear in μ and κ: ∂∇W/∂μ = ∇W_el at (1, 0), ∂∇W/∂κ at (0, 1);
///   density ρ              M and gravity are ∝ ρ: (Σ_l (c_l/h²) M x_{i+1−l} + ∇W_gravity)/ρ;
///   damping ζ              c_l = c_l⁰ + ζ h b_l: Σ_l (b_l/h) M x_{i+1−l};
///   viscosity η            D ∝ η: D Σ_l (b_l/h) x_{i+1−l} / η;
///   coupling, cable        every attachment's w (every cable's k) scaled together; the term is ∝ it: ∇W_term/θ.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fling/sim/rollout.hpp"

namespace fling {

enum class MaterialParameter { density, shear_modulus, bulk_modulus, damping, viscosity, strain_rate_viscosity, coupling, cable };

/// The canonical name ("density", "shear_modulus", "bulk_modulus", "damping", "viscosity",
/// "strain_rate_viscosity", "coupling", "cable").
std::string_view to_string(MaterialParameter p);
/// A name or alias (mu, kappa, rho, eta, zeta); throws InputError naming `source` and the item otherwise.
MaterialParameter parse_material_parameter(const std::string& name, const std::string& source);
/// The SI unit of the parameter, for reports.
std::string_view parameter_unit(MaterialParameter p);

/// ∂g_i/∂θ (#x) for the step to states[0] = x_{i+1} (states[l] = x_{i+1−l}, k + 1 of them), with θ = `value`
/// the parameter's value in `model`. Throws InputError when the model lacks the term the parameter scales.
void step_parameter_derivative(const StepModel& model, MaterialParameter p, double value,
                               std::span<const VecX* const> states, const VecX& anchors, VecX& out);

/// ∂(∇ₓW)/∂θ at x (#x): what moves a static equilibrium ∇W(x, a; θ) = 0.
void static_parameter_derivative(const StepModel& model, MaterialParameter p, double value, const VecX& x,
                                 const VecX& anchors, VecX& out);

/// dx_0/dθ of the static equilibrium x_0: −(∇²W)⁻¹ ∂(∇W)/∂θ (#x × #params). Status false when ∇²W(x_0) is not
/// positive definite.
bool equilibrium_parameter_sensitivity(const StepModel& model, const VecX& x0, const VecX& anchors,
                                       const std::vector<MaterialParameter>& params, const VecX& values, MatX& dx0);

/// dx_k/dθ for k = 0 … n (#x × #params each), by forward substitution through the implicit steps,
///   A_i S_{i+1} = −∂g_i/∂θ − Σ_{l=1..k} B_l S_{i+1−l},
/// from S_0 = `dx0` with the history at rest (x_{−1} = … = x_0). Requires a rollout that kept its step data
/// (each step's exact factor at its solution).
std::vector<MatX> parameter_sensitivities(const StepModel& model, Trajectory& traj, const std::vector<VecX>& anchors,
                                          const std::vector<MaterialParameter>& params, const VecX& values,
                                          const MatX& dx0);

}  // namespace fling
