// SPDX-License-Identifier: MIT
#include "fling/opt/collocation/ipopt_solver.hpp"

#include <IpCompoundVector.hpp>
#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/core/serial_products.hpp"
#include "fling/core/interrupt.hpp"
#include "fling/opt/collocation/collocation_problem.hpp"
#include "fling/opt/collocation/ipopt_options.hpp"
#include "fling/opt/solve_start.hpp"
#include "fling/opt/spline/decision_map.hpp"

namespace fling {
namespace {


using Ipopt::Index;
using Ipopt::Number;

std::string_view solver_return_name(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "SUCCESS";
    case Ipopt::MAXITER_EXCEEDED: return "MAXITER_EXCEEDED";
    case Ipopt::CPUTIME_EXCEEDED: return "CPUTIME_EXCEEDED";
    case Ipopt::STOP_AT_TINY_STEP: return "STOP_AT_TINY_STEP";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "STOP_AT_ACCEPTABLE_POINT";
    case Ipopt::LOCAL_INFEASIBILITY: return "LOCAL_INFEASIBILITY";
    case Ipopt::USER_REQUESTED_STOP: return "USER_REQUESTED_STOP";
    case Ipopt::FEASIBLE_POINT_FOUND: return "FEASIBLE_POINT_FOUND";
    case Ipopt::DIVERGING_ITERATES: return "DIVERGING_ITERATES";
    case Ipopt::RESTORATION_FAILURE: return "RESTORATION_FAILURE";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "ERROR_IN_STEP_COMPUTATION";
    case Ipopt::INVALID_NUMBER_DETECTED: return "INVALID_NUMBER_DETECTED";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "TOO_FEW_DEGREES_OF_FREEDOM";
    case Ipopt::INVALID_OPTION: return "INVALID_OPTION";
    case Ipopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
    case Ipopt::INTERNAL_ERROR: return "INTERNAL_ERROR";
    case Ipopt::UNASSIGNED: return "UNASSIGNED";
  }
  return "?";
}

SolveStatus to_solve_status(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return SolveStatus::converged_gradient;  // the KKT error (first order) below tol
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return SolveStatus::converged_acceptable;
    case Ipopt::MAXITER_EXCEEDED:
    case Ipopt::CPUTIME_EXCEEDED: return SolveStatus::max_iterations;
    // No step that the filter accepts: the nearest analogue of a failed line search.
    case Ipopt::RESTORATION_FAILURE:
    case Ipopt::STOP_AT_TINY_STEP: return SolveStatus::line_search_failed;
    case Ipopt::LOCAL_INFEASIBILITY: return SolveStatus::infeasible;
    case Ipopt::USER_REQUESTED_STOP: return SolveStatus::interrupted;  // stop_requested()
    default: return SolveStatus::solver_error;
  }
}

/// The collocation problem as Ipopt's TNLP: every callback decodes z once per new point and returns false
/// (Ipopt then shortens the step) where the iterate leaves the energy's domain.
class CollocationNlp : public Ipopt::TNLP {
 public:
  CollocationNlp(const CollocationProblem& cp, VecX z0, bool scale_by_force, const IpoptProximal& proximal,
                 Clock::time_point start, const std::function<void(const IterationLog&)>& on_iteration)
      : cp_(cp), data_(cp), z_(std::move(z0)), scratch_(cp.num_variables()), scale_(scale_by_force),
        proximal_(proximal), rho_(proximal.initial), start_(start), on_iteration_(on_iteration) {
    if (rho_ > 0)
      for (int j = 0; j < cp.num_variables(); ++j) diagonal_slots_.push_back(cp.hessian_slot(j, j));
  }

  std::vector<IterationLog> log;
  VecX final_z;
  Ipopt::SolverReturn status = Ipopt::UNASSIGNED;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = cp_.num_variables();
    m = cp_.num_constraints();
    nnz_jac_g = static_cast<Index>(cp_.jacobian_pattern().size());
    nnz_h_lag = static_cast<Index>(cp_.hessian_pattern().size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    std::fill(x_l, x_l + n, -2e19);  // below nlp_lower_bound_inf: unbounded
    std::fill(x_u, x_u + n, 2e19);
    std::fill(g_l, g_l + m, 0.0);
    std::fill(g_u, g_u + m, 0.0);
    return true;
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index, Number*, bool& use_g_scaling, Index m,
                              Number* g_scaling) override {
    obj_scaling = 1.0;
    use_x_scaling = false;
    use_g_scaling = scale_;
    if (scale_) std::fill(g_scaling, g_scaling + m, 1.0 / cp_.problem().model->force_scale());
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // only a primal start (no warm start)
    Eigen::Map<VecX>(x, n) = z_;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    decode(n, x, new_x);
    obj_value = collocation_objective(cp_, data_);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    decode(n, x, new_x);
    Eigen::Map<VecX> g(grad_f, n);
    objective_gradient(cp_, data_, g);
    return g.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    decode(n, x, new_x);
    return constraint_values(cp_, data_, Eigen::Map<VecX>(g, m));
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index, Index nele_jac, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      const auto& p = cp_.jacobian_pattern();
      for (size_t e = 0; e < p.size(); ++e) iRow[e] = p[e].row, jCol[e] = p[e].col;
      return true;
    }
    decode(n, x, new_x);
    Eigen::Map<VecX> v(values, nele_jac);
    jacobian_values(cp_, data_, v);
    return v.allFinite();
  }

  /// The Hessian of the Lagrangian: Gauss–Newton σ∇²O (the multipliers' constraint curvature dropped), or
  /// exact.
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m, const Number* lambda, bool,
              Index nele_hess, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      const auto& p = cp_.hessian_pattern();
      for (size_t e = 0; e < p.size(); ++e) iRow[e] = p[e].row, jCol[e] = p[e].col;
      return true;
    }
    decode(n, x, new_x);
    Eigen::Map<VecX> v(values, nele_hess);
    const bool ok = cp_.hessian() == CollocationHessian::exact
                        ? lagrangian_hessian_values(cp_, data_, obj_factor, Eigen::Map<const VecX>(lambda, m), v)
                        : gauss_newton_hessian_values(cp_, data_, obj_factor, v);
    for (int s : diagonal_slots_) v[s] += obj_factor * rho_;
    return ok && v.allFinite();
  }

  void finalize_solution(Ipopt::SolverReturn s, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    final_z = Eigen::Map<const VecX>(x, n);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value, Number inf_pr, Number inf_du,
                             Number, Number, Number regularization_size, Number, Number alpha_pr, Index,
                             const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    IterationLog l;
    l.iteration = static_cast<int>(iter);
    l.objective = obj_value;
    l.gradient_norm = std::numeric_limits<double>::quiet_NaN();  // dO/dU is not defined off the dynamics
    l.lambda = regularization_size;
    l.alpha = alpha_pr;
    l.dual_infeasibility = inf_du;
    l.seconds = seconds_since(start_);
    // The violation of the iterate itself, unscaled (inf_pr is scaled, and in the restoration phase it is
    // the restoration problem's): recover x in our ordering through the TNLP adapter.
    l.constraint_violation = l.constraint_violation_norm = std::numeric_limits<double>::quiet_NaN();
    if (mode == Ipopt::RegularMode && !adapter_) {
      if (auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP())))
        adapter_ = dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp()));
    }
    Ipopt::SmartPtr<const Ipopt::Vector> x = ip_data->curr()->x();
    if (mode == Ipopt::RestorationPhaseMode)
      if (auto* compound = dynamic_cast<const Ipopt::CompoundVector*>(Ipopt::GetRawPtr(x))) x = compound->GetComp(0);
    if (adapter_ && x->Dim() == cp_.num_variables()) {
      adapter_->ResortX(*x, scratch_.data());
      decode_variables(cp_, scratch_, data_);
      decoded_ = false;  // data_ no longer holds Ipopt's last evaluation point
      VecX g(cp_.num_constraints());
      if (constraint_values(cp_, data_, g)) {
        const ConstraintViolation v = constraint_violation(g);
        l.constraint_violation = v.max;
        l.constraint_violation_norm = v.norm;
      }
      if (mode == Ipopt::RestorationPhaseMode)
        l.objective = collocation_objective(cp_, data_);
    } else if (mode == Ipopt::RegularMode) {
      l.constraint_violation = inf_pr;
    }
    if (mode == Ipopt::RegularMode && iter > 0 && proximal_.initial > 0) {
      const double before = log.empty() ? 0.0 : log.back().constraint_violation;
      rho_ = next_proximal_weight(proximal_, rho_, alpha_pr, l.constraint_violation, before,
                                  cp_.problem().model->force_scale());
      l.lambda = rho_;  // the regularization of the next step (Ipopt's own stays 0 with the strict pivoting)
    }
    l.solve_seconds = l.seconds - (log.empty() ? 0.0 : log.back().seconds);
    log.push_back(l);
    if (on_iteration_) on_iteration_(l);
    return !stop_requested();
  }

 private:
  void decode(Index n, const Number* x, bool new_x) {
    if (new_x || !decoded_) decode_variables(cp_, Eigen::Map<const VecX>(x, n), data_);
    decoded_ = true;
  }

  const CollocationProblem& cp_;
  CollocationData data_;
  VecX z_, scratch_;
  bool scale_;
  bool decoded_ = false;
  IpoptProximal proximal_;
  double rho_;                      ///< the proximal weight of the next Hessian
  std::vector<int> diagonal_slots_;  ///< the Hessian pattern's slot of each (j, j), when proximal
  Clock::time_point start_;
  const std::function<void(const IterationLog&)>& on_iteration_;
  Ipopt::TNLPAdapter* adapter_ = nullptr;  ///< owned by Ipopt, alive during OptimizeTNLP
};

/// Our defaults, then the caller's options (later ones win).
void configure(Ipopt::IpoptApplication& app, const IpoptSolverOptions& options) {
  Ipopt::OptionsList& o = *app.Options();
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("max_iter", options.max_iterations);
  // tol applies to the scaled problem: g / f_ref has a round-off floor of about 1e-10 on small systems
  // (f_ref ≈ 6e-3 N for the tests' 20-node rod), so 1e-9; the unscaled violation to 1e-9 N.
  o.SetNumericValue("tol", 1e-9);
  o.SetNumericValue("constr_viol_tol", 1e-9);
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetStringValue("nlp_scaling_method", options.scale_by_force ? "user-scaling" : "gradient-based");
  // MUMPS's default 1e-6 gets the inertia of the whip's KKT matrix wrong (its reduced Hessian's smallest
  // eigenvalue is ~1e-9 of the matrix's entries), so Ipopt adds δ_w ≈ 1–100 where none is needed.
  if (options.proximal.initial > 0) o.SetNumericValue("mumps_pivtol", 1e-2);
  for (const IpoptOption& option : options.options) ipopt_detail::set_option(app, option);
}

double max_node_distance(const std::vector<VecX>& a, const std::vector<VecX>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double d = 0;
  for (size_t k = 0; k < a.size(); ++k)
    for (Eigen::Index j = 0; j < a[k].size() / 3; ++j) d = std::max(d, (a[k].segment<3>(3 * j) - b[k].segment<3>(3 * j)).norm());
  return d;
}

/// MUMPS's BLAS on one thread for the solve, unless the user chose (OPENBLAS_NUM_THREADS): with Debian's
/// threaded OpenBLAS, on two cores, half of an 8-iteration whip probe was system time (11.2 s user +
/// 10.8 s sys, against 8.8 + 2.4 s on one thread). Found at run time: any other BLAS is left alone.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas() {
    if (std::getenv("OPENBLAS_NUM_THREADS")) return;
    set_ = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    const auto get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (!set_ || !get) {
      set_ = nullptr;
      return;
    }
    previous_ = get();
    set_(1);
  }
  ~SingleThreadedBlas() {
    if (set_) set_(previous_);
  }
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  void (*set_)(int) = nullptr;
  int previous_ = 1;
};

}  // namespace

double next_proximal_weight(const IpoptProximal& p, double rho, double alpha, double violation,
                            double previous_violation, double force_scale) {
  const bool good = alpha == 1.0 && violation <= std::max(previous_violation, p.violation * force_scale);
  const double next = good ? rho * p.decrease : std::max(rho * p.increase, p.minimum);
  return next < p.minimum ? 0.0 : next;
}

IpoptResult solve_ipopt(const Problem& problem, const MatX& U0, const IpoptSolverOptions& options,
                        const std::function<void(const IterationLog&)>& on_iteration) {
  const SerialEigenProducts serial_products;
  FLING_CHECK(options.max_iterations >= 0, "", "solver/max_iterations", std::to_string(options.max_iterations),
              "must be >= 0");
  const IpoptProximal& px = options.proximal;
  FLING_CHECK(px.initial >= 0 && px.minimum > 0 && px.decrease > 0 && px.decrease < 1 && px.increase > 1 &&
                  px.violation >= 0,
              "", "--ipopt-proximal", std::to_string(px.initial),
              "needs initial >= 0, minimum > 0, 0 < decrease < 1 < increase, violation >= 0");
  const auto start = Clock::now();
  const SingleThreadedBlas single_threaded_blas;
  IpoptResult out;
  SolveResult& r = out.solve;
  IterationLog first;
  if (!start_solve(problem, U0, r, first)) {
    out.ipopt_status = "not run: the initial rollout failed";
    return out;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  configure(*app, options);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.status = SolveStatus::solver_error;
    out.ipopt_status = "Initialize failed";
    return out;
  }
  const CollocationProblem cp(problem, options.hessian);
  // U0: the per-step controls, or the knots (U = B K + F substituted, collocation_problem.hpp).
  Ipopt::SmartPtr<CollocationNlp> nlp =
      new CollocationNlp(cp, collocation_variables(cp, r.trajectory.states, U0), options.scale_by_force,
                         options.proximal, start, on_iteration);
  const Ipopt::ApplicationReturnStatus app_status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(nlp)));
  r.log = nlp->log;
  if (nlp->final_z.size() != cp.num_variables()) {
    // Ipopt stopped before it had an iterate (an exception, invalid problem): keep the start.
    r.status = SolveStatus::solver_error;
    out.ipopt_status = "no solution returned (ApplicationReturnStatus " + std::to_string(static_cast<int>(app_status)) + ")";
    return out;
  }
  out.ipopt_status = solver_return_name(nlp->status);
  r.status = to_solve_status(nlp->status);

  CollocationData data(cp);
  decode_variables(cp, nlp->final_z, data);
  out.collocation_states = data.states;
  out.collocation_objective = collocation_objective(cp, data);
  VecX g(cp.num_constraints());
  out.final_violation = constraint_values(cp, data, g) ? constraint_violation(g).max : std::numeric_limits<double>::infinity();

  // The controls are what a robot executes: re-simulate them by single shooting.
  r.controls = data.controls;
  if (problem.spline) r.knots = data.knots;
  r.trajectory = simulate(problem, r.controls, false);
  out.rollout_state_distance = r.trajectory.ok() ? max_node_distance(r.trajectory.states, out.collocation_states)
                                                 : std::numeric_limits<double>::infinity();
  if (r.trajectory.ok()) {
    r.objective = objective_value(problem, trajectory_ref(problem, r.trajectory, r.controls), &r.term_values);
    const DecisionMap map(problem);
    if (map.is_spline()) r.objective += map.spline_terms(map.flatten(r.knots), &r.term_values);
  } else
    r.objective = out.collocation_objective, r.term_values.clear();
  return out;
}

}  // namespace fling
