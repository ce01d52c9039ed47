// SPDX-License-Identifier: MIT
#include "fling/api/checkpoint.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "fling/api/json_fields.hpp"
#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "fling-solve-checkpoint-1";

json log_json(const IterationLog& l) {
  return {{"iteration", l.iteration}, {"objective", l.objective}, {"gradient_norm", l.gradient_norm},
          {"lambda", l.lambda}, {"alpha", l.alpha}, {"exact_hessian", l.exact_hessian}, {"rollouts", l.rollouts},
          {"constraint_violation", l.constraint_violation}, {"constraint_violation_norm", l.constraint_violation_norm},
          {"dual_infeasibility", l.dual_infeasibility}, {"seconds", l.seconds}, {"rollout_seconds", l.rollout_seconds},
          {"derivative_seconds", l.derivative_seconds}, {"solve_seconds", l.solve_seconds},
          {"transition_seconds", l.transition_seconds}};
}

json metrics_of(const std::vector<TaskMetric>& metrics) {
  json out = json::array();
  for (const TaskMetric& m : metrics)
    out.push_back({{"name", m.name}, {"kind", m.kind}, {"step", m.step}, {"time", m.time}, {"distance", m.distance},
                   {"max_distance", m.max_distance}, {"speed", m.speed}, {"speed_along", m.speed_along}});
  return out;
}

json level_json(const AccuracyLevel& l) {
  return {{"time_step", l.time_step}, {"steps", l.steps}, {"status", std::string(to_string(l.status))},
          {"iterations", l.iterations}, {"objective", l.objective}, {"seconds", l.seconds},
          {"cpu_seconds", l.cpu_seconds}, {"at_h", metrics_of(l.at_h)}, {"at_half", metrics_of(l.at_half)},
          {"half_ok", l.half_ok}, {"agreed", l.agreed},
          {"change", {{"position", l.change.position}, {"velocity", l.change.velocity},
                      {"position_metric", l.change.position_metric}, {"velocity_metric", l.change.velocity_metric}}}};
}

std::vector<TaskMetric> metrics_from(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_array()) throw InputError(file, where, "", "expected an array of task metrics");
  std::vector<TaskMetric> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "/" + std::to_string(i);
    TaskMetric m;
    m.name = get<std::string>(j[i], "name", file, at);
    m.kind = get<std::string>(j[i], "kind", file, at);
    m.step = get<int>(j[i], "step", file, at);
    m.time = get<double>(j[i], "time", file, at);
    m.distance = get<double>(j[i], "distance", file, at);
    m.max_distance = get<double>(j[i], "max_distance", file, at);
    m.speed = get<double>(j[i], "speed", file, at);
    m.speed_along = get<double>(j[i], "speed_along", file, at);
    out.push_back(std::move(m));
  }
  return out;
}

AccuracyLevel level_from(const json& j, const std::string& file, const std::string& where) {
  AccuracyLevel l;
  l.time_step = get<double>(j, "time_step", file, where);
  l.steps = get<int>(j, "steps", file, where);
  l.status = parse_solve_status(get<std::string>(j, "status", file, where), file, where + "/status");
  l.iterations = get<int>(j, "iterations", file, where);
  l.objective = get<double>(j, "objective", file, where);
  l.seconds = get<double>(j, "seconds", file, where);
  l.cpu_seconds = get<double>(j, "cpu_seconds", file, where);
  if (!j.contains("at_h") || !j.contains("at_half")) throw InputError(file, where + "/at_h", "", "missing");
  l.at_h = metrics_from(j.at("at_h"), file, where + "/at_h");
  l.at_half = metrics_from(j.at("at_half"), file, where + "/at_half");
  l.half_ok = get<bool>(j, "half_ok", file, where);
  l.agreed = get<bool>(j, "agreed", file, where);
  if (!j.contains("change")) throw InputError(file, where + "/change", "", "missing");
  const json& c = j.at("change");
  l.change.position = get<double>(c, "position", file, where + "/change");
  l.change.velocity = get<double>(c, "velocity", file, where + "/change");
  l.change.position_metric = get<std::string>(c, "position_metric", file, where + "/change");
  l.change.velocity_metric = get<std::string>(c, "velocity_metric", file, where + "/change");
  return l;
}

}  // namespace

void write_checkpoint(const std::string& path, const SolveCheckpoint& c) {
  const SolveSettings& s = c.settings;
  json settings = {{"solver", std::string(to_string(s.solver))}, {"refine", s.refine}};
  if (s.hessian) settings["hessian"] = *s.hessian;
  if (s.max_iterations) settings["max_iterations"] = *s.max_iterations;
  if (s.knot_spacing) settings["knot_spacing"] = *s.knot_spacing;
  if (!s.material.empty()) settings["material"] = s.material;
  if (s.export_rate) settings["export_rate"] = *s.export_rate;
  if (s.accuracy) settings["accuracy"] = *s.accuracy;
  if (s.accuracy_levels) settings["accuracy_levels"] = *s.accuracy_levels;
  json j = {{"format", kFormat}, {"scene_file", c.scene_file}, {"settings", settings}, {"decision", matrix_json(c.decision)}};
  if (c.resume) {
    const SolverState& st = c.resume->state;
    json log = json::array();
    for (const IterationLog& l : c.resume->log) log.push_back(log_json(l));
    j["state"] = {{"iteration", st.iteration}, {"lambda", st.lambda}, {"exact_terms", st.exact_terms},
                  {"full_step_seen", st.full_step_seen}, {"exact_wait", st.exact_wait}, {"exact_backoff", st.exact_backoff}};
    j["log"] = log;
  }
  if (c.accuracy_levels) {
    json levels = json::array();
    for (const AccuracyLevel& l : *c.accuracy_levels) levels.push_back(level_json(l));
    j["accuracy"] = {{"levels", levels}};
  }
  write_text_file(path, j.dump(1) + "\n");
}

void write_solve_checkpoint(const std::string& scene_file, const SolveSettings& settings, const MatX& decision,
                            std::optional<SolveResume> state, const std::vector<AccuracyLevel>* levels_done) {
  SolveCheckpoint c;
  c.scene_file = scene_file;
  c.settings = settings;
  c.decision = decision;
  c.resume = std::move(state);
  if (levels_done) c.accuracy_levels = *levels_done;
  write_checkpoint(settings.checkpoint, c);
}

SolveCheckpoint read_checkpoint(const std::string& path) {
  std::error_code ec;  // anything but "nothing there" gets read_input_file's own message
  FLING_CHECK(std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found, path, "",
              "", "no checkpoint here (is this the output folder of an interrupted solve?)");
  const std::string text = read_input_file(path, "checkpoint", kMaxTextInputBytes);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path, "", "", std::string("not a checkpoint: ") + e.what());
  }
  FLING_CHECK(j.is_object() && j.value("format", "") == kFormat, path, "/format", j.is_object() ? j.value("format", "") : "",
              "expected ", kFormat);
  SolveCheckpoint c;
  c.scene_file = get<std::string>(j, "scene_file", path, "");
  if (!j.contains("settings")) throw InputError(path, "/settings", "", "missing");
  const json& s = j.at("settings");
  c.settings.solver = parse_solver(get<std::string>(s, "solver", path, "/settings"), path, "/settings/solver");
  FLING_CHECK(c.settings.solver != SolverKind::ipopt, path, "/settings/solver", "ipopt", "Ipopt solves have no checkpoint");
  c.settings.refine = get<int>(s, "refine", path, "/settings");
  if (s.contains("hessian")) c.settings.hessian = get<std::string>(s, "hessian", path, "/settings");
  if (s.contains("max_iterations")) c.settings.max_iterations = get<int>(s, "max_iterations", path, "/settings");
  if (s.contains("knot_spacing")) c.settings.knot_spacing = get<double>(s, "knot_spacing", path, "/settings");
  if (s.contains("material")) c.settings.material = get<std::string>(s, "material", path, "/settings");
  if (s.contains("export_rate")) c.settings.export_rate = get<double>(s, "export_rate", path, "/settings");
  if (s.contains("accuracy")) c.settings.accuracy = get<double>(s, "accuracy", path, "/settings");
  if (s.contains("accuracy_levels")) c.settings.accuracy_levels = get<int>(s, "accuracy_levels", path, "/settings");
  if (!j.contains("decision")) throw InputError(path, "/decision", "", "missing");
  c.decision = matrix_of(j.at("decision"), path, "/decision");
  if (j.contains("accuracy")) {
    const json& levels = j.at("accuracy").is_object() && j.at("accuracy").contains("levels") ? j.at("accuracy").at("levels") : json();
    FLING_CHECK(levels.is_array(), path, "/accuracy/levels", "", "expected the accuracy levels done (an array)");
    c.accuracy_levels.emplace();
    for (size_t i = 0; i < levels.size(); ++i)
      c.accuracy_levels->push_back(level_from(levels[i], path, "/accuracy/levels/" + std::to_string(i)));
  }
  if (!j.contains("state")) {
    FLING_CHECK(c.accuracy_levels.has_value(), path, "/state", "", "missing (only an accuracy level's start has none)");
    return c;
  }
  c.resume.emplace();
  SolveResume& resume = *c.resume;
  const json& st = j.at("state");
  resume.state.iteration = get<int>(st, "iteration", path, "/state");
  resume.state.lambda = get<double>(st, "lambda", path, "/state");
  resume.state.exact_terms = get<bool>(st, "exact_terms", path, "/state");
  resume.state.full_step_seen = get<bool>(st, "full_step_seen", path, "/state");
  // Absent in checkpoints written before the adaptive Hessian's backoff: no wait then.
  if (st.contains("exact_wait")) resume.state.exact_wait = get<int>(st, "exact_wait", path, "/state");
  if (st.contains("exact_backoff")) resume.state.exact_backoff = get<int>(st, "exact_backoff", path, "/state");
  if (!j.contains("log")) throw InputError(path, "/log", "", "missing");
  const json& log = j.at("log");
  FLING_CHECK(log.is_array() && !log.empty(), path, "/log", "", "expected the iterations so far");
  for (size_t i = 0; i < log.size(); ++i) {
    const std::string where = "/log/" + std::to_string(i);
    IterationLog l;
    l.iteration = get<int>(log[i], "iteration", path, where);
    l.objective = get<double>(log[i], "objective", path, where);
    l.gradient_norm = get<double>(log[i], "gradient_norm", path, where);
    l.lambda = get<double>(log[i], "lambda", path, where);
    l.alpha = get<double>(log[i], "alpha", path, where);
    l.exact_hessian = get<bool>(log[i], "exact_hessian", path, where);
    l.rollouts = get<int>(log[i], "rollouts", path, where);
    l.constraint_violation = get<double>(log[i], "constraint_violation", path, where);
    l.constraint_violation_norm = get<double>(log[i], "constraint_violation_norm", path, where);
    l.dual_infeasibility = get<double>(log[i], "dual_infeasibility", path, where);
    l.seconds = get<double>(log[i], "seconds", path, where);
    l.rollout_seconds = get<double>(log[i], "rollout_seconds", path, where);
    l.derivative_seconds = get<double>(log[i], "derivative_seconds", path, where);
    l.solve_seconds = get<double>(log[i], "solve_seconds", path, where);
    l.transition_seconds = get<double>(log[i], "transition_seconds", path, where);
    resume.log.push_back(l);
  }
  FLING_CHECK(resume.log.back().iteration == resume.state.iteration, path, "/state/iteration",
              std::to_string(resume.state.iteration), "does not match the log's last entry");
  return c;
}

}  // namespace fling
