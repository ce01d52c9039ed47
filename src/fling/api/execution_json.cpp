// SPDX-License-Identifier: MIT
#include "fling/api/execution_json.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "fling/api/metrics_json.hpp"

namespace fling {
namespace {

using nlohmann::json;

using api_detail::metrics_json;

json vec_json(const VecX& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json plant_json(const Plant& p) {
  const SceneOverrides& o = p.spec.overrides;
  json overrides = json::object();
  const auto param = [&](const char* key, const std::optional<ParameterOverride>& v) {
    if (!v) return;
    overrides[key] = v->value ? json(*v->value) : json{{"scale", v->scale}};
  };
  param("density", o.density);
  param("shear_modulus", o.shear_modulus);
  param("bulk_modulus", o.bulk_modulus);
  if (o.stiffness_scale) overrides["stiffness"] = {{"scale", *o.stiffness_scale}};
  param("damping", o.damping);
  param("coupling_weight", o.coupling_weight);
  param("cable_stiffness", o.cable_stiffness);
  if (o.gravity) overrides["gravity"] = vec_json(*o.gravity);
  return {{"name", p.spec.name},
          {"file", p.spec.file},
          {"overrides", overrides},
          {"tracking", {{"delay", vec_json(p.tracking.delay)}, {"lag", vec_json(p.tracking.lag)}}},
          {"noise", {{"position", p.spec.noise.position}, {"seed", p.spec.noise.seed}}},
          {"refine", p.spec.refine},
          {"time_step", p.scene->spec.time_step},
          {"steps", p.scene->spec.steps}};
}

json observations_json(const std::vector<TaskObservation>& obs, const std::vector<VecX>* values,
                       const std::vector<double>* miss) {
  json out = json::array();
  for (size_t i = 0; i < obs.size(); ++i) {
    json j = {{"name", obs[i].name}, {"kind", obs[i].kind}, {"step", obs[i].step}, {"reference", vec_json(obs[i].reference)}};
    if (values && i < values->size()) j["value"] = vec_json((*values)[i]), j["miss"] = observation_miss(obs[i], (*values)[i]);
    if (miss && i < miss->size()) j["miss"] = (*miss)[i];
    out.push_back(j);
  }
  return out;
}

void add_files(json& summary, const ResultFiles* files) {
  if (!files) return;
  for (const auto& [role, path] : files->paths) summary["files"][role] = path;
  if (files->viewer_frame_stride > 1) summary["viewer_frame_stride"] = files->viewer_frame_stride;
}

json disturbances_json(const Plant& p) {
  json out = json::array();
  for (size_t i = 0; i < p.spec.disturbances.size() && i < p.impulses.size(); ++i) {
    const Vec3& J = p.spec.disturbances[i].impulse;
    const Vec3& dv = p.impulses[i].velocity_change;
    out.push_back({{"time", p.spec.disturbances[i].time},
                   {"impulse", {J.x(), J.y(), J.z()}},
                   {"nodes", p.impulses[i].nodes.size()},
                   {"velocity_change", {dv.x(), dv.y(), dv.z()}}});
  }
  return out;
}

}  // namespace

std::string closed_loop_summary_json(const Scene& scene, const ClosedLoopRun& run, const ResultFiles* files) {
  json s = {{"command", "control"}, {"scene", scene.spec.name}, {"plant", plant_json(run.plant)}};
  s["plant"]["disturbances"] = disturbances_json(run.plant);
  const ControllerSettings& c = run.settings;
  s["controller"] = {{"kind", std::string(to_string(c.kind))}, {"tick", run.tick_period}};
  if (c.kind == ControllerKind::mpc)
    s["controller"]["iterations"] = c.iterations, s["controller"]["time_budget"] = c.time_budget;
  if (c.kind == ControllerKind::feedback) s["controller"]["gains"] = c.second_order ? "ddp" : "ilqr";
  s["controller"]["latency"] = c.latency ? json(*c.latency) : json(c.cpu_clock ? "cpu" : "wall");
  if (c.markers.empty()) {
    s["controller"]["observes"] = "state";
  } else {
    s["controller"]["observes"] = "markers";
    s["controller"]["markers"] = c.markers.size();
    s["controller"]["observer_energy"] = c.observer_energy;
    const auto stats = [](const std::vector<double>& v) {
      double worst = 0, mean = 0;
      for (double e : v) worst = std::max(worst, e), mean += e;
      if (!v.empty()) mean /= static_cast<double>(v.size());
      return json{{"max", worst}, {"mean", mean}, {"final", v.empty() ? 0.0 : v.back()}};
    };
    s["estimate_error"] = {{"tracked_nodes", stats(run.estimate_error)}, {"any_node", stats(run.estimate_node_error)}};
  }
  s["status"] = run.ok ? "ok" : "plant_failed";
  if (!run.ok) s["failure"] = run.failure;
  s["task"] = metrics_json(run.task);
  json ticks = json::array();
  for (const TickRecord& t : run.ticks) {
    json j = {{"step", t.step},          {"time", t.time},       {"compute_seconds", t.compute_seconds},
              {"cpu_seconds", t.cpu_seconds}, {"latency", t.latency}, {"applied_at", t.applied_at}};
    if (c.kind == ControllerKind::mpc)
      j["iterations"] = t.iterations, j["status"] = t.status, j["objective"] = t.objective,
      j["predicted"] = metrics_json(t.predicted);
    ticks.push_back(j);
  }
  s["ticks"] = ticks;
  s["real_time_factor"] = {{"max", run.max_real_time_factor()}, {"mean", run.mean_real_time_factor()}};
  s["seconds"] = run.seconds;
  s["cpu_seconds"] = run.cpu_seconds;
  add_files(s, files);
  return s.dump(2) + "\n";
}

std::string execution_summary_json(const Scene& scene, const PlanExecution& e, const ResultFiles* files) {
  json s = {{"command", "execute"}, {"scene", scene.spec.name}, {"plant", plant_json(e.plant)}};
  s["status"] = e.run.ok ? (e.model.ok ? "ok" : "model_failed") : "plant_failed";
  if (!e.run.ok) s["failure"] = e.run.failure;
  if (!e.model.ok) s["model_failure"] = e.model.failure;
  s["task"] = metrics_json(e.run.task);
  s["measured"] = observations_json(e.observations, &e.run.measured, nullptr);
  s["model"] = {{"task", metrics_json(e.model.task)}, {"observed", observations_json(e.observations, &e.model.observed, nullptr)}};
  s["lead"] = e.lead;
  s["plant_seconds"] = e.run.seconds;
  s["cpu_seconds"] = e.cpu_seconds;
  add_files(s, files);
  return s.dump(2) + "\n";
}

std::string correction_summary_json(const Scene& scene, const PlanCorrection& c, const ResultFiles* files) {
  json s = {{"command", "correct"}, {"scene", scene.spec.name}, {"plant", plant_json(c.plant)}};
  json trials = json::array();
  for (const CorrectionTrial& t : c.trials) {
    json j = {{"trial", t.trial}, {"accepted", t.accepted}, {"lambda", t.lambda}, {"step_norm", t.step_norm},
              {"radius", t.radius}, {"ok", t.run.ok}};
    if (!t.run.ok) j["failure"] = t.run.failure;
    j["measured_objective"] = t.measured_objective;
    j["max_position_miss"] = t.max_position_miss;
    j["measured"] = observations_json(c.observations, &t.run.measured, nullptr);
    j["true"] = observations_json(c.observations, nullptr, &t.true_miss);
    j["predicted"] = observations_json(c.observations, nullptr, &t.predicted_miss);
    if (t.trial > 0) j["expected"] = observations_json(c.observations, nullptr, &t.expected_miss);
    j["task"] = metrics_json(t.run.task);
    trials.push_back(j);
  }
  s["trials"] = trials;
  s["best_trial"] = c.best_trial;
  s["lead"] = c.lead;
  s["status"] = "ok";
  s["cpu_seconds"] = c.cpu_seconds;
  add_files(s, files);
  return s.dump(2) + "\n";
}

}  // namespace fling
