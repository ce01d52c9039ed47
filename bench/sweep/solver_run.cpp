// SPDX-License-Identifier: MIT
#include "solver_run.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "clocks.hpp"
#include "fling/core/error.hpp"
#include "fling/opt/ddp_solver.hpp"
#include "fling/opt/newton_solver.hpp"
#ifdef FLING_WITH_IPOPT
#include "fling/opt/collocation/ipopt_solver.hpp"
#endif

namespace fling {
namespace {

/// A zero objective term that remembers the controls it was last evaluated on. Both single-shooting solvers
/// evaluate the objective of the candidate they accept last before reporting the iteration, so at the
/// callback this holds the iterate's U. Measurement only: it adds nothing to O, its gradient or Hessian.
class ControlsProbe final : public ObjectiveTerm {
 public:
  explicit ControlsProbe(int final_step) : final_step_(final_step) {}
  std::string_view name() const override { return "controls_probe"; }
  Stencil stencil() const override { return {{final_step_}, {}}; }
  double value(const TrajectoryRef& t) const override {
    *last_ = *t.controls;
    return 0.0;
  }
  void gradient(const TrajectoryRef& t, VecX& g) const override { g.setZero(t.x(final_step_).size()); }
  void hessian(const TrajectoryRef&, Triplets&) const override {}
  const MatX& last() const { return *last_; }

 private:
  int final_step_;
  std::shared_ptr<MatX> last_ = std::make_shared<MatX>();
};

/// max |g| over every step of the rollout of U (N); +inf when the rollout fails.
double rollout_violation(const Problem& problem, const MatX& U) {
  const Trajectory traj = simulate(problem, U, true);
  if (!traj.ok()) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (const StepData& d : traj.data) worst = std::max(worst, d.g.cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

bool have_ipopt() {
#ifdef FLING_WITH_IPOPT
  return true;
#else
  return false;
#endif
}

std::string run_solver(const SweepProblem& p, const SolverSetting& setting,
                       const std::function<void(const IterationSample&)>& on_sample) {
  Problem problem = p.problem;
  std::shared_ptr<ControlsProbe> probe;
  const bool resimulate = setting.track_violation && setting.solver != "ipopt";
  if (resimulate) {
    probe = std::make_shared<ControlsProbe>(problem.num_steps);
    problem.terms.push_back(probe);
    problem.term_names.push_back("controls_probe");
  }

  ClockReading start{};
  ClockReading excluded{};  // time spent measuring inside callbacks, taken out of the figures
  auto callback = [&](const IterationLog& log) {
    const ClockReading now = read_clocks();
    if (log.iteration == 0) start = now;
    IterationSample s;
    s.log = log;
    s.wall = now.wall - start.wall - excluded.wall;
    s.cpu = now.cpu - start.cpu - excluded.cpu;
    if (resimulate) s.violation = rollout_violation(p.problem, probe->last());
#ifdef FLING_WITH_IPOPT
    if (setting.track_violation && setting.solver == "ipopt") s.violation = log.constraint_violation;
#endif
    const ClockReading after = read_clocks();
    excluded.wall += after.wall - now.wall;
    excluded.cpu += after.cpu - now.cpu;
    on_sample(s);
  };

  if (setting.solver == "newton") {
    NewtonSolverOptions o;
    o.max_iterations = setting.max_iterations;
    return std::string(to_string(solve_newton(problem, p.initial_controls, o, callback).status));
  }
  if (setting.solver == "ddp" || setting.solver == "ilqr") {
    IlqrOptions o;
    o.second_order = setting.solver == "ddp";
    o.max_iterations = setting.max_iterations;
    o.lambda = setting.lambda;
    o.adaptive = setting.adaptive;
    return std::string(to_string(solve_ilqr(problem, p.initial_controls, o, callback).status));
  }
#ifdef FLING_WITH_IPOPT
  if (setting.solver == "ipopt") {
    IpoptSolverOptions o;
    o.max_iterations = setting.max_iterations;
    const IpoptResult r = solve_ipopt(problem, p.initial_controls, o, callback);
    return std::string(to_string(r.solve.status)) + " (" + r.ipopt_status + ")";
  }
#endif
  throw InputError("fling_sweep", "--solver", setting.solver, "unknown solver (or this build has no Ipopt)");
}

}  // namespace fling
