// SPDX-License-Identifier: MIT
#include "fling/io/joint_trajectory_json.hpp"

#include "fling/io/output_file.hpp"

#include <cassert>
#include <cmath>
#include <fstream>

#include "fling/core/error.hpp"

namespace fling {
namespace {

nlohmann::json duration(double seconds) {
  auto sec = static_cast<long long>(std::floor(seconds));
  auto nanosec = static_cast<long long>(std::llround((seconds - static_cast<double>(sec)) * 1e9));
  if (nanosec >= 1000000000LL) ++sec, nanosec -= 1000000000LL;
  return {{"sec", sec}, {"nanosec", nanosec}};
}


}  // namespace

nlohmann::json ros_joint_trajectory(const JointTrajectory& t, const std::string& frame_id) {
  const int n = t.num_samples();
  const std::string where = t.source_file.empty() ? "joint trajectory" : t.source_file;
  FLING_CHECK(n >= 2, where, "times", std::to_string(n) + " samples", "needs at least two samples");
  const double h = (t.times.back() - t.times.front()) / (n - 1);
  for (int i = 1; i < n; ++i)
    FLING_CHECK(std::abs(t.times[i] - t.times[i - 1] - h) <= 1e-9 * std::max(1.0, h), where, "times",
                std::to_string(t.times[i]), "samples must be uniformly spaced");
  const MatX& q = t.positions;
  MatX v = MatX::Zero(n, q.cols()), a = MatX::Zero(n, q.cols());
  for (int i = 1; i + 1 < n; ++i) {
    v.row(i) = (q.row(i + 1) - q.row(i - 1)) / (2 * h);
    a.row(i) = (q.row(i + 1) - 2 * q.row(i) + q.row(i - 1)) / (h * h);
  }
  v.row(n - 1) = (q.row(n - 1) - q.row(n - 2)) / h;
  a.row(n - 1) = a.row(n - 2);
  return ros_joint_trajectory(t, v, a, frame_id);
}

nlohmann::json ros_joint_trajectory(const JointTrajectory& t, const MatX& v, const MatX& a, const std::string& frame_id) {
  const MatX& q = t.positions;
  const int n = t.num_samples();
  assert(q.rows() == n && v.rows() == n && a.rows() == n && v.cols() == q.cols() && a.cols() == q.cols());
  nlohmann::json points = nlohmann::json::array();
  auto values = [](const MatX& m, int i) {
    std::vector<double> out(static_cast<size_t>(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j) out[static_cast<size_t>(j)] = m(i, j);
    return out;
  };
  for (int i = 0; i < n; ++i)
    points.push_back({{"positions", values(q, i)}, {"velocities", values(v, i)}, {"accelerations", values(a, i)},
                      {"time_from_start", duration(t.times[i] - t.times.front())}});
  return {{"header", {{"stamp", duration(0)}, {"frame_id", frame_id}}},
          {"joint_names", t.joint_names},
          {"points", points}};
}

void write_ros_joint_trajectory_json(const std::string& path, const JointTrajectory& t, const std::string& frame_id) {
  write_text_file(path, ros_joint_trajectory(t, frame_id).dump(1) + "\n");
}

void write_ros_joint_trajectory_json(const std::string& path, const JointTrajectory& t, const MatX& velocities,
                                     const MatX& accelerations, const std::string& frame_id) {
  write_text_file(path, ros_joint_trajectory(t, velocities, accelerations, frame_id).dump(1) + "\n");
}

}  // namespace fling
