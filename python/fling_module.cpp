// SPDX-License-Identifier: MIT
// fling._fling: the Python binding of fling::api (pybind11). A thin shell like the command line: every
// computation is a library call; this file only converts types, releases the GIL around long calls and
// turns fling::InputError into fling.InputError.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <exception>
#include <optional>

#include "fling/api/evaluate_controls.hpp"
#include "fling/api/identify_scene.hpp"
#include "fling/api/plan_checks.hpp"
#include "fling/api/result_folder.hpp"
#include "fling/api/simulate_scene.hpp"
#include "fling/api/correct_plan.hpp"
#include "fling/api/corrector_files.hpp"
#include "fling/api/trial_ingest.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/output_file.hpp"
#include "fling/scene/material_override.hpp"
#include "fling/api/execution_json.hpp"
#include "fling/api/solve_scene.hpp"
#include "fling/api/summary.hpp"
#include "fling/core/error.hpp"
#include "fling/core/heap_reuse.hpp"
#include "fling/core/interrupt.hpp"

namespace py = pybind11;
using namespace fling;

namespace {

using ScenePtr = std::shared_ptr<Scene>;

/// x_0 … x_k as one array, steps × nodes × 3 (float64).
py::array_t<double> states_array(const std::vector<VecX>& states, int nodes) {
  py::array_t<double> out({static_cast<py::ssize_t>(states.size()), static_cast<py::ssize_t>(nodes), py::ssize_t{3}});
  double* p = out.mutable_data();
  for (const VecX& x : states) {
    std::copy(x.data(), x.data() + x.size(), p);
    p += x.size();
  }
  return out;
}

SceneSpec with_steps(SceneSpec spec, std::optional<int> steps) {
  if (steps) {
    FLING_CHECK(*steps > 0, spec.file, "steps", std::to_string(*steps), "must be positive");
    spec.steps = *steps;
  }
  return spec;
}

ScenePtr build(const SceneSpec& spec) {
  py::gil_scoped_release release;  // the initial static equilibrium can take a while
  return std::make_shared<Scene>(build_scene(spec));
}

py::dict metric_dict(const TaskMetric& m) {
  py::dict d;
  d["name"] = m.name;
  d["kind"] = m.kind;
  d["step"] = m.step;
  d["time"] = m.time;
  if (m.kind == "target") d["distance"] = m.distance;
  if (m.kind == "placement") d["mean_distance"] = m.distance, d["max_distance"] = m.max_distance;
  if (m.kind == "velocity") d["speed"] = m.speed, d["speed_along"] = m.speed_along;
  return d;
}

py::list metric_list(const std::vector<TaskMetric>& metrics) {
  py::list l;
  for (const TaskMetric& m : metrics) l.append(metric_dict(m));
  return l;
}

/// Runs `work` without the GIL, giving `callback` (called from the solver, in this thread) the GIL back.
/// Ctrl-C, seen between iterations, becomes the library's stop request: the solve ends with its best
/// iterate and status "interrupted", as on the command line. Any other exception from the callback stops the
/// solve too and is raised once it has returned.
struct GuardedCallback {
  py::object callback;
  std::optional<py::error_already_set> error;
  bool interrupted = false;

  void operator()(const IterationLog& log) {
    py::gil_scoped_acquire acquire;
    if (error) return;
    try {
      if (!callback.is_none()) callback(log);
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) interrupted = true;
      else error = std::move(e);
      request_stop();
    }
  }
};

}  // namespace

PYBIND11_MODULE(_fling, m) {
  m.doc() = "fling: plans dynamic robot manipulation of deformable objects (implicit FEM, trajectory optimization)";
  keep_freed_heap_for_reuse();  // as the CLI: the solvers' per-iteration dense matrices are not faulted in anew

  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::handle(input_error.ptr())(py::str(e.what()));
      error.attr("file") = e.file();
      error.attr("field") = e.field();
      error.attr("value") = e.value();
      error.attr("message") = e.message();
      PyErr_SetObject(input_error.ptr(), error.ptr());
    }
  });

  py::class_<Scene, ScenePtr>(m, "Scene", "A scene built and ready to simulate or solve (immutable).")
      .def_property_readonly("name", [](const Scene& s) { return s.spec.name; })
      .def_property_readonly("description", [](const Scene& s) { return s.spec.description; })
      .def_property_readonly("file", [](const Scene& s) { return s.spec.file; })
      .def_property_readonly("time_step", [](const Scene& s) { return s.spec.time_step; })
      .def_property_readonly("num_steps", [](const Scene& s) { return s.spec.steps; })
      .def_property_readonly("num_nodes", [](const Scene& s) { return s.mesh.num_nodes(); })
      .def_property_readonly("num_tets", [](const Scene& s) { return s.mesh.num_tets(); })
      .def_property_readonly("rest_positions", [](const Scene& s) { return MatX(s.mesh.rest); })
      .def_property_readonly("tets", [](const Scene& s) { return Eigen::MatrixXi(s.mesh.tets); })
      .def_property_readonly("surface", [](const Scene& s) { return Eigen::MatrixXi(s.mesh.boundary); })
      .def_property_readonly("initial_positions",
                             [](const Scene& s) {
                               using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
                               return MatX(Eigen::Map<const Rows>(s.initial_history[0].data(), s.mesh.num_nodes(), 3));
                             })
      .def_property_readonly("has_robot", &Scene::has_robot)
      .def_property_readonly("joint_names",
                             [](const Scene& s) { return s.has_robot() ? controlled_names(*s.robot) : std::vector<std::string>{}; })
      .def_property_readonly("initial_controls", [](const Scene& s) { return VecX(s.initial_controls); })
      .def_property_readonly("has_objective", [](const Scene& s) { return s.spec.objective.has_value(); })
      .def("__repr__", [](const Scene& s) {
        return "<fling.Scene '" + s.spec.name + "': " + std::to_string(s.mesh.num_nodes()) + " nodes, " +
               std::to_string(s.spec.steps) + " steps of " + std::to_string(s.spec.time_step) + " s>";
      });

  m.def("_load_scene",
        [](const std::string& path, std::optional<int> steps, const std::string& material) {
          SceneSpec spec = read_scene(path);
          if (!material.empty()) apply_material_override(spec, material);
          return build(with_steps(std::move(spec), steps));
        },
        py::arg("path"), py::arg("steps") = py::none(), py::arg("material") = "");
  m.def("_scene_from_json",
        [](const std::string& text, const std::string& name, const std::string& folder, std::optional<int> steps,
           const std::string& material) {
          SceneSpec spec = read_scene_text(text, name, folder);
          if (!material.empty()) apply_material_override(spec, material);
          return build(with_steps(std::move(spec), steps));
        },
        py::arg("text"), py::arg("name"), py::arg("folder"), py::arg("steps") = py::none(), py::arg("material") = "");
  m.def("_scene_controls", [](const Scene& s, const std::string& csv) {
    FLING_CHECK(s.has_robot(), s.spec.file, "/robot", "", "joint-angle controls need a scene with a \"robot\"");
    bool held = false;
    return scene_controls(s, csv, held);
  });

  py::class_<IterationLog>(m, "IterationLog", "One solver iteration (iteration 0: the initial guess).")
      .def_readonly("iteration", &IterationLog::iteration)
      .def_readonly("objective", &IterationLog::objective)
      .def_readonly("gradient_norm", &IterationLog::gradient_norm)
      .def_readonly("lambda_", &IterationLog::lambda)
      .def_readonly("alpha", &IterationLog::alpha)
      .def_readonly("exact_hessian", &IterationLog::exact_hessian)
      .def_readonly("rollouts", &IterationLog::rollouts)
      .def_readonly("constraint_violation", &IterationLog::constraint_violation)
      .def_readonly("constraint_violation_norm", &IterationLog::constraint_violation_norm)
      .def_readonly("dual_infeasibility", &IterationLog::dual_infeasibility)
      .def_readonly("seconds", &IterationLog::seconds)
      .def_readonly("rollout_seconds", &IterationLog::rollout_seconds)
      .def_readonly("derivative_seconds", &IterationLog::derivative_seconds)
      .def_readonly("solve_seconds", &IterationLog::solve_seconds)
      .def_readonly("transition_seconds", &IterationLog::transition_seconds)
      .def("__repr__", [](const IterationLog& l) {
        return "<IterationLog " + std::to_string(l.iteration) + ": O = " + std::to_string(l.objective) + ">";
      });

  py::class_<ScenePlan, std::shared_ptr<ScenePlan>>(m, "_Plan")
      .def_property_readonly("solver", [](const ScenePlan& p) { return std::string(to_string(p.solver)); })
      .def_property_readonly("status", [](const ScenePlan& p) { return std::string(to_string(p.result.status)); })
      .def_property_readonly("converged", [](const ScenePlan& p) { return is_converged(p.result.status); })
      .def_property_readonly("objective", [](const ScenePlan& p) { return p.result.objective; })
      .def_property_readonly("iterations", [](const ScenePlan& p) { return p.result.iterations(); })
      .def_property_readonly("controls", [](const ScenePlan& p) { return p.result.controls; })
      .def_property_readonly("knots", [](const ScenePlan& p) -> std::optional<MatX> {
        return p.spline ? std::optional<MatX>(p.result.knots) : std::nullopt;
      })
      .def_property_readonly("scene", [](const ScenePlan& p) { return std::const_pointer_cast<Scene>(p.scene); })
      .def_property_readonly("log", [](const ScenePlan& p) { return p.result.log; })
      .def_property_readonly("feedback_gains", [](const ScenePlan& p) { return p.result.feedback_gains; })
      .def_property_readonly("task", [](const ScenePlan& p) { return metric_list(p.task); })
      .def_property_readonly("cpu_seconds", [](const ScenePlan& p) { return p.cpu_seconds; })
      .def("_states", [](const ScenePlan& p, int nodes) { return states_array(p.result.trajectory.states, nodes); });

  m.def("_solve",
        [](ScenePtr scene, const std::string& solver, std::optional<std::string> hessian, std::optional<int> max_iterations,
           std::optional<MatX> initial, const std::string& initial_csv, int refine, std::vector<std::string> ipopt_options,
           bool ipopt_gradient_scaling, std::optional<double> ipopt_proximal, std::optional<double> knot_spacing,
           std::optional<double> accuracy, std::optional<int> accuracy_levels, std::optional<double> export_rate,
           py::object callback) {
          SolveSettings s;
          s.solver = parse_solver(solver, scene->spec.file, "solver");
          s.hessian = std::move(hessian);
          s.max_iterations = max_iterations;
          s.initial_controls = std::move(initial);
          s.initial_csv = initial_csv;
          s.refine = refine;
          s.ipopt_options = std::move(ipopt_options);
          s.ipopt_gradient_scaling = ipopt_gradient_scaling;
          s.ipopt_proximal = ipopt_proximal;
          s.knot_spacing = knot_spacing;
          s.accuracy = accuracy;
          s.accuracy_levels = accuracy_levels;
          s.export_rate = export_rate;
          GuardedCallback guard{std::move(callback), {}, false};
          auto plan = std::make_shared<ScenePlan>();
          clear_stop_request();
          {
            py::gil_scoped_release release;
            try {
              *plan = solve_scene(*scene, s, [&guard](const IterationLog& l) { guard(l); });
            } catch (...) {
              clear_stop_request();
              throw;
            }
          }
          clear_stop_request();
          if (guard.error) throw std::move(*guard.error);
          return plan;
        },
        py::arg("scene"), py::arg("solver"), py::arg("hessian"), py::arg("max_iterations"), py::arg("initial"),
        py::arg("initial_csv"), py::arg("refine"), py::arg("ipopt_options"), py::arg("ipopt_gradient_scaling"),
        py::arg("ipopt_proximal"), py::arg("knot_spacing"), py::arg("accuracy"), py::arg("accuracy_levels"),
        py::arg("export_rate"), py::arg("callback"));
  m.def("_solve_summary", [](const ScenePlan& plan) { return solve_summary_json(plan); });
  m.def("_write_solve_folder", [](const std::string& dir, const ScenePlan& plan, int every) {
    py::gil_scoped_release release;
    return write_solve_folder(dir, plan, every).summary;
  }, py::arg("dir"), py::arg("plan"), py::arg("every") = 1);

  py::class_<SceneSimulation, std::shared_ptr<SceneSimulation>>(m, "_Simulation")
      .def_property_readonly("status", [](const SceneSimulation& s) { return s.status; })
      .def_property_readonly("ok", &SceneSimulation::ok)
      .def_property_readonly("failure", [](const SceneSimulation& s) { return s.failure; })
      .def_property_readonly("steps_done", &SceneSimulation::steps_done)
      .def_property_readonly("controls", [](const SceneSimulation& s) { return s.controls; })
      .def_property_readonly("seconds", [](const SceneSimulation& s) { return s.seconds; })
      .def("_states", [](const SceneSimulation& s, int nodes) { return states_array(s.states, nodes); });
  m.def("_simulate",
        [](ScenePtr scene, std::optional<MatX> controls, const std::string& controls_csv, bool explicit_euler) {
          SimulateSettings s;
          s.controls = std::move(controls);
          s.controls_csv = controls_csv;
          s.explicit_euler = explicit_euler;
          auto sim = std::make_shared<SceneSimulation>();
          py::gil_scoped_release release;
          *sim = simulate_scene(*scene, s);
          return sim;
        },
        py::arg("scene"), py::arg("controls"), py::arg("controls_csv"), py::arg("explicit_euler"));
  m.def("_simulation_summary",
        [](const Scene& scene, const SceneSimulation& sim) { return simulation_summary_json(scene, sim); });
  m.def("_write_simulation_folder", [](const std::string& dir, const Scene& scene, const SceneSimulation& sim, int every) {
    py::gil_scoped_release release;
    return write_simulation_folder(dir, scene, sim, every).summary;
  }, py::arg("dir"), py::arg("scene"), py::arg("simulation"), py::arg("every") = 1);

  m.def("_evaluate",
        [](ScenePtr scene, const MatX& controls, bool gradient) {
          ControlsEvaluation e;
          {
            py::gil_scoped_release release;
            e = evaluate_controls(*scene, controls, gradient);
          }
          py::dict d;
          d["ok"] = e.ok;
          d["failure"] = e.failure;
          d["objective"] = e.objective;
          py::dict terms;
          for (const auto& [name, value] : e.terms) terms[py::str(name)] = value;
          d["terms"] = terms;
          d["gradient"] = gradient && e.ok ? py::cast(e.gradient) : py::none();
          d["states"] = states_array(e.states, scene->mesh.num_nodes());
          return d;
        },
        py::arg("scene"), py::arg("controls"), py::arg("gradient"));

  m.def("_identify",
        [](const std::string& scene, const std::vector<std::string>& params, const std::string& markers,
           const std::vector<std::pair<std::string, std::string>>& data,
           const std::vector<std::pair<std::string, std::string>>& validate,
           const std::vector<std::pair<std::string, double>>& initial,
           const std::vector<std::tuple<std::string, double, double>>& bounds, double time_step, int max_iterations,
           const std::string& controls, const std::string& out) {
          IdentifySettings s;
          s.params = params;
          s.markers_csv = markers;
          for (const auto& [csv, sc] : data) s.data.push_back({csv, sc, controls});
          for (const auto& [csv, sc] : validate) s.validate.push_back({csv, sc, controls});
          s.initial = initial;
          for (const auto& [name, lo, hi] : bounds) s.bounds.push_back({name, lo, hi});
          s.time_step = time_step;
          s.lm.max_iterations = max_iterations;
          std::string summary;
          {
            py::gil_scoped_release release;
            const IdentifyResult r = identify_scene(scene, s);
            if (!out.empty()) write_identification_folder(out, r);
            summary = identification_summary_json(r);
          }
          return summary;
        });

  m.def("_refined_check",
        [](const ScenePlan& plan, int factor) {
          FLING_CHECK(factor >= 1, plan.scene->spec.file, "factor", std::to_string(factor), "must be >= 1");
          const SolveResult& r = plan.result;
          RefinedCheck c;
          {
            py::gil_scoped_release release;
            c = refined_check(*plan.scene, r.controls, r.trajectory.states, factor, plan.spline.get(), &r.knots);
          }
          py::dict d;
          d["factor"] = c.factor;
          d["time_step"] = c.time_step;
          d["ok"] = c.ok;
          if (!c.ok) d["failed_step"] = c.failed_step;
          else d["max_state_difference"] = c.max_state_difference, d["task"] = metric_list(c.task);
          return d;
        },
        py::arg("plan"), py::arg("factor"));
  // Issue 20: a plan on a plant (execute) and trial-to-trial correction; both return summary.json's text.
  m.def("_execute",
        [](ScenePtr scene, std::optional<MatX> controls, const std::string& csv, const std::string& plant,
           const std::string& markers, double capture_rate, double lead, const std::string& out) {
          py::gil_scoped_release release;
          const CommandedTrajectory command = controls ? commanded_from_controls(*scene, *controls) : commanded_from_csv(*scene, csv);
          PlanExecution e = execute_plan(*scene, command, read_plant(plant), 0, lead);
          if (!markers.empty() && e.run.ok) capture_execution(e, markers, capture_rate);
          return out.empty() ? execution_summary_json(*scene, e) : write_execution_folder(out, *scene, e);
        },
        py::arg("scene"), py::arg("controls"), py::arg("csv"), py::arg("plant"), py::arg("markers"),
        py::arg("capture_rate"), py::arg("lead"), py::arg("out"));
  m.def("_correct",
        [](ScenePtr scene, std::optional<MatX> controls, const std::string& csv, const std::string& plant, int trials,
           double tolerance, double lead, const std::string& out) {
          py::gil_scoped_release release;
          const MatX U0 = controls ? *controls : controls_at_steps(*scene, commanded_from_csv(*scene, csv));
          CorrectSettings settings;
          settings.trials = trials;
          settings.tolerance = tolerance;
          settings.lead = lead;
          const PlanCorrection c = correct_plan(*scene, U0, read_plant(plant), settings);
          return out.empty() ? correction_summary_json(*scene, c) : write_correction_folder(out, *scene, c);
        },
        py::arg("scene"), py::arg("controls"), py::arg("csv"), py::arg("plant"), py::arg("trials"), py::arg("tolerance"),
        py::arg("lead"), py::arg("out"));
  // Issue 35: a robot's correction, one throw per call (advance_correction); returns state.json's text.
  m.def("_correct_trial",
        [](ScenePtr scene, const std::string& state, std::optional<MatX> controls, const std::string& csv,
           std::optional<int> trials, std::optional<double> tolerance, std::optional<double> lead,
           std::optional<double> lambda, std::optional<double> rate, const std::string& measured) {
          py::gil_scoped_release release;
          std::optional<MatX> plan = controls;
          if (!plan && !csv.empty()) plan = controls_at_steps(*scene, commanded_from_csv(*scene, csv));
          CorrectSettings s;
          std::vector<std::string> given;
          if (trials) s.trials = *trials, given.push_back("trials");
          if (tolerance) s.tolerance = *tolerance, given.push_back("tolerance");
          if (lead) s.lead = *lead, given.push_back("lead");
          if (lambda) s.lambda = *lambda, given.push_back("lambda");
          if (rate) s.rate = *rate, given.push_back("rate");
          advance_correction(*scene, state, plan, s, given, measured);
          return read_input_file(path_in(state, "state.json"), "corrector state", kMaxTextInputBytes);
        },
        py::arg("scene"), py::arg("state"), py::arg("controls"), py::arg("csv"), py::arg("trials"), py::arg("tolerance"),
        py::arg("lead"), py::arg("lambda_"), py::arg("rate"), py::arg("measured"));
  // Issue 35: a lab's recording of a throw to measured.json; returns ingest.json's text.
  m.def("_ingest",
        [](ScenePtr scene, const std::string& trial, const std::string& markers, const std::string& robot_markers,
           double max_clock_offset, double max_delay, double max_gap, double marker_noise) {
          py::gil_scoped_release release;
          IngestSettings s;
          s.max_clock_offset = max_clock_offset;
          s.max_delay = max_delay;
          s.max_gap = max_gap;
          s.marker_noise = marker_noise;
          const std::vector<Marker> object = locate_markers(scene->mesh, read_markers_csv(markers), markers);
          const std::vector<RobotMarker> robot = read_robot_markers_csv(robot_markers, *scene->robot);
          const IngestReport r = ingest_trial(*scene, read_trial_recording(trial, *scene), object, robot, s, trial);
          return write_ingest_files(trial, *scene, task_observations(*scene), r);
        },
        py::arg("scene"), py::arg("trial"), py::arg("markers"), py::arg("robot_markers"), py::arg("max_clock_offset"),
        py::arg("max_delay"), py::arg("max_gap"), py::arg("marker_noise"));
  // Issue 21: the closed loop; returns summary.json's text.
  m.def("_control",
        [](ScenePtr scene, std::optional<MatX> controls, const std::string& csv, const std::string& plant,
           const std::string& kind, std::optional<double> tick, std::optional<int> iterations,
           std::optional<double> time_budget, const std::string& latency,
           const std::string& gains, double gains_lambda, const std::string& markers, double observer_energy,
           const std::string& out) {
          py::gil_scoped_release release;
          const MatX plan = controls ? *controls : controls_at_steps(*scene, commanded_from_csv(*scene, csv));
          ControllerSettings s = controller_defaults(*scene);
          s.kind = parse_controller(kind, "controller");
          if (tick) s.tick = *tick;
          if (iterations) s.iterations = *iterations;
          if (time_budget) s.time_budget = *time_budget;
          s.set_latency(latency, "latency");
          FLING_CHECK(gains == "ddp" || gains == "ilqr", "", "gains", gains, "expected ddp or ilqr");
          s.second_order = gains == "ddp";
          s.gains_lambda = gains_lambda;
          if (!markers.empty()) s.markers = read_markers_csv(markers), s.markers_file = markers;
          s.observer_energy = observer_energy;
          const ClosedLoopRun run = run_closed_loop(*scene, plan, read_plant(plant), s);
          return out.empty() ? closed_loop_summary_json(*scene, run) : write_closed_loop_folder(out, *scene, run);
        },
        py::arg("scene"), py::arg("controls"), py::arg("csv"), py::arg("plant"), py::arg("kind"), py::arg("tick"),
        py::arg("iterations"), py::arg("time_budget"), py::arg("latency"), py::arg("gains"), py::arg("gains_lambda"),
        py::arg("markers"), py::arg("observer_energy"), py::arg("out"));
  m.def("has_ipopt", &has_ipopt, "True when this fling was built with the Ipopt solver.");
}
