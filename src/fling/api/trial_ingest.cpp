// SPDX-License-Identifier: MIT
#include "fling/api/trial_ingest.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "fling/api/json_fields.hpp"
#include "fling/api/marker_observer.hpp"
#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/motion_file.hpp"
#include "fling/io/output_file.hpp"
#include "fling/io/time_series_csv.hpp"

namespace fling {
namespace {

/// The mocap columns (x, y, z) of the named markers, in their order; InputError naming the file for one it lacks.
MatX marker_columns(const MotionData& mocap, const std::vector<std::string>& names) {
  MatX out(mocap.times.size(), 3 * static_cast<Eigen::Index>(names.size()));
  for (size_t k = 0; k < names.size(); ++k) {
    Eigen::Index at = -1;
    for (int j = 0; j < mocap.num_markers(); ++j)
      if (mocap.marker_names[static_cast<size_t>(j)] == names[k]) at = j;
    FLING_CHECK(at >= 0, mocap.file, "markers", names[k], "the recording has no such marker");
    out.middleCols(3 * static_cast<Eigen::Index>(k), 3) = mocap.values.middleCols(3 * at, 3);
  }
  return out;
}

}  // namespace

void IngestSettings::validate() const {
  FLING_CHECK(max_clock_offset > 0 && std::isfinite(max_clock_offset), "", "max_clock_offset", std::to_string(max_clock_offset), "must be > 0 s");
  FLING_CHECK(max_delay > 0 && std::isfinite(max_delay), "", "max_delay", std::to_string(max_delay), "must be > 0 s");
  FLING_CHECK(max_gap > 0 && std::isfinite(max_gap), "", "max_gap", std::to_string(max_gap), "must be > 0 s");
  FLING_CHECK(marker_noise > 0 && std::isfinite(marker_noise), "", "marker_noise", std::to_string(marker_noise), "must be > 0 m");
  FLING_CHECK(prior_energy > 0 && std::isfinite(prior_energy), "", "prior_energy", std::to_string(prior_energy), "must be > 0 J");
}

TrialRecordingFiles read_trial_recording(const std::string& dir, const Scene& scene) {
  TrialRecordingFiles r;
  const std::string c3d = path_in(dir, "markers.c3d"), csv = path_in(dir, "markers.csv");
  FLING_CHECK(is_regular_input_file(c3d) || is_regular_input_file(csv), dir, "markers", "",
              "the trial folder has no motion capture (markers.c3d or markers.csv)");
  r.mocap = read_motion_file(is_regular_input_file(c3d) ? c3d : csv);
  r.encoders = read_encoder_log(path_in(dir, "encoders.csv"));
  r.command = commanded_from_csv(scene, path_in(dir, "command.csv"));
  return r;
}

IngestReport ingest_trial(const Scene& scene, const TrialRecordingFiles& rec, const std::vector<Marker>& object_markers,
                          const std::vector<RobotMarker>& robot_markers, const IngestSettings& settings,
                          const std::string& source) {
  settings.validate();
  FLING_CHECK(scene.has_robot(), scene.spec.file, "/robot", "", "ingesting a throw needs the robot's scene");
  FLING_CHECK(!object_markers.empty() && !robot_markers.empty(), source, "markers", "",
              "give the object's markers and the robot's (the robot's register the frame and the clock)");
  IngestReport report;
  const std::vector<std::string> joints = controlled_names(*scene.robot);
  const MatX encoders = encoder_positions(rec.encoders, joints);
  report.tracking = fit_tracking(rec.command.times, rec.command.positions, scene.initial_controls, rec.encoders.times, encoders,
                                 settings.max_delay, rec.encoders.file);

  // The clocks and the frame, from the robot's markers against the encoders' forward kinematics.
  std::vector<RobotPoint> points;
  std::vector<std::string> robot_names, object_names;
  for (const RobotMarker& m : robot_markers) points.push_back(m.point), robot_names.push_back(m.name);
  for (const Marker& m : object_markers) object_names.push_back(m.name);
  const RobotPoints robot_points(scene.robot, points);
  RobotPointsData data(robot_points);
  const Eigen::Index n_robot = static_cast<Eigen::Index>(points.size());
  const SampleInterpolator joints_of(rec.encoders.times, encoders, settings.max_gap);
  const auto reference = [&](double t) {
    const VecX q = joints_of.at(t);
    Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Constant(3, n_robot, std::numeric_limits<double>::quiet_NaN());
    if (!q.allFinite()) return p;
    robot_points_forward(robot_points, q, data);
    p = Eigen::Map<const Eigen::Matrix3Xd>(data.a.data(), 3, n_robot);
    return p;
  };
  report.sync = synchronize_clocks(rec.mocap.times, marker_columns(rec.mocap, robot_names), reference,
                                   settings.max_clock_offset, rec.mocap.file);

  // The object's markers in the robot's frame and clock, at the model's steps.
  const RigidTransform& T = report.sync.registration.mocap_to_robot;
  const MatX object = marker_columns(rec.mocap, object_names);
  MatX registered(object.rows(), object.cols());
  for (Eigen::Index i = 0; i < object.rows(); ++i)
    for (Eigen::Index k = 0; k < object.cols() / 3; ++k)
      registered.row(i).segment<3>(3 * k) = T.apply(object.row(i).segment<3>(3 * k).transpose()).transpose();
  const VecX robot_times = rec.mocap.times.array() + report.sync.offset;
  const double h = scene.spec.time_step;
  const int n = scene.spec.steps;
  std::vector<double> step_times;
  for (int k = 1; k <= n; ++k) step_times.push_back(k * h);
  // A record ending at the throw's end may end a few σ of the offset before it: 1 ms is taken as its end.
  const MatX markers_at = interpolate_samples(robot_times, registered, step_times, settings.max_gap, 1e-3);
  const MatX joints_at = interpolate_samples(rec.encoders.times, encoders, step_times, settings.max_gap, 1e-3);
  for (int k = 0; k < n; ++k)
    FLING_CHECK(joints_at.row(k).allFinite(), rec.encoders.file, "time", std::to_string(step_times[static_cast<size_t>(k)]),
                "the encoder log does not cover the throw here (a gap longer than ", settings.max_gap, " s, or the log ends)");

  // The object's state, step by step: the model driven by the encoders, corrected to the markers seen.
  MarkerObserver observer(scene, object_markers, settings.marker_noise, settings.prior_energy);
  double squared = 0;
  for (int k = 0; k < n; ++k) {
    const VecX y = markers_at.row(k).transpose();
    FLING_CHECK(observer.update(joints_at.row(k).transpose(), y), source, "step", std::to_string(k + 1),
                "the model does not follow the recorded joints here (its step fails)");
    const VecX fit = marker_positions(object_markers, observer.estimates().back());
    for (Eigen::Index r = 0; r < y.size(); ++r)
      if (std::isfinite(y[r])) squared += (fit[r] - y[r]) * (fit[r] - y[r]), ++report.marker_samples;
  }
  report.marker_rms = report.marker_samples > 0 ? std::sqrt(3 * squared / report.marker_samples) : 0;
  // For identification: the registered markers over the throw, the encoders from rest.
  report.motion.file = rec.mocap.file;
  report.motion.marker_names = object_names;
  std::vector<Eigen::Index> during;
  for (Eigen::Index i = 0; i < robot_times.size(); ++i)
    if (robot_times[i] >= 0 && robot_times[i] <= n * h) during.push_back(i);
  report.motion.times = robot_times(during);
  report.motion.values = registered(during, Eigen::all);
  std::vector<double> encoder_times{0.0};
  for (Eigen::Index i = 0; i < rec.encoders.times.size(); ++i)
    if (rec.encoders.times[i] > 1e-9) encoder_times.push_back(rec.encoders.times[i]);
  const MatX logged = joints_of.at(encoder_times);
  report.executed.positions.resize(logged.rows(), logged.cols());
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < logged.rows(); ++i) {
    if (i > 0 && !logged.row(i).allFinite()) continue;
    report.executed.times.push_back(encoder_times[static_cast<size_t>(i)]);
    report.executed.positions.row(kept++) = i == 0 ? Eigen::RowVectorXd(scene.initial_controls.transpose()) : Eigen::RowVectorXd(logged.row(i));
  }
  report.executed.positions.conservativeResize(kept, Eigen::NoChange);

  const std::vector<TaskObservation> observations = task_observations(scene);
  report.measurement.ok = true;
  for (const TaskObservation& o : observations) {
    int seen = 0;
    if (o.step >= 1)
      for (size_t k = 0; k < object_markers.size(); ++k)
        seen += markers_at.row(o.step - 1).segment<3>(3 * static_cast<Eigen::Index>(k)).allFinite() ? 1 : 0;
    FLING_CHECK(seen > 0, source, o.name, "t = " + std::to_string(o.step * h) + " s",
                "no marker of the object was seen at this observation's time: nothing measures it");
    report.markers_seen.push_back(seen);
    report.measurement.values.push_back(observe(o, observer.estimates(), 1, h));
  }
  return report;
}

std::string write_ingest_files(const std::string& dir, const Scene& scene, const std::vector<TaskObservation>& observations,
                               const IngestReport& r) {
  using nlohmann::json;
  const RegistrationEstimate& g = r.sync.registration;
  json seen = json::object();
  for (size_t i = 0; i < observations.size(); ++i) seen[observations[i].name] = r.markers_seen[i];
  const json j = {
      {"command", "ingest"},
      {"scene", scene.spec.name},
      {"clock", {{"offset", r.sync.offset}, {"offset_sigma", r.sync.offset_sigma}, {"samples", r.sync.num_samples},
                 {"meaning", "robot time = mocap time + offset, s"}}},
      {"registration", {{"rotation", matrix_json(g.mocap_to_robot.rotation)}, {"translation", vector_json(g.mocap_to_robot.translation)},
                        {"rotation_sigma", vector_json(g.rotation_sigma)}, {"translation_sigma", vector_json(g.translation_sigma)},
                        {"rms_residual", g.rms_residual}, {"pairs", g.num_pairs},
                        {"meaning", "p_robot = rotation · p_mocap + translation, m; σ: 1σ, rad and m"}}},
      {"tracking", {{"delay", r.tracking.delay}, {"delay_sigma", r.tracking.delay_sigma}, {"lag", r.tracking.lag},
                    {"lag_sigma", r.tracking.lag_sigma}, {"rms_residual", r.tracking.rms_residual},
                    {"samples", r.tracking.num_samples}, {"solver_status", r.tracking.solver_status},
                    {"meaning", "T q' = q_cmd(t - delay) - q; s"}}},
      {"object", {{"marker_rms", r.marker_rms}, {"marker_samples", r.marker_samples}, {"markers_seen", seen}}},
      {"status", "ok"}};
  const std::string text = j.dump(2) + "\n";
  write_text_file(path_in(dir, "motion.csv"), format_motion_csv(r.motion));
  write_joint_trajectory_csv(path_in(dir, "executed.csv"), to_joint_trajectory(scene, r.executed));
  write_text_file(path_in(dir, "ingest.json"), text);
  write_measurement_json(path_in(dir, "measured.json"), scene, observations, r.measurement);
  return text;
}

}  // namespace fling
