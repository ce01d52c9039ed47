// SPDX-License-Identifier: MIT
#include "fling/scene/accuracy_solve.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>

#include "fling/core/error.hpp"
#include "fling/core/stopwatch.hpp"
#include "fling/opt/spline/spline_samples.hpp"
#include "fling/scene/refined_scene.hpp"

namespace fling {

void AccuracyOptions::validate(const std::string& file, const std::string& field) const {
  std::ostringstream v;
  v.precision(12);
  v << tolerance;
  FLING_CHECK(tolerance > 0, file, field, v.str(), "the accuracy tolerance must be > 0 (m; m/s for velocities)");
  FLING_CHECK(velocity_factor > 0, file, field, std::to_string(velocity_factor), "the velocity factor must be > 0");
  FLING_CHECK(max_levels >= 1, file, field, std::to_string(max_levels), "at least one level");
}

MetricChange metric_change(const std::vector<TaskMetric>& a, const std::vector<TaskMetric>& b) {
  MetricChange c;
  const auto position = [&](double d, const std::string& name) {
    if (d > c.position) c.position = d, c.position_metric = name;
  };
  const auto velocity = [&](double d, const std::string& name) {
    if (d > c.velocity) c.velocity = d, c.velocity_metric = name;
  };
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i].kind == "target") position(std::abs(a[i].distance - b[i].distance), a[i].name);
    if (a[i].kind == "placement") {
      position(std::abs(a[i].distance - b[i].distance), a[i].name);
      position(std::abs(a[i].max_distance - b[i].max_distance), a[i].name + " (max)");
    }
    if (a[i].kind == "velocity") {
      velocity(std::abs(a[i].speed - b[i].speed), a[i].name);
      velocity(std::abs(a[i].speed_along - b[i].speed_along), a[i].name + " (along)");
    }
  }
  return c;
}


std::vector<TaskMetric> extrapolated_metrics(const Scene& coarse, const std::vector<VecX>& xc, const Scene& fine,
                                             const std::vector<VecX>& xf) {
  std::vector<TaskMetric> out;
  if (!coarse.spec.objective) return out;
  const ObjectiveSpec& o = *coarse.spec.objective;
  const double hc = coarse.spec.time_step, hf = fine.spec.time_step;
  const int order = coarse.spec.scheme.history_size() - 1;  // BDF1: 1, BDF2: 2
  const double r = 1.0 / (std::pow(hc / hf, order) - 1.0);
  const auto kc = [&](const StepSpec& w) { return resolve_step(w, hc, coarse.spec.steps, coarse.spec.file); };
  // The fine rollout's step at the same time t_k = k·h_c. (Resolving the coarse objective's StepSpec at h_f
  // gave the wrong time for a "step": N target — refined_spec scales those in the fine objective only — and
  // pendulum_hit_2's first hit extrapolated to 228 mm.)
  const auto kf = [&](int k) { return static_cast<int>(std::lround(k * hc / hf)); };
  const auto position = [&](const Vec3& pc, const Vec3& pf) -> Vec3 { return pf + r * (pf - pc); };
  for (const TargetSpec& t : o.targets) {
    const std::vector<int> nodes = scene_nodes(coarse, t.nodes, t.where);
    const int k = kc(t.when);
    TaskMetric m{t.name, "target", k, k * hc};
    m.distance = (position(mean_position(xc[k], nodes), mean_position(xf[kf(k)], nodes)) - t.position).norm();
    out.push_back(m);
  }
  for (const VelocitySpec& v : o.velocities) {
    const std::vector<int> nodes = scene_nodes(coarse, v.nodes, v.where);
    const int k = kc(v.when), j = kf(k);
    // The scheme's own velocity, of the scheme's order (as the positions): the same extrapolation.
    const Vec3 vc = mean_velocity(xc, nodes, k, coarse.spec.scheme.b, hc);
    const Vec3 vf = mean_velocity(xf, nodes, j, fine.spec.scheme.b, hf);
    const Vec3 vinf = vf + r * (vf - vc);
    TaskMetric m{v.name, "velocity", k, k * hc};
    m.speed = vinf.norm();
    if (v.maximize_along) m.speed_along = v.maximize_along->normalized().dot(vinf);
    out.push_back(m);
  }
  for (const PlacementSpec& p : o.placements) {
    const std::vector<int> nodes = scene_nodes(coarse, p.nodes, p.where);
    const int k = kc(p.when), j = kf(k);
    TaskMetric m{p.name, "placement", k, k * hc};
    for (size_t i = 0; i < nodes.size() && i < p.positions.size(); ++i) {
      const Vec3 pc = xc[k].segment<3>(3 * nodes[i]), pf = xf[j].segment<3>(3 * nodes[i]);
      const double d = (position(pc, pf) - p.positions[i]).norm();
      m.distance += d / static_cast<double>(nodes.size());
      m.max_distance = std::max(m.max_distance, d);
    }
    out.push_back(m);
  }
  return out;
}

AccuracyResult solve_to_accuracy(const Scene& scene0, const MatX& initial, const AccuracyOptions& options,
                                 const LevelSolver& solve, const std::function<void(const AccuracyLevel&)>& on_level,
                                 const NextLevelCallback& on_next_level,
                                 const std::vector<AccuracyLevel>* resume_levels) {
  options.validate(scene0.spec.file, "/solver/accuracy");
  AccuracyResult out;
  Scene scene = scene0;
  MatX start = initial;
  int first_level = 0;
  if (resume_levels && !resume_levels->empty()) {
    const AccuracyLevel* last = &resume_levels->back();
    FLING_CHECK(!last->agreed && last->half_ok && static_cast<int>(resume_levels->size()) < options.max_levels,
                scene0.spec.file, "/accuracy/levels", std::to_string(resume_levels->size()),
                "a checkpoint continues after a level that neither agreed nor failed, below the most levels (",
                options.max_levels, ")");
    out.levels = *resume_levels;
    first_level = static_cast<int>(resume_levels->size());
    for (int level = 0; level < first_level; ++level) scene = build_scene(refined_spec(scene.spec, 2));
    FLING_CHECK(scene.spec.steps == last->steps * 2, scene0.spec.file, "/accuracy/levels",
                std::to_string(last->steps), "the checkpoint's levels are not this scene's (", scene0.spec.steps,
                " steps at level 0)");
  }
  for (int level = first_level; level < options.max_levels; ++level) {
    const auto wall = Clock::now();
    const std::clock_t cpu = std::clock();
    const Objective objective = scene_objective(scene);
    const Problem problem = build_problem(scene, objective);
    SolveResult r = solve(scene, problem, start, level);
    AccuracyLevel l;
    l.time_step = scene.spec.time_step;
    l.steps = scene.spec.steps;
    l.status = r.status;
    l.iterations = r.iterations();
    l.objective = r.objective;
    if (r.trajectory.ok()) l.at_h = task_metrics(scene, r.trajectory.states, VelocityEstimate::scheme);
    // The same plan at h/2: the spline sampled at the finer steps (exact), or per-step controls interpolated.
    Scene half = build_scene(refined_spec(scene.spec, 2));
    const MatX half_controls =
        problem.spline ? sample(step_samples(*problem.spline, half.spec.time_step, half.spec.steps), *problem.spline, r.knots)
                       : refined_controls(scene, r.controls, 2);
    Trajectory t = rollout(*half.model, half.initial_history, half.step_anchors(&half_controls));
    l.half_ok = t.ok() && r.trajectory.ok();
    if (l.half_ok) {
      l.at_half = task_metrics(half, t.states, VelocityEstimate::scheme);
      l.change = metric_change(l.at_h, l.at_half);
      l.agreed = l.change.within(options);
    }
    l.seconds = seconds_since(wall);
    l.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    out.levels.push_back(l);
    if (on_level) on_level(l);
    const bool stop = l.agreed || !r.trajectory.ok() || level + 1 == options.max_levels;
    start = problem.spline ? r.knots : half_controls;
    out.scene = scene;
    out.solve = std::move(r);
    out.half_states = std::move(t.states);
    out.half_scene = std::move(half);
    out.reached = l.agreed;
    if (stop) break;
    if (on_next_level) on_next_level(out.levels, start);
    scene = out.half_scene;
  }
  const AccuracyLevel& last = out.levels.back();
  if (last.half_ok)
    out.extrapolated = extrapolated_metrics(out.scene, out.solve.trajectory.states, out.half_scene, out.half_states);
  return out;
}

}  // namespace fling
