// SPDX-License-Identifier: MIT
// `fling ingest`: the command-line shell over fling::ingest_trial (src/fling/api/trial_ingest.hpp).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/api/trial_ingest.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct IngestArgs {
  std::string scene, trial, markers, robot_markers;
  IngestSettings settings;
  bool quiet = false;
};

void run_ingest(const IngestArgs& args) {
  const Scene scene = load_scene(args.scene);
  const std::vector<Marker> object = locate_markers(scene.mesh, read_markers_csv(args.markers), args.markers);
  const std::vector<RobotMarker> robot = read_robot_markers_csv(args.robot_markers, *scene.robot);
  const TrialRecordingFiles recording = read_trial_recording(args.trial, scene);
  const IngestReport r = ingest_trial(scene, recording, object, robot, args.settings, args.trial);
  const std::vector<TaskObservation> observations = task_observations(scene);
  write_ingest_files(args.trial, scene, observations, r);
  if (args.quiet) return;
  const RegistrationEstimate& g = r.sync.registration;
  std::printf("%s: %s/measured.json and ingest.json\n", scene.spec.name.c_str(), args.trial.c_str());
  std::printf("  clocks: robot = mocap %+.4f s (σ %.2g ms) over %d samples\n", r.sync.offset, 1e3 * r.sync.offset_sigma,
              r.sync.num_samples);
  std::printf("  frame: mocap → robot translation (%.4f, %.4f, %.4f) m (σ %.2g mm), rotation σ %.2g mrad, rms %.3g mm over %d pairs\n",
              g.mocap_to_robot.translation.x(), g.mocap_to_robot.translation.y(), g.mocap_to_robot.translation.z(),
              1e3 * g.translation_sigma.maxCoeff(), 1e3 * g.rotation_sigma.maxCoeff(), 1e3 * g.rms_residual, g.num_pairs);
  std::printf("  tracking: delay %.2f ms (σ %.2g), lag %.2f ms (σ %.2g), rms %.2g rad\n", 1e3 * r.tracking.delay,
              1e3 * r.tracking.delay_sigma, 1e3 * r.tracking.lag, 1e3 * r.tracking.lag_sigma, r.tracking.rms_residual);
  std::printf("  object: the estimated state fits %d marker samples to %.3g mm rms\n", r.marker_samples, 1e3 * r.marker_rms);
  for (size_t i = 0; i < observations.size(); ++i)
    std::printf("  %-12s %-9s miss %.3e %s (%d markers seen)\n", observations[i].name.c_str(), observations[i].kind.c_str(),
                observation_miss(observations[i], r.measurement.values[i]), observations[i].kind == "velocity" ? "m/s" : "m",
                r.markers_seen[i]);
}

}  // namespace

void add_ingest(CLI::App& app) {
  auto args = std::make_shared<IngestArgs>();
  CLI::App* cmd = app.add_subcommand(
      "ingest", "A lab's recording of a throw (markers.csv or .c3d, encoders.csv, command.csv) to the task observations "
                "measured (measured.json, for `fling correct --measured`), with the mocap frame, the clocks' offset and "
                "the robot's tracking estimated from it (ingest.json)");
  cmd->add_option("scene", args->scene, "scene file (.json): the model the plan was made on")->required();
  cmd->add_option("trial", args->trial, "the trial's folder: markers.c3d or markers.csv, encoders.csv, command.csv")->required();
  cmd->add_option("--markers", args->markers, "the object's markers (name,x,y,z at rest, or name,node)")->required();
  cmd->add_option("--robot-markers", args->robot_markers, "the robot's markers (name,link,x,y,z), e.g. robots/yumi/gripper_markers.csv")
      ->required();
  cmd->add_option("--max-clock-offset", args->settings.max_clock_offset, "search the clocks' offset within ± this, s")->capture_default_str();
  cmd->add_option("--max-delay", args->settings.max_delay, "the largest tracking delay accepted, s")->capture_default_str();
  cmd->add_option("--max-gap", args->settings.max_gap, "interpolate markers and encoders over gaps at most this long, s")
      ->capture_default_str();
  cmd->add_option("--marker-noise", args->settings.marker_noise, "σ of the markers, m")->capture_default_str();
  cmd->add_option("--prior-energy", args->settings.prior_energy,
                  "the state estimate's prior energy scale, J: larger trusts the markers more against the model")->capture_default_str();
  cmd->add_flag("--quiet,-q", args->quiet, "print nothing");
  cmd->callback([args] { run_ingest(*args); });
}

}  // namespace fling::cli
