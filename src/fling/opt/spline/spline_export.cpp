// SPDX-License-Identifier: MIT
#include "fling/opt/spline/spline_export.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fling {

double default_export_rate(const ControlSpline& spline) { return 10.0 / spline.knot_spacing(); }

SampledJointTrajectory sample_joint_trajectory(const ControlSpline& spline, const MatX& K, double rate) {
  assert(rate > 0);
  const double T = spline.horizon();
  std::vector<double> times;
  for (long long k = 0;; ++k) {
    const double t = static_cast<double>(k) / rate;
    if (t > T * (1 + 1e-12)) break;
    times.push_back(std::min(t, T));
  }
  if (T - times.back() > 1e-9 * std::max(1.0, T)) times.push_back(T);
  SampledJointTrajectory s;
  s.times = times;
  const int n = static_cast<int>(times.size()), nc = spline.num_controls();
  s.positions.resize(n, nc);
  s.velocities.resize(n, nc);
  s.accelerations.resize(n, nc);
  for (int q = 0; q < n; ++q) {
    s.positions.row(q) = spline.evaluate(K, times[q], 0).transpose();
    s.velocities.row(q) = spline.evaluate(K, times[q], 1).transpose();
    s.accelerations.row(q) = spline.evaluate(K, times[q], 2).transpose();
  }
  return s;
}

std::vector<SplineJointReport> spline_joint_report(const SampledJointTrajectory& samples, const ControlLimits& limits,
                                                 const std::vector<std::string>& names) {
  const Eigen::Index nc = samples.positions.cols();
  assert(limits.lower.size() == nc && static_cast<Eigen::Index>(names.size()) == nc);
  std::vector<SplineJointReport> out;
  for (Eigen::Index c = 0; c < nc; ++c) {
    SplineJointReport r;
    r.joint = names[static_cast<size_t>(c)];
    r.lower = limits.lower[c];
    r.upper = limits.upper[c];
    r.velocity_limit = limits.velocity[c];
    r.min_position = samples.positions.col(c).minCoeff();
    r.max_position = samples.positions.col(c).maxCoeff();
    r.position_margin = std::min(r.min_position - r.lower, r.upper - r.max_position);  // inf − finite for continuous
    Eigen::Index qv = 0, qa = 0;
    r.peak_velocity = samples.velocities.col(c).cwiseAbs().maxCoeff(&qv);
    r.peak_acceleration = samples.accelerations.col(c).cwiseAbs().maxCoeff(&qa);
    r.peak_velocity_time = samples.times[static_cast<size_t>(qv)];
    r.peak_acceleration_time = samples.times[static_cast<size_t>(qa)];
    r.within_position_limits = r.position_margin >= 0;
    r.within_velocity_limit = r.peak_velocity <= r.velocity_limit;
    out.push_back(r);
  }
  return out;
}

}  // namespace fling
