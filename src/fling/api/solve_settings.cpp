// SPDX-License-Identifier: MIT
#include "fling/api/solve_settings.hpp"

#include "fling/core/error.hpp"

namespace fling {
int iteration_cap(const Scene& scene, const SolveSettings& settings) {
  if (settings.max_iterations) {
    FLING_CHECK(*settings.max_iterations >= 0, scene.spec.file, "--max-iterations",
                std::to_string(*settings.max_iterations), "must be >= 0");
    return *settings.max_iterations;
  }
  return scene.spec.solver.max_iterations.value_or(NewtonSolverOptions{}.max_iterations);
}

std::string_view to_string(SolverKind solver) {
  switch (solver) {
    case SolverKind::newton: return "newton";
    case SolverKind::ilqr: return "ilqr";
    case SolverKind::ddp: return "ddp";
    case SolverKind::ipopt: return "ipopt";
  }
  return "?";
}

SolverKind parse_solver(const std::string& name, const std::string& file, const std::string& field) {
  for (SolverKind s : {SolverKind::newton, SolverKind::ilqr, SolverKind::ddp, SolverKind::ipopt})
    if (name == to_string(s)) {
      FLING_CHECK(s != SolverKind::ipopt || has_ipopt(), file, field, name,
                  "this fling was built without Ipopt (FLING_WITH_IPOPT=OFF)");
      return s;
    }
  throw InputError(file, field, name, "unknown solver (newton, ilqr, ddp, ipopt)");
}

NewtonSolverOptions newton_options(const Scene& scene, const SolveSettings& settings) {
  NewtonSolverOptions o;
  o.max_iterations = iteration_cap(scene, settings);
  const std::string hessian = settings.hessian.value_or("adaptive");
  if (hessian == "gauss_newton") o.hessian = NewtonHessian::gauss_newton;
  else if (hessian == "full") o.hessian = NewtonHessian::full;
  else if (hessian == "hybrid") o.hessian = NewtonHessian::hybrid;
  else if (hessian == "adaptive") o.hessian = NewtonHessian::adaptive;
  else throw InputError(scene.spec.file, "--hessian", hessian, "expected gauss_newton, full, hybrid or adaptive");
  return o;
}

IlqrOptions ilqr_options(const Scene& scene, const SolveSettings& settings) {
  IlqrOptions o;
  o.second_order = settings.solver == SolverKind::ddp;
  o.max_iterations = iteration_cap(scene, settings);
  return o;
}

}  // namespace fling
