// SPDX-License-Identifier: MIT
#include "fling/robot/joint_tracking.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fling {
namespace {

/// The command of joint j at time t: linear between samples, `initial` before t = 0 and towards the first.
double command(const std::vector<double>& times, const MatX& positions, const VecX& initial, Eigen::Index j, double t) {
  if (t <= 0) return initial[j];
  if (t <= times.front()) {
    if (times.front() <= 0) return positions(0, j);
    const double r = t / times.front();
    return (1 - r) * initial[j] + r * positions(0, j);
  }
  if (t >= times.back()) return positions(static_cast<Eigen::Index>(times.size()) - 1, j);
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const Eigen::Index b = it - times.begin(), a = b - 1;
  const double r = (t - times[a]) / (times[b] - times[a]);
  return (1 - r) * positions(a, j) + r * positions(b, j);
}

}  // namespace

MatX track_joint_trajectory(const std::vector<double>& times, const MatX& positions, const VecX& initial,
                            const JointTracking& tracking, const std::vector<double>& at_times, double max_substep) {
  const Eigen::Index nj = initial.size();
  assert(!times.empty() && positions.rows() == static_cast<Eigen::Index>(times.size()) && positions.cols() == nj);
  assert(tracking.delay.size() == nj && tracking.lag.size() == nj && max_substep > 0);
  MatX out(static_cast<Eigen::Index>(at_times.size()), nj);
  for (Eigen::Index j = 0; j < nj; ++j) {
    const double d = tracking.delay[j], T = tracking.lag[j];
    const auto delayed = [&](double t) { return command(times, positions, initial, j, t - d); };
    double t = 0, q = initial[j];
    for (size_t s = 0; s < at_times.size(); ++s) {
      const double target = at_times[s];
      if (T <= 0) {
        out(static_cast<Eigen::Index>(s), j) = delayed(target);
        continue;
      }
      // T q̇ = r − q with r linear over each substep [t, t + dt] from a to b, integrated exactly:
      // q(t + dt) = α q + (1 − α) a + (b − a)(1 − (T/dt)(1 − α)), α = exp(−dt/T).
      while (t < target - 1e-15) {
        const int pieces = std::max(1, static_cast<int>(std::ceil((target - t) / max_substep)));
        const double dt = (target - t) / pieces;
        const double a = delayed(t), b = delayed(t + dt), alpha = std::exp(-dt / T);
        q = alpha * q + (1 - alpha) * a + (b - a) * (1 - T / dt * (1 - alpha));
        t += dt;
      }
      t = target;
      out(static_cast<Eigen::Index>(s), j) = q;
    }
  }
  return out;
}

}  // namespace fling
