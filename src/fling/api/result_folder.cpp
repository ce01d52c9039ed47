// SPDX-License-Identifier: MIT
#include "fling/api/result_folder.hpp"

#include <cstdio>
#include <filesystem>

#include "fling/api/summary.hpp"
#include "fling/core/error.hpp"
#include "fling/api/viewer_export.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/joint_trajectory_json.hpp"
#include "fling/io/output_file.hpp"
#include "fling/io/robot_frames_csv.hpp"
#include "fling/io/vtk_robot_series.hpp"
#include "fling/io/vtk_series.hpp"
#include "fling/robot/kinematics.hpp"

namespace fling {
namespace {

std::string summary_path(const std::string& dir) { return path_in(dir, "summary.json"); }

}  // namespace

void begin_result_folder(const std::string& dir) {
  ensure_directory(dir);
  std::error_code ec;
  std::filesystem::remove(summary_path(dir), ec);
  FLING_CHECK(!ec, summary_path(dir), "", "", "cannot remove the earlier run's summary (", ec.message(), ")");
}

ResultFiles write_result_files(const std::string& dir, const Scene& scene, const std::vector<VecX>& states,
                               const MatX& controls, const std::string& command,
                               const std::vector<IterationLog>& convergence, int every,
                               const std::vector<ViewerPrediction>& predictions) {
  const double h = scene.spec.time_step;
  ResultFiles files;
  ensure_directory(dir);
  files.add("mesh", write_vtk_series(dir, "mesh", scene.mesh, states, h, VecX(), every));
  write_states_csv(path_in(dir, "states.csv"), states, h);
  files.add("states", path_in(dir, "states.csv"));
  std::vector<std::vector<Eigen::Isometry3d>> frames;  // robot links or handles, per frame
  if (scene.has_robot()) {
    // Link frames per frame: u before t = 0, then u_i at t_{i+1}; and the joint trajectory itself.
    const RobotModel& robot = *scene.robot;
    RobotData data(robot);
    JointTrajectory used;
    used.joint_names = controlled_names(robot);
    used.positions.resize(static_cast<Eigen::Index>(states.size()), robot.num_controlled());
    for (size_t k = 0; k < states.size(); ++k) {
      const VecX u = k == 0 ? scene.initial_controls : VecX(controls.row(static_cast<Eigen::Index>(k) - 1).transpose());
      forward_kinematics(robot, u, data);
      frames.push_back(data.link_frames);
      used.times.push_back(static_cast<double>(k) * h);
      used.positions.row(static_cast<Eigen::Index>(k)) = u.transpose();
    }
    files.add("robot", write_robot_series(dir, "robot", frames, parent_links(robot), h, every));
    write_link_frames_csv(path_in(dir, "robot_frames.csv"), robot.links, frames, h);
    write_joint_trajectory_csv(path_in(dir, "controls.csv"), used);
    write_ros_joint_trajectory_json(path_in(dir, "joint_trajectory.json"), used, robot.links.front());
    files.add("joint_trajectory", path_in(dir, "joint_trajectory.json"));
    files.add("robot_frames", path_in(dir, "robot_frames.csv"));
    files.add("controls", path_in(dir, "controls.csv"));
  } else if (!scene.spec.handles.empty()) {
    std::vector<std::string> names;
    for (const auto& handle : scene.spec.handles) names.push_back(handle.name);
    for (size_t i = 0; i < states.size(); ++i) frames.push_back(scene.handle_frames(static_cast<double>(i) * h));
    write_link_frames_csv(path_in(dir, "handles.csv"), names, frames, h);
    files.add("handles", path_in(dir, "handles.csv"));
  }
  ViewerData viewer = viewer_data(scene, command, states, frames, controls, convergence);
  viewer.predictions = predictions;
  const ViewerPageOptions page;
  write_viewer_page(path_in(dir, "index.html"), viewer, viewer_script(), page);
  files.add("viewer", path_in(dir, "index.html"));
  files.viewer_frame_stride =
      viewer_frame_stride(static_cast<long long>(states.size()), 3LL * scene.mesh.num_nodes(), page);
  return files;
}

void write_convergence_csv(const std::string& path, const std::vector<IterationLog>& log) {
  OutputFile file(path);
  std::ofstream& f = file.stream();
  f << "iteration,objective,gradient_norm,lambda,alpha,rollouts,seconds,rollout_seconds,derivative_seconds,"
       "solve_seconds,transition_seconds,constraint_violation,constraint_violation_norm,dual_infeasibility,"
       "exact_hessian\n";
  for (const IterationLog& l : log)
    f << l.iteration << ',' << l.objective << ',' << l.gradient_norm << ',' << l.lambda << ',' << l.alpha << ','
      << l.rollouts << ',' << l.seconds << ',' << l.rollout_seconds << ',' << l.derivative_seconds << ','
      << l.solve_seconds << ',' << l.transition_seconds << ',' << l.constraint_violation << ','
      << l.constraint_violation_norm << ',' << l.dual_infeasibility << ',' << int(l.exact_hessian) << '\n';
  file.close();
}

void write_feedback_gains_csv(const std::string& path, const Scene& scene, const std::vector<MatX>& gains) {
  OutputFile file(path);
  std::ofstream& f = file.stream();
  const std::vector<std::string> joints = controlled_names(*scene.robot);
  f << "step,joint,K...\n";
  for (size_t i = 0; i < gains.size(); ++i)
    for (Eigen::Index j = 0; j < gains[i].rows(); ++j) {
      f << i << ',' << joints[static_cast<size_t>(j)];
      for (Eigen::Index c = 0; c < gains[i].cols(); ++c) f << ',' << gains[i](j, c);
      f << '\n';
    }
  file.close();
}

ResultFolder write_solve_folder(const std::string& dir, const ScenePlan& plan, int every) {
  const Scene& scene = *plan.scene;
  begin_result_folder(dir);
  const SolveResult& r = plan.result;
  ResultFolder folder;
  ResultFiles& files = folder.files;
  files = write_result_files(dir, scene, r.trajectory.states, r.controls, "solve", r.log, every);
  if (plan.exported) {
    // The robot-rate export replaces the per-step joint trajectory: the spline's own samples and rates.
    const SampledJointTrajectory& e = plan.exported->samples;
    JointTrajectory jt;
    jt.joint_names = controlled_names(*scene.robot);
    jt.times = e.times;
    jt.positions = e.positions;
    write_joint_trajectory_csv(path_in(dir, "controls.csv"), jt);
    write_ros_joint_trajectory_json(path_in(dir, "joint_trajectory.json"), jt, e.velocities, e.accelerations,
                                    scene.robot->links.front());
  }
  write_convergence_csv(path_in(dir, "convergence.csv"), r.log);
  if (!r.feedback_gains.empty()) {
    write_feedback_gains_csv(path_in(dir, "feedback_gains.csv"), scene, r.feedback_gains);
    files.add("feedback_gains", path_in(dir, "feedback_gains.csv"));
  }
  files.add("convergence", path_in(dir, "convergence.csv"));
  folder.summary = solve_summary_json(plan, &files);
  write_text_file(summary_path(dir), folder.summary);
  return folder;
}

ResultFolder write_simulation_folder(const std::string& dir, const Scene& scene, const SceneSimulation& simulation,
                                     int every) {
  begin_result_folder(dir);
  ResultFolder folder;
  folder.files = write_result_files(dir, scene, simulation.states, simulation.controls, "simulate", {}, every);
  folder.summary = simulation_summary_json(scene, simulation, &folder.files);
  write_text_file(summary_path(dir), folder.summary);
  return folder;
}

}  // namespace fling
