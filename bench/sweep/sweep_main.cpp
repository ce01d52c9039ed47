// SPDX-License-Identifier: MIT
// fling_sweep: the solver figures of the paper (Figs. 3, 5, 8, 9) as CSV. Each point (scene, n_t, solver,
// setting) runs in its own child process with a time budget and a memory limit; see docs/benchmarks.md.
//
//   fling_sweep [--full] [--out DIR] [--figures fig3,fig5,fig8,fig9,knots] [--budget S] [--memory-gb G]
//               [--scenes a,b] [--solvers newton,ilqr,ddp,ipopt] [--horizons 10,20,…] [--iterations N]
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "csv_table.hpp"
#include "isolated_run.hpp"
#include "machine.hpp"
#include "sweep_plan.hpp"

namespace fling {
namespace {

struct Args {
  bool full = false;
  std::string out = "sweep";
  std::vector<std::string> figures = {"fig3", "fig5", "fig8", "fig9", "knots"};
  double budget = 0;  // s per point; 0: per-figure default
  double memory_gb = 8;
  PlanOverrides overrides;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) parts.push_back(part);
  return parts;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--full") a.full = true;
    else if (arg == "--out") a.out = value();
    else if (arg == "--figures") a.figures = split(value(), ',');
    else if (arg == "--budget") a.budget = std::stod(value());
    else if (arg == "--memory-gb") a.memory_gb = std::stod(value());
    else if (arg == "--scenes") a.overrides.scenes = split(value(), ',');
    else if (arg == "--solvers") a.overrides.solvers = split(value(), ',');
    else if (arg == "--iterations") a.overrides.iterations = std::stoi(value());
    else if (arg == "--horizons")
      for (const std::string& n : split(value(), ',')) a.overrides.horizons.push_back(std::stoi(n));
    else throw std::runtime_error("unknown argument " + arg +
                                  " (usage: fling_sweep [--full] [--out DIR] [--figures fig3,fig5,fig8,fig9,knots] "
                                  "[--budget S] [--memory-gb G] [--scenes a,b] [--solvers a,b] [--horizons 10,20] [--iterations N])");
  }
  return a;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

const char* kPointColumns =
    "hostname,cpu_model,cores,build_type,figure,scene,solver,lambda,adaptive,n_t,h,n_s,n_c,n_z,knot_spacing,n_k";
const char* kIterationColumns =
    "iteration,objective,gradient_norm,step_lambda,alpha,rollouts,wall_s,cpu_s,rollout_s,derivative_s,solve_s,"
    "transition_s,violation";
const char* kOutcomeColumns =
    "status,solver_status,iterations,wall_per_iteration,cpu_per_iteration,first_objective,last_objective,"
    "child_cpu_s,max_rss_mb";

/// Child: build the problem (not timed), then report sizes ("S,…"), every iteration ("I,…") and the
/// solver's status ("F,…").
void run_point(const SweepPoint& point, const std::function<void(const std::string&)>& send) {
  const SweepProblem p = make_sweep_problem(std::string(FLING_SOURCE_DIR) + "/scenes/" + point.scene + ".json",
                                            point.steps, point.knot_spacing);
  send("S," + std::to_string(p.n_t) + "," + num(p.time_step) + "," + std::to_string(p.n_s) + "," +
       std::to_string(p.n_c) + "," + std::to_string(p.n_z) + "," +
       (point.knot_spacing > 0 ? num(point.knot_spacing) : std::string()) + "," + std::to_string(p.n_k));
  const std::string status = run_solver(p, point.setting, [&](const IterationSample& s) {
    const IterationLog& l = s.log;
    send("I," + std::to_string(l.iteration) + "," + num(l.objective) + "," + num(l.gradient_norm) + "," +
         num(l.lambda) + "," + num(l.alpha) + "," + std::to_string(l.rollouts) + "," + num(s.wall) + "," +
         num(s.cpu) + "," + num(l.rollout_seconds) + "," + num(l.derivative_seconds) + "," + num(l.solve_seconds) +
         "," + num(l.transition_seconds) + "," + (s.violation < 0 ? std::string() : num(s.violation)));
  });
  send("F," + csv_field(status));
}

double default_budget(const std::string& figure, bool full) {
  if (figure == "fig3") return full ? 1200 : 120;
  return full ? 3600 : 300;
}

int run(const Args& args) {
  std::filesystem::create_directories(args.out);
  const MachineInfo m = read_machine_info();
  const std::string machine = csv_field(m.hostname) + "," + csv_field(m.cpu_model) + "," + std::to_string(m.cores) +
                              "," + csv_field(m.build_type);
  CsvTable points(args.out + "/points.csv", std::string(kPointColumns) + "," + kOutcomeColumns);
  std::map<std::string, std::unique_ptr<CsvTable>> iterations;
  std::map<std::string, std::string> given_up;  // series → why its larger n_t are skipped

  const std::vector<SweepPoint> plan = sweep_plan(args.full, args.figures, args.overrides);
  int index = 0;
  for (const SweepPoint& point : plan) {
    ++index;
    auto& table = iterations[point.figure];
    if (!table)
      table = std::make_unique<CsvTable>(args.out + "/" + point.figure + ".csv",
                                         std::string(kPointColumns) + "," + kIterationColumns);
    const SolverSetting& s = point.setting;
    std::string sizes = std::to_string(point.steps) + ",,,,,,";
    std::vector<std::string> last;  // the last iteration's fields
    std::string first_objective, solver_status;
    const auto prefix = [&] {
      const bool stagewise = s.solver == "ddp" || s.solver == "ilqr";  // λ and its schedule are theirs only
      return machine + "," + point.figure + "," + point.scene + "," + s.solver + "," +
             (stagewise ? num(s.lambda) + "," + (s.adaptive ? "1" : "0") : std::string(",")) + "," + sizes;
    };
    std::fprintf(stderr, "[%d/%zu] %s %s n_t=%d %s λ=%g%s ... ", index, plan.size(), point.figure.c_str(),
                 point.scene.c_str(), point.steps, s.solver.c_str(), s.lambda, s.adaptive ? " (adaptive)" : "");

    IsolatedOutcome outcome;
    if (given_up.count(point.series())) {
      outcome.status = "skipped: " + given_up[point.series()];
    } else {
      const double budget = args.budget > 0 ? args.budget : default_budget(point.figure, args.full);
      outcome = run_isolated(
          budget, args.memory_gb, [&](const auto& send) { run_point(point, send); },
          [&](const std::string& line) {
            const std::string body = line.substr(2);
            if (line[0] == 'S') sizes = body;
            if (line[0] == 'F') solver_status = body;
            if (line[0] != 'I') return;
            table->row(prefix() + "," + body);
            last = split(body, ',');
            if (first_objective.empty()) first_objective = last[1];
          });
      if ((point.figure == "fig3" || point.figure == "knots") && (outcome.status == "time_budget" || outcome.status == "out_of_memory" ||
                                     outcome.status.rfind("crashed", 0) == 0))
        given_up[point.series()] = outcome.status + " at a smaller n_t";
    }
    // Mean time per iteration: from iteration 0 (after the initial rollout) to the last one reported, so a
    // point stopped by its budget still gives the iterations it finished.
    const int its = last.empty() ? 0 : std::stoi(last[0]);
    const std::string per_wall = its > 0 ? num(std::stod(last[6]) / its) : "";
    const std::string per_cpu = its > 0 ? num(std::stod(last[7]) / its) : "";
    points.row(prefix() + "," + csv_field(outcome.status) + "," + solver_status + "," + std::to_string(its) + "," +
               per_wall + "," + per_cpu + "," + first_objective + "," + (last.empty() ? "" : last[1]) + "," +
               num(outcome.child_cpu) + "," + num(outcome.max_rss_mb));
    std::fprintf(stderr, "%s, %d iterations, %s s/iteration (wall), %s (CPU)\n", outcome.status.c_str(), its,
                 per_wall.c_str(), per_cpu.c_str());
  }
  std::fprintf(stderr, "wrote %s/points.csv and one CSV per figure\n", args.out.c_str());
  return 0;
}

}  // namespace
}  // namespace fling

int main(int argc, char** argv) {
  try {
    return fling::run(fling::parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "fling_sweep: " << e.what() << "\n";
    return 2;
  }
}
