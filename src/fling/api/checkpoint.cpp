// SPDX-License-Identifier: MIT
#include "fling/api/checkpoint.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "fling-solve-checkpoint-1";

json matrix_json(const MatX& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row(static_cast<size_t>(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[static_cast<size_t>(j)] = m(i, j);
    rows.push_back(row);
  }
  return rows;
}

json log_json(const IterationLog& l) {
  return {{"iteration", l.iteration}, {"objective", l.objective}, {"gradient_norm", l.gradient_norm},
          {"lambda", l.lambda}, {"alpha", l.alpha}, {"exact_hessian", l.exact_hessian}, {"rollouts", l.rollouts},
          {"constraint_violation", l.constraint_violation}, {"constraint_violation_norm", l.constraint_violation_norm},
          {"dual_infeasibility", l.dual_infeasibility}, {"seconds", l.seconds}, {"rollout_seconds", l.rollout_seconds},
          {"derivative_seconds", l.derivative_seconds}, {"solve_seconds", l.solve_seconds},
          {"transition_seconds", l.transition_seconds}};
}

/// Reads j[key] as T; InputError naming the file and the field otherwise.
template <class T>
T get(const json& j, const std::string& key, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(file, where + "/" + key, "", "missing");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception& e) {
    throw InputError(file, where + "/" + key, j.at(key).dump().substr(0, 80), std::string("malformed: ") + e.what());
  }
}

MatX matrix_of(const json& j, const std::string& file, const std::string& field) {
  if (!j.is_array()) throw InputError(file, field, "", "expected an array of rows");
  MatX m;
  for (size_t i = 0; i < j.size(); ++i) {
    std::vector<double> row;
    try {
      row = j[i].get<std::vector<double>>();
    } catch (const json::exception&) {
      throw InputError(file, field + "/" + std::to_string(i), j[i].dump().substr(0, 80), "expected a row of numbers");
    }
    if (i == 0) m.resize(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(row.size()));
    if (static_cast<Eigen::Index>(row.size()) != m.cols())
      throw InputError(file, field + "/" + std::to_string(i), std::to_string(row.size()), "rows differ in length");
    for (size_t c = 0; c < row.size(); ++c) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) = row[c];
  }
  return m;
}

}  // namespace

void write_checkpoint(const std::string& path, const SolveCheckpoint& c) {
  const SolveSettings& s = c.settings;
  json settings = {{"solver", std::string(to_string(s.solver))}, {"refine", s.refine}};
  if (s.hessian) settings["hessian"] = *s.hessian;
  if (s.max_iterations) settings["max_iterations"] = *s.max_iterations;
  if (s.knot_spacing) settings["knot_spacing"] = *s.knot_spacing;
  if (s.export_rate) settings["export_rate"] = *s.export_rate;
  const SolverState& st = c.resume.state;
  json log = json::array();
  for (const IterationLog& l : c.resume.log) log.push_back(log_json(l));
  const json j = {{"format", kFormat},
                  {"scene_file", c.scene_file},
                  {"settings", settings},
                  {"state", {{"iteration", st.iteration}, {"lambda", st.lambda}, {"exact_terms", st.exact_terms},
                             {"full_step_seen", st.full_step_seen}, {"exact_wait", st.exact_wait},
                             {"exact_backoff", st.exact_backoff}}},
                  {"decision", matrix_json(c.decision)},
                  {"log", log}};
  write_text_file(path, j.dump(1) + "\n");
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
  const json& s = j.at("settings");
  c.settings.solver = parse_solver(get<std::string>(s, "solver", path, "/settings"), path, "/settings/solver");
  FLING_CHECK(c.settings.solver != SolverKind::ipopt, path, "/settings/solver", "ipopt", "Ipopt solves have no checkpoint");
  c.settings.refine = get<int>(s, "refine", path, "/settings");
  if (s.contains("hessian")) c.settings.hessian = get<std::string>(s, "hessian", path, "/settings");
  if (s.contains("max_iterations")) c.settings.max_iterations = get<int>(s, "max_iterations", path, "/settings");
  if (s.contains("knot_spacing")) c.settings.knot_spacing = get<double>(s, "knot_spacing", path, "/settings");
  if (s.contains("export_rate")) c.settings.export_rate = get<double>(s, "export_rate", path, "/settings");
  const json& st = j.at("state");
  c.resume.state.iteration = get<int>(st, "iteration", path, "/state");
  c.resume.state.lambda = get<double>(st, "lambda", path, "/state");
  c.resume.state.exact_terms = get<bool>(st, "exact_terms", path, "/state");
  c.resume.state.full_step_seen = get<bool>(st, "full_step_seen", path, "/state");
  // Absent in checkpoints written before the adaptive Hessian's backoff: no wait then.
  if (st.contains("exact_wait")) c.resume.state.exact_wait = get<int>(st, "exact_wait", path, "/state");
  if (st.contains("exact_backoff")) c.resume.state.exact_backoff = get<int>(st, "exact_backoff", path, "/state");
  c.decision = matrix_of(j.at("decision"), path, "/decision");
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
    c.resume.log.push_back(l);
  }
  FLING_CHECK(c.resume.log.back().iteration == c.resume.state.iteration, path, "/state/iteration",
              std::to_string(c.resume.state.iteration), "does not match the log's last entry");
  return c;
}

}  // namespace fling
