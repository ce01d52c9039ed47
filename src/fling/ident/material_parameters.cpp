// SPDX-License-Identifier: MIT
#include "fling/ident/material_parameters.hpp"

#include "fling/core/error.hpp"
#include "fling/physics/elastic_energy.hpp"

namespace fling {
namespace {

const EnergyTerm* find_term(const MechanicalSystem& system, std::string_view name) {
  for (const auto& t : system.terms)
    if (t->name() == name) return t.get();
  return nullptr;
}

const EnergyTerm& require_term(const MechanicalSystem& system, std::string_view name, MaterialParameter p) {
  const EnergyTerm* t = find_term(system, name);
  FLING_CHECK(t, "", "params", std::string(to_string(p)), "the scene has no ", name, " term for this parameter");
  return *t;
}

void add_term_gradient(const EnergyTerm* t, const VecX& x, const VecX& anchors, double scale, VecX& out) {
  if (!t) return;
  VecX g = VecX::Zero(x.size());
  t->add_gradient(x, anchors, g);
  out += scale * g;
}

/// ∂(∇W)/∂θ: the part of every parameter's derivative that the potential W carries.
void potential_derivative(const StepModel& model, MaterialParameter p, double value, const VecX& x, const VecX& anchors,
                          VecX& out) {
  const MechanicalSystem& system = model.system();
  switch (p) {
    case MaterialParameter::shear_modulus:
    case MaterialParameter::bulk_modulus: {
      const auto* elastic = dynamic_cast<const ElasticEnergy*>(&require_term(system, "elastic", p));
      FLING_CHECK(elastic, "", "params", std::string(to_string(p)), "the elastic term is not Eq. 1's");
      VecX g_mu = VecX::Zero(x.size()), g_kappa = VecX::Zero(x.size());
      elastic->add_parameter_gradients(x, g_mu, g_kappa);
      out += p == MaterialParameter::shear_modulus ? g_mu : g_kappa;
      return;
    }
    case MaterialParameter::density:
      add_term_gradient(find_term(system, "gravity"), x, anchors, 1.0 / value, out);
      return;
    case MaterialParameter::coupling:
      add_term_gradient(&require_term(system, "coupling", p), x, anchors, 1.0 / value, out);
      return;
    case MaterialParameter::cable:
      add_term_gradient(&require_term(system, "cable", p), x, anchors, 1.0 / value, out);
      return;
    case MaterialParameter::damping:
    case MaterialParameter::viscosity:
    case MaterialParameter::strain_rate_viscosity:
      return;  // no potential
  }
}

}  // namespace

std::string_view to_string(MaterialParameter p) {
  switch (p) {
    case MaterialParameter::density: return "density";
    case MaterialParameter::shear_modulus: return "shear_modulus";
    case MaterialParameter::bulk_modulus: return "bulk_modulus";
    case MaterialParameter::damping: return "damping";
    case MaterialParameter::viscosity: return "viscosity";
    case MaterialParameter::strain_rate_viscosity: return "strain_rate_viscosity";
    case MaterialParameter::coupling: return "coupling";
    case MaterialParameter::cable: return "cable";
  }
  return "?";
}

std::string_view parameter_unit(MaterialParameter p) {
  switch (p) {
    case MaterialParameter::density: return "kg/m^3";
    case MaterialParameter::shear_modulus:
    case MaterialParameter::bulk_modulus: return "Pa";
    case MaterialParameter::damping: return "1/s";
    case MaterialParameter::viscosity:
    case MaterialParameter::strain_rate_viscosity: return "Pa s";
    case MaterialParameter::coupling:
    case MaterialParameter::cable: return "N/m";
  }
  return "";
}

MaterialParameter parse_material_parameter(const std::string& name, const std::string& source) {
  static const std::vector<std::pair<std::string, MaterialParameter>> names = {
      {"density", MaterialParameter::density},       {"rho", MaterialParameter::density},
      {"shear_modulus", MaterialParameter::shear_modulus}, {"mu", MaterialParameter::shear_modulus},
      {"bulk_modulus", MaterialParameter::bulk_modulus},   {"kappa", MaterialParameter::bulk_modulus},
      {"damping", MaterialParameter::damping},       {"zeta", MaterialParameter::damping},
      {"viscosity", MaterialParameter::viscosity},   {"eta", MaterialParameter::viscosity},
      {"strain_rate_viscosity", MaterialParameter::strain_rate_viscosity},
      {"coupling", MaterialParameter::coupling},     {"cable", MaterialParameter::cable}};
  for (const auto& [n, p] : names)
    if (n == name) return p;
  throw InputError(source, "params", name,
                   "unknown parameter (density|rho, shear_modulus|mu, bulk_modulus|kappa, damping|zeta, viscosity|eta, "
                   "strain_rate_viscosity, coupling, cable)");
}

void step_parameter_derivative(const StepModel& model, MaterialParameter p, double value,
                               std::span<const VecX* const> states, const VecX& anchors, VecX& out) {
  const VecX& x = *states[0];
  out.setZero(x.size());
  potential_derivative(model, p, value, x, anchors, out);
  const int k = model.scheme().history_size();
  const double h = model.time_step();
  const std::vector<double>& b = model.scheme().b;
  switch (p) {
    case MaterialParameter::density:
      for (int l = 0; l <= k; ++l) out.array() += (model.lag_mass(l).array() / value) * states[l]->array();
      return;
    case MaterialParameter::damping:
      for (size_t l = 0; l < b.size() && l <= static_cast<size_t>(k); ++l)
        out.array() += (b[l] / h) * model.mass_diagonal().array() * states[l]->array();
      return;
    case MaterialParameter::viscosity: {
      FLING_CHECK(model.has_viscosity() && value > 0, "", "params", "viscosity",
                  "fitting the viscosity needs a positive start value (object/material/viscosity or --init)");
      VecX velocity = VecX::Zero(x.size());
      for (int l = 0; l <= k; ++l)
        if (model.viscous_weight(l) != 0.0) velocity += model.viscous_weight(l) * *states[l];
      out.noalias() += (1.0 / value) * (model.viscous_matrix() * velocity);
      return;
    }
    case MaterialParameter::strain_rate_viscosity: {  // ∇Ψ is linear in η
      FLING_CHECK(model.has_strain_rate_damping() && value > 0, "", "params", "strain_rate_viscosity",
                  "fitting the strain-rate viscosity needs a positive start value "
                  "(object/material/strain_rate_viscosity or --init)");
      TetStrains lag;
      model.strain_rate_lag(states, lag);
      VecX force = VecX::Zero(x.size());
      model.system().strain_rate_damping->add_gradient(x, model.rate_weight(0), lag, force);
      out += (1.0 / value) * force;
      return;
    }
    default:
      return;
  }
}

void static_parameter_derivative(const StepModel& model, MaterialParameter p, double value, const VecX& x,
                                 const VecX& anchors, VecX& out) {
  out.setZero(x.size());
  potential_derivative(model, p, value, x, anchors, out);
}

bool equilibrium_parameter_sensitivity(const StepModel& model, const VecX& x0, const VecX& anchors,
                                       const std::vector<MaterialParameter>& params, const VecX& values, MatX& dx0) {
  const Eigen::Index nx = x0.size(), np = static_cast<Eigen::Index>(params.size());
  SpMat K = model.pattern().hessian_structure();
  AssemblyScratch scratch;
  assemble_hessian(model.system(), model.pattern(), x0, anchors, HessianMode::exact, K, scratch);
  std::unique_ptr<SpdFactorization> factor = model.new_factorization();
  if (!factor->factorize(K)) return false;
  MatX rhs(nx, np);
  VecX column;
  for (Eigen::Index j = 0; j < np; ++j) {
    static_parameter_derivative(model, params[static_cast<size_t>(j)], values[j], x0, anchors, column);
    rhs.col(j) = -column;
  }
  factor->solve(rhs, dx0);
  return true;
}

std::vector<MatX> parameter_sensitivities(const StepModel& model, Trajectory& traj, const std::vector<VecX>& anchors,
                                          const std::vector<MaterialParameter>& params, const VecX& values,
                                          const MatX& dx0) {
  const int n = traj.num_steps(), k = model.scheme().history_size();
  const Eigen::Index nx = model.system().num_dofs(), np = static_cast<Eigen::Index>(params.size());
  FLING_CHECK(static_cast<int>(traj.data.size()) == n, "", "trajectory", "",
              "parameter sensitivities need a rollout that kept its step data");
  std::vector<MatX> S(static_cast<size_t>(n) + 1);
  S[0] = dx0;
  auto lagged = [&](int index) -> const MatX& { return S[static_cast<size_t>(std::max(index, 0))]; };  // at rest
  std::vector<const VecX*> states(static_cast<size_t>(k) + 1);
  MatX rhs(nx, np);
  VecX column;
  for (int i = 0; i < n; ++i) {
    FLING_CHECK(traj.data[i].factor_exact_at_x, "", "trajectory", "", "step ", i, " lacks its exact factorization");
    for (int l = 0; l <= k; ++l) states[static_cast<size_t>(l)] = &traj.state(i + 1 - l);
    for (Eigen::Index j = 0; j < np; ++j) {
      step_parameter_derivative(model, params[static_cast<size_t>(j)], values[j], states, anchors[i], column);
      rhs.col(j) = -column;
    }
    for (int l = 1; l <= k; ++l) model.add_lag_block_times(states, l, lagged(i + 1 - l), -1.0, rhs, false);
    traj.data[i].factor->solve(rhs, S[static_cast<size_t>(i) + 1]);
  }
  return S;
}

}  // namespace fling
