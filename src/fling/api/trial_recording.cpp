// SPDX-License-Identifier: MIT
#include "fling/api/trial_recording.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>

#include "fling/api/json_fields.hpp"
#include "fling/core/error.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/output_file.hpp"
#include "fling/robot/joint_tracking.hpp"

namespace fling {
namespace {

/// Sample times from −before at `rate`, and `end` itself (s): the plant's motion ends there, where a lab's
/// recording would run on; the last sample keeps the throw's end covered.
std::vector<double> sample_times(double before, double rate, double end) {
  std::vector<double> t;
  for (long i = 0;; ++i) {
    const double s = -before + static_cast<double>(i) / rate;
    if (s >= end - 1e-9) break;
    t.push_back(s);
  }
  t.push_back(end);
  return t;
}

/// The joints as tracked at `times` (before t = 0 at rest in the initial configuration).
MatX tracked_joints(const Scene& scene, const CommandedTrajectory& sent, const JointTracking& tracking,
                    const std::vector<double>& times) {
  std::vector<double> after;
  for (double t : times)
    if (t >= 0) after.push_back(t);
  const MatX moving = track_joint_trajectory(sent.times, sent.positions, scene.initial_controls, tracking, after, 1e-3);
  MatX q(static_cast<Eigen::Index>(times.size()), scene.initial_controls.size());
  const Eigen::Index first = static_cast<Eigen::Index>(times.size() - after.size());
  for (Eigen::Index i = 0; i < first; ++i) q.row(i) = scene.initial_controls.transpose();
  q.bottomRows(static_cast<Eigen::Index>(after.size())) = moving;
  return q;
}

/// Gaps in one column: NaN over random stretches (exponential lengths of mean `gap` s) until `fraction` is lost.
void drop_gaps(MatX& values, Eigen::Index first_col, int cols, const std::vector<double>& times, double fraction, double gap,
               std::mt19937_64& rng) {
  if (fraction <= 0 || times.size() < 2) return;
  const double span = times.back() - times.front();
  std::uniform_real_distribution<double> start(times.front(), times.back());
  std::exponential_distribution<double> length(1 / gap);
  double lost = 0;
  while (lost < fraction * span) {
    const double a = start(rng), b = a + length(rng);
    // The last sample (the throw's end) is kept: a lab records on past it, this recorder's plant stops there.
    for (size_t r = 0; r + 1 < times.size(); ++r)
      if (times[r] >= a && times[r] < b) values.block(static_cast<Eigen::Index>(r), first_col, 1, cols).setConstant(std::numeric_limits<double>::quiet_NaN());
    lost += b - a;
  }
}

}  // namespace

TrialRecording record_execution(const PlanExecution& e, const Scene& scene, const CommandedTrajectory& sent,
                                const std::vector<Marker>& object_markers, const std::vector<RobotMarker>& robot_markers,
                                int trial) {
  FLING_CHECK(e.plant.spec.recording.has_value(), e.plant.spec.file, "/recording", "",
              "the plant says nothing of how a throw is recorded: add a \"recording\" section (docs/real-robot.md)");
  FLING_CHECK(e.run.ok, e.plant.spec.file, "", "", "the throw failed on the plant: nothing to record (", e.run.failure, ")");
  const RecordingSpec& spec = *e.plant.spec.recording;
  TrialRecording r;
  const Eigen::AngleAxisd rotation(spec.mocap.rotation.norm(),
                                   spec.mocap.rotation.norm() > 0 ? Vec3(spec.mocap.rotation.normalized()) : Vec3::UnitX());
  r.truth.rotation = rotation.toRotationMatrix();
  r.truth.translation = spec.mocap.translation;
  r.truth.clock_offset = spec.mocap.clock_offset;
  r.truth.delay = e.plant.tracking.delay;
  r.truth.lag = e.plant.tracking.lag;
  std::mt19937_64 rng(e.plant.spec.noise.seed + static_cast<std::uint64_t>(trial) + 0x5eedULL);
  const double h = e.plant.scene->spec.time_step;
  const int steps = static_cast<int>(e.run.states.size()) - 1;
  const double end = steps * h;

  // The command, from t = 0 at the initial configuration (how the plant reads it).
  r.command = sent;
  if (r.command.times.empty() || r.command.times.front() > 0) {
    r.command.times.insert(r.command.times.begin(), 0.0);
    MatX p(r.command.positions.rows() + 1, scene.initial_controls.size());
    p.row(0) = scene.initial_controls.transpose();
    p.bottomRows(r.command.positions.rows()) = r.command.positions;
    r.command.positions = p;
  }

  // Motion capture: sampled on its own clock, in its own frame.
  const std::vector<double> robot_times = sample_times(spec.before, spec.mocap.rate, end);
  const int n_object = static_cast<int>(object_markers.size()), n_robot = static_cast<int>(robot_markers.size());
  MatX world(static_cast<Eigen::Index>(robot_times.size()), 3 * (n_object + n_robot));
  {
    VecX after(static_cast<Eigen::Index>(robot_times.size()));
    for (size_t i = 0; i < robot_times.size(); ++i) after[static_cast<Eigen::Index>(i)] = std::max(robot_times[i], 0.0);
    if (n_object > 0) world.leftCols(3 * n_object) = sample_markers(object_markers, e.run.states, h, after);
    if (n_robot > 0) {
      std::vector<RobotPoint> points;
      for (const RobotMarker& m : robot_markers) points.push_back(m.point);
      const RobotPoints robot_points(scene.robot, points);
      RobotPointsData data(robot_points);
      const MatX q = tracked_joints(scene, r.command, e.plant.tracking, robot_times);
      for (Eigen::Index i = 0; i < q.rows(); ++i) {
        robot_points_forward(robot_points, q.row(i).transpose(), data);
        world.block(i, 3 * n_object, 1, 3 * n_robot) = data.a.transpose();
      }
    }
  }
  std::normal_distribution<double> unit(0, 1);
  r.mocap.values.resize(world.rows(), world.cols());
  r.mocap.times.resize(world.rows());
  for (Eigen::Index i = 0; i < world.rows(); ++i) {
    r.mocap.times[i] = robot_times[static_cast<size_t>(i)] - spec.mocap.clock_offset;
    for (int k = 0; k < n_object + n_robot; ++k) {
      Vec3 p = r.truth.rotation.transpose() * (world.row(i).segment<3>(3 * k).transpose() - r.truth.translation);
      for (int d = 0; d < 3; ++d) p[d] += spec.mocap.noise * unit(rng);
      r.mocap.values.row(i).segment<3>(3 * k) = p.transpose();
    }
  }
  for (const Marker& m : object_markers) r.mocap.marker_names.push_back(m.name);
  for (const RobotMarker& m : robot_markers) r.mocap.marker_names.push_back(m.name);
  for (int k = 0; k < n_object + n_robot; ++k) drop_gaps(r.mocap.values, 3 * k, 3, robot_times, spec.mocap.dropout, spec.mocap.gap, rng);

  // The encoders: the joints as tracked, at their own rate, on the robot's clock.
  const std::vector<double> encoder_times = sample_times(spec.before, spec.encoders.rate, end);
  r.encoders.joint_names = controlled_names(*scene.robot);
  r.encoders.times = Eigen::Map<const VecX>(encoder_times.data(), static_cast<Eigen::Index>(encoder_times.size()));
  r.encoders.positions = tracked_joints(scene, r.command, e.plant.tracking, encoder_times);
  std::bernoulli_distribution lost(spec.encoders.dropout);
  for (Eigen::Index i = 0; i < r.encoders.positions.rows(); ++i)
    for (Eigen::Index j = 0; j < r.encoders.positions.cols(); ++j) {
      r.encoders.positions(i, j) += spec.encoders.noise * unit(rng);
      if (spec.encoders.dropout > 0 && lost(rng) && i + 1 < r.encoders.positions.rows())
        r.encoders.positions(i, j) = std::numeric_limits<double>::quiet_NaN();
    }
  return r;
}

void write_trial_recording(const std::string& dir, const Scene& scene, const TrialRecording& r) {
  ensure_directory(dir);
  write_text_file(path_in(dir, "markers.csv"), format_motion_csv(r.mocap));
  write_text_file(path_in(dir, "encoders.csv"), format_encoder_log(r.encoders));
  write_joint_trajectory_csv(path_in(dir, "command.csv"), to_joint_trajectory(scene, r.command));
  const nlohmann::json truth = {{"format", "fling-recording-truth-1"},
                                {"note", "what the recording was made with: for tests, never read by the chain"},
                                {"rotation", matrix_json(r.truth.rotation)},
                                {"translation", vector_json(r.truth.translation)},
                                {"clock_offset", r.truth.clock_offset},
                                {"delay", vector_json(r.truth.delay)},
                                {"lag", vector_json(r.truth.lag)}};
  write_text_file(path_in(dir, "truth.json"), truth.dump(1) + "\n");
}

}  // namespace fling
