// SPDX-License-Identifier: MIT
#include "fling/scene/task_observations.hpp"

#include <cmath>
#include <map>

#include "fling/core/error.hpp"

namespace fling {
namespace {

Vec3 noisy(const VecX& x, int node, const MarkerNoise& noise) {
  Vec3 p = x.segment<3>(3 * node);
  if (noise.rng && noise.sigma > 0) {
    std::normal_distribution<double> n(0.0, noise.sigma);
    for (int c = 0; c < 3; ++c) p[c] += n(*noise.rng);
  }
  return p;
}

Vec3 mean_position(const VecX& x, const std::vector<int>& nodes, const MarkerNoise& noise) {
  Vec3 m = Vec3::Zero();
  for (int i : nodes) m += noisy(x, i, noise);
  return m / static_cast<double>(nodes.size());
}

}  // namespace

std::vector<TaskObservation> task_observations(const Scene& scene) {
  std::vector<TaskObservation> out;
  if (!scene.spec.objective) return out;
  const ObjectiveSpec& o = *scene.spec.objective;
  const auto step_of = [&](const StepSpec& when) {
    return resolve_step(when, scene.spec.time_step, scene.spec.steps, scene.spec.file);
  };
  for (const TargetSpec& t : o.targets)
    out.push_back({t.name, "target", step_of(t.when), t.weight, scene_nodes(scene, t.nodes, t.where), t.position});
  for (const VelocitySpec& v : o.velocities)
    if (v.target) out.push_back({v.name, "velocity", step_of(v.when), v.weight, scene_nodes(scene, v.nodes, v.where), *v.target});
  for (const PlacementSpec& p : o.placements) {
    TaskObservation ob{p.name, "placement", step_of(p.when), p.weight, scene_nodes(scene, p.nodes, p.where), VecX()};
    FLING_CHECK(ob.nodes.size() == p.positions.size(), scene.spec.file, p.where + "/positions",
                std::to_string(p.positions.size()), "expected one position per node (", ob.nodes.size(), ")");
    ob.reference.resize(3 * static_cast<Eigen::Index>(p.positions.size()));
    for (size_t j = 0; j < p.positions.size(); ++j) ob.reference.segment<3>(3 * static_cast<Eigen::Index>(j)) = p.positions[j];
    out.push_back(ob);
  }
  return out;
}

VecX observe(const TaskObservation& o, const std::vector<VecX>& states, int stride, double time_step,
             const MarkerNoise& noise) {
  const size_t k = static_cast<size_t>(o.step) * stride;
  FLING_CHECK(k < states.size(), "", o.name, std::to_string(o.step), "the motion ends before the observation's step");
  if (o.kind == "target") return mean_position(states[k], o.nodes, noise);
  if (o.kind == "velocity") {
    const size_t before = k - static_cast<size_t>(stride);
    return (mean_position(states[k], o.nodes, noise) - mean_position(states[before], o.nodes, noise)) / time_step;
  }
  VecX x(3 * static_cast<Eigen::Index>(o.nodes.size()));
  for (size_t j = 0; j < o.nodes.size(); ++j) x.segment<3>(3 * static_cast<Eigen::Index>(j)) = noisy(states[k], o.nodes[j], noise);
  return x;
}

VecX task_residuals(const std::vector<TaskObservation>& observations, const std::vector<VecX>& states, int stride,
                    double time_step, const MarkerNoise& noise) {
  Eigen::Index size = 0;
  for (const TaskObservation& o : observations) size += o.reference.size();
  VecX r(size);
  Eigen::Index at = 0;
  for (const TaskObservation& o : observations) {
    r.segment(at, o.reference.size()) = std::sqrt(o.weight) * (observe(o, states, stride, time_step, noise) - o.reference);
    at += o.reference.size();
  }
  return r;
}

VecX measured_residuals(const std::vector<TaskObservation>& observations, const std::vector<VecX>& measured) {
  Eigen::Index size = 0;
  for (const TaskObservation& o : observations) size += o.reference.size();
  VecX r(size);
  Eigen::Index at = 0;
  for (size_t i = 0; i < observations.size(); ++i) {
    const TaskObservation& o = observations[i];
    r.segment(at, o.reference.size()) = std::sqrt(o.weight) * (measured[i] - o.reference);
    at += o.reference.size();
  }
  return r;
}

double observation_miss(const TaskObservation& o, const VecX& observed) {
  if (o.kind != "placement") return (observed - o.reference).norm();
  double sum = 0;
  for (Eigen::Index j = 0; j < o.reference.size() / 3; ++j) sum += (observed - o.reference).segment<3>(3 * j).norm();
  return sum / static_cast<double>(o.reference.size() / 3);
}

MatX task_residual_jacobian(const std::vector<TaskObservation>& observations, const Problem& problem,
                            Trajectory& traj, const TrajectoryLinearization& lin) {
  const int nx = problem.num_dofs();
  const double h = problem.time_step();
  // Each residual row is Σ c · x_k[coordinate]: collect the (global state row, coefficient) pairs first.
  std::vector<std::vector<std::pair<int, double>>> combos;
  std::map<int, int> row_index;  // global state row → column of the sensitivity_rows result
  const auto add = [&](std::vector<std::pair<int, double>>& combo, int step, int node, int c, double coefficient) {
    if (step < 1) return;  // x_0 and earlier do not depend on U
    const int row = (step - 1) * nx + 3 * node + c;
    row_index.emplace(row, 0);
    combo.emplace_back(row, coefficient);
  };
  for (const TaskObservation& o : observations) {
    const double s = std::sqrt(o.weight), m = static_cast<double>(o.nodes.size());
    if (o.kind == "placement") {
      for (int node : o.nodes)
        for (int c = 0; c < 3; ++c) add(combos.emplace_back(), o.step, node, c, s);
      continue;
    }
    for (int c = 0; c < 3; ++c) {
      std::vector<std::pair<int, double>>& combo = combos.emplace_back();
      for (int node : o.nodes) {
        if (o.kind == "target") add(combo, o.step, node, c, s / m);
        else add(combo, o.step, node, c, s / (m * h)), add(combo, o.step - 1, node, c, -s / (m * h));
      }
    }
  }
  std::vector<int> rows;
  for (auto& [row, index] : row_index) index = static_cast<int>(rows.size()), rows.push_back(row);
  const MatX S = sensitivity_rows(problem, traj, lin, rows);
  MatX J = MatX::Zero(static_cast<Eigen::Index>(combos.size()), S.cols());
  for (size_t r = 0; r < combos.size(); ++r)
    for (const auto& [row, coefficient] : combos[r]) J.row(static_cast<Eigen::Index>(r)) += coefficient * S.row(row_index.at(row));
  return J;
}

}  // namespace fling
