// SPDX-License-Identifier: MIT
#include "fling/api/corrector_files.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fling/api/execute_plan.hpp"
#include "fling/api/json_fields.hpp"
#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/joint_trajectory_json.hpp"
#include "fling/io/output_file.hpp"

namespace fling {
namespace {

using nlohmann::json;

/// FNV-1a, 64 bits, as 16 hex digits: a file's identity across calls (not a security hash).
std::string digest(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}
constexpr const char* kStateFormat = "fling-corrector-state-1";
constexpr const char* kMeasurementFormat = "fling-measurement-1";

json doubles_json(const std::vector<double>& v) { return v; }

json record_json(const TrialRecord& t) {
  json j = {{"trial", t.trial}, {"controls", matrix_json(t.controls)}, {"lambda", t.lambda}, {"step_norm", t.step_norm},
            {"radius", t.radius}, {"expected_residual", vector_json(t.expected_residual)}, {"ok", t.ok},
            {"accepted", t.accepted}, {"residual", vector_json(t.residual)}, {"measured_objective", t.measured_objective},
            {"measured_miss", doubles_json(t.measured_miss)}, {"predicted_miss", doubles_json(t.predicted_miss)},
            {"expected_miss", doubles_json(t.expected_miss)}, {"max_position_miss", t.max_position_miss}};
  json measured = json::array();
  for (const VecX& m : t.measured) measured.push_back(vector_json(m));
  j["measured"] = measured;
  return j;
}

TrialRecord record_from(const json& j, const std::string& file, const std::string& at) {
  TrialRecord t;
  t.trial = get<int>(j, "trial", file, at);
  if (!j.contains("controls")) throw InputError(file, at + "/controls", "", "missing");
  t.controls = matrix_of(j.at("controls"), file, at + "/controls");
  t.lambda = get<double>(j, "lambda", file, at);
  t.step_norm = get<double>(j, "step_norm", file, at);
  t.radius = get<double>(j, "radius", file, at);
  t.expected_residual = vector_of(get<json>(j, "expected_residual", file, at), file, at + "/expected_residual");
  t.ok = get<bool>(j, "ok", file, at);
  t.accepted = get<bool>(j, "accepted", file, at);
  t.residual = vector_of(get<json>(j, "residual", file, at), file, at + "/residual");
  t.measured_objective = get<double>(j, "measured_objective", file, at);
  t.measured_miss = get<std::vector<double>>(j, "measured_miss", file, at);
  t.predicted_miss = get<std::vector<double>>(j, "predicted_miss", file, at);
  t.expected_miss = get<std::vector<double>>(j, "expected_miss", file, at);
  t.max_position_miss = get<double>(j, "max_position_miss", file, at);
  const json measured = get<json>(j, "measured", file, at);
  for (size_t i = 0; i < measured.size(); ++i)
    t.measured.push_back(vector_of(measured[i], file, at + "/measured/" + std::to_string(i)));
  return t;
}

json parse_json_file(const std::string& path, const char* what) {
  const std::string text = read_input_file(path, what, kMaxTextInputBytes);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(path, "", "", std::string("not JSON: ") + e.what());
  }
}


}  // namespace

JointTrajectory plan_joint_trajectory(const Scene& scene, const MatX& U) {
  JointTrajectory jt;
  jt.joint_names = controlled_names(*scene.robot);
  jt.positions.resize(U.rows() + 1, U.cols());
  jt.positions.row(0) = scene.initial_controls.transpose();
  jt.positions.bottomRows(U.rows()) = U;
  for (Eigen::Index k = 0; k <= U.rows(); ++k) jt.times.push_back(static_cast<double>(k) * scene.spec.time_step);
  return jt;
}

bool has_corrector_state(const std::string& dir) { return is_regular_input_file(path_in(dir, "state.json")); }

void write_corrector_state(const std::string& dir, const Scene& scene, const StoredCorrection& correction) {
  const CorrectSettings& settings = correction.settings;
  const CorrectorState& state = correction.state;
  ensure_directory(dir);
  if (!state.finished) {
    // The plan first, the state that names it last: a crash between them leaves the previous state.
    const std::string sub = path_in(dir, "trial_" + std::to_string(state.next.trial));
    ensure_directory(sub);
    // controls.csv: the plan on the model's clock; command.csv and joint_trajectory.json: what the robot is sent
    // (the lead applied, at its controller's rate).
    write_joint_trajectory_csv(path_in(sub, "controls.csv"), plan_joint_trajectory(scene, state.next.controls));
    const double rate = settings.rate > 0 ? settings.rate : 1 / scene.spec.time_step;
    const JointTrajectory sent = to_joint_trajectory(
        scene, sampled_at_rate(scene, advanced(commanded_from_controls(scene, state.next.controls), settings.lead), rate));
    write_joint_trajectory_csv(path_in(sub, "command.csv"), sent);
    write_ros_joint_trajectory_json(path_in(sub, "joint_trajectory.json"), sent, scene.robot->links.front());
  }
  json trials = json::array();
  for (const TrialRecord& t : state.trials) trials.push_back(record_json(t));
  json j = {{"format", kStateFormat},
            {"scene", scene.spec.name},
            {"steps", scene.spec.steps},
            {"time_step", scene.spec.time_step},
            {"joints", controlled_names(*scene.robot)},
            {"settings",
             {{"trials", settings.trials}, {"lambda", settings.lambda}, {"lambda_factor", settings.lambda_factor},
              {"shrink", settings.shrink}, {"tolerance", settings.tolerance}, {"lead", settings.lead},
              {"rate", settings.rate}}},
            {"finished", state.finished},
            {"best_trial", state.best_trial},
            {"lambda", state.lambda},
            {"radius", state.radius},
            {"trials", trials},
            {"measurements", correction.measurements}};
  if (!state.finished) j["next"] = record_json(state.next);
  write_text_file(path_in(dir, "state.json"), j.dump(1) + "\n");
}

StoredCorrection read_corrector_state(const std::string& dir, const Scene& scene) {
  const std::string path = path_in(dir, "state.json");
  const json j = parse_json_file(path, "corrector state");
  FLING_CHECK(j.is_object() && j.value("format", "") == kStateFormat, path, "/format",
              j.is_object() ? j.value("format", "") : "", "expected ", kStateFormat);
  const auto name = get<std::string>(j, "scene", path, "");
  FLING_CHECK(name == scene.spec.name, path, "/scene", name, "this state corrects another scene (", scene.spec.name, ")");
  const int steps = get<int>(j, "steps", path, "");
  FLING_CHECK(steps == scene.spec.steps, path, "/steps", std::to_string(steps), "the scene has ", scene.spec.steps, " steps");
  const double h = get<double>(j, "time_step", path, "");
  FLING_CHECK(h == scene.spec.time_step, path, "/time_step", std::to_string(h), "the scene's is ", scene.spec.time_step, " s");
  const auto joints = get<std::vector<std::string>>(j, "joints", path, "");
  FLING_CHECK(joints == controlled_names(*scene.robot), path, "/joints", "", "the scene controls other joints");
  StoredCorrection c;
  const json s = get<json>(j, "settings", path, "");
  c.settings.trials = get<int>(s, "trials", path, "/settings");
  c.settings.lambda = get<double>(s, "lambda", path, "/settings");
  c.settings.lambda_factor = get<double>(s, "lambda_factor", path, "/settings");
  c.settings.shrink = get<double>(s, "shrink", path, "/settings");
  c.settings.tolerance = get<double>(s, "tolerance", path, "/settings");
  c.settings.lead = get<double>(s, "lead", path, "/settings");
  c.settings.rate = get<double>(s, "rate", path, "/settings");
  try {
    c.settings.validate();
  } catch (const InputError& e) {
    throw e.located(path, "/settings");
  }
  c.state.finished = get<bool>(j, "finished", path, "");
  c.state.best_trial = get<int>(j, "best_trial", path, "");
  c.state.lambda = get<double>(j, "lambda", path, "");
  c.state.radius = get<double>(j, "radius", path, "");
  if (j.contains("measurements")) c.measurements = get<std::vector<std::string>>(j, "measurements", path, "");
  const json trials = get<json>(j, "trials", path, "");
  FLING_CHECK(trials.is_array(), path, "/trials", trials.dump().substr(0, 80), "expected the array of the trials measured so far");
  for (size_t i = 0; i < trials.size(); ++i) {
    c.state.trials.push_back(record_from(trials[i], path, "/trials/" + std::to_string(i)));
    FLING_CHECK(c.state.trials.back().trial == static_cast<int>(i), path, "/trials/" + std::to_string(i) + "/trial",
                std::to_string(c.state.trials.back().trial), "trials must be numbered 0, 1, … in order");
  }
  if (trials.empty())
    FLING_CHECK(c.state.best_trial == -1 && !c.state.finished, path, "/best_trial", std::to_string(c.state.best_trial),
                "must be -1 (and the correction not finished) before the first trial is measured");
  else
    FLING_CHECK(c.state.best_trial >= 0 && c.state.best_trial < static_cast<int>(trials.size()) &&
                    c.state.trials[static_cast<size_t>(c.state.best_trial)].accepted,
                path, "/best_trial", std::to_string(c.state.best_trial), "must name an accepted trial");
  if (!c.state.finished) {
    c.state.next = record_from(get<json>(j, "next", path, ""), path, "/next");
    FLING_CHECK(c.state.next.trial == static_cast<int>(trials.size()), path, "/next/trial",
                std::to_string(c.state.next.trial), "must follow the last trial measured");
  }
  const auto check_size = [&](const MatX& U, const std::string& field) {
    FLING_CHECK(U.rows() == steps && U.cols() == static_cast<Eigen::Index>(joints.size()), path, field,
                std::to_string(U.rows()) + "x" + std::to_string(U.cols()), "expected ", steps, " × ", joints.size());
  };
  for (size_t i = 0; i < c.state.trials.size(); ++i) check_size(c.state.trials[i].controls, "/trials/" + std::to_string(i) + "/controls");
  if (!c.state.finished) check_size(c.state.next.controls, "/next/controls");
  return c;
}

StoredCorrection advance_correction(const Scene& scene, const std::string& dir, const std::optional<MatX>& plan,
                                    const CorrectSettings& settings, const std::vector<std::string>& changed_settings,
                                    const std::string& measured) {
  StoredCorrection c;
  if (!has_corrector_state(dir)) {
    FLING_CHECK(plan.has_value(), dir, "--plan", "", "no corrector state here yet: start it from a plan (--plan DIR)");
    c.settings = settings;
    c.state = TrialCorrector(scene, c.settings).start(*plan);
  } else {
    c = read_corrector_state(dir, scene);
    FLING_CHECK(!plan, dir, "--plan", "", "the state already holds its plans; a new plan starts a new --state folder");
    for (const std::string& option : changed_settings)
      FLING_CHECK(false, dir, option, "", "the state keeps the settings it was started with; a new --state folder takes new ones");
  }
  if (!measured.empty()) {
    FLING_CHECK(!c.state.finished, dir, "--measured", measured,
                "the correction is finished (best trial ", c.state.best_trial, "): no throw was asked for");
    const TrialCorrector corrector(scene, c.settings);
    const std::string file = measurement_path(measured);
    const TrialMeasurement m = read_measurement_json(file, scene, corrector.observations());
    const std::string id = digest(read_input_file(file, "measurement", kMaxTextInputBytes));
    for (size_t k = 0; k < c.measurements.size(); ++k)
      FLING_CHECK(c.measurements[k] != id, file, "", "", "this throw was recorded already, as trial ", k,
                  ": measure the next plan (", dir, "/trial_", c.state.next.trial, "/) first");
    corrector.record(c.state, m.values, file);
    c.measurements.resize(c.state.trials.size() - 1);
    c.measurements.push_back(id);
  }
  write_corrector_state(dir, scene, c);
  return c;
}

std::string measurement_path(const std::string& trial) {
  return std::filesystem::is_directory(trial) ? path_in(trial, "measured.json") : trial;
}

void write_measurement_json(const std::string& path, const Scene& scene, const std::vector<TaskObservation>& observations,
                            const TrialMeasurement& m) {
  json j = {{"format", kMeasurementFormat}, {"scene", scene.spec.name}, {"ok", m.ok}};
  if (!m.ok) j["failure"] = m.failure;
  json obs = json::array();
  for (size_t i = 0; m.ok && i < observations.size(); ++i)
    obs.push_back({{"name", observations[i].name}, {"kind", observations[i].kind}, {"time", observations[i].step * scene.spec.time_step},
                   {"value", vector_json(m.values[i])}});
  j["observations"] = obs;
  write_text_file(path, j.dump(1) + "\n");
}

TrialMeasurement read_measurement_json(const std::string& path, const Scene& scene,
                                       const std::vector<TaskObservation>& observations) {
  const json j = parse_json_file(path, "measurement");
  FLING_CHECK(j.is_object() && j.value("format", "") == kMeasurementFormat, path, "/format",
              j.is_object() ? j.value("format", "") : "", "expected ", kMeasurementFormat);
  const auto name = get<std::string>(j, "scene", path, "");
  FLING_CHECK(name == scene.spec.name, path, "/scene", name, "a measurement of another scene (", scene.spec.name, ")");
  TrialMeasurement m;
  m.ok = get<bool>(j, "ok", path, "");
  if (!m.ok) {
    m.failure = j.value("failure", "the throw failed");
    return m;
  }
  const json obs = get<json>(j, "observations", path, "");
  FLING_CHECK(obs.is_array(), path, "/observations", "", "expected an array");
  m.values.resize(observations.size());
  std::vector<bool> seen(observations.size(), false);
  for (size_t k = 0; k < obs.size(); ++k) {
    const std::string at = "/observations/" + std::to_string(k);
    const auto n = get<std::string>(obs[k], "name", path, at);
    size_t i = 0;
    while (i < observations.size() && observations[i].name != n) ++i;
    FLING_CHECK(i < observations.size(), path, at + "/name", n, "the scene's objective has no such target, velocity target or placement");
    FLING_CHECK(!seen[i], path, at + "/name", n, "measured twice");
    const auto kind = get<std::string>(obs[k], "kind", path, at);
    FLING_CHECK(kind == observations[i].kind, path, at + "/kind", kind, "the scene's ", n, " is a ", observations[i].kind);
    m.values[i] = vector_of(get<json>(obs[k], "value", path, at), path, at + "/value");
    FLING_CHECK(m.values[i].size() == observations[i].reference.size(), path, at + "/value", std::to_string(m.values[i].size()) + " numbers",
                "expected ", observations[i].reference.size());
    FLING_CHECK(m.values[i].allFinite(), path, at + "/value", "", "not all finite numbers");
    seen[i] = true;
  }
  for (size_t i = 0; i < observations.size(); ++i)
    FLING_CHECK(seen[i], path, "/observations", observations[i].name, "not measured (every task observation is needed)");
  return m;
}

}  // namespace fling
