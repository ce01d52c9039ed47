// SPDX-License-Identifier: MIT
#include "results.hpp"

#include <cstdio>
#include <filesystem>

#include "fling/io/csv.hpp"
#include "fling/io/joint_trajectory_json.hpp"
#include "fling/io/robot_frames_csv.hpp"
#include "fling/io/vtk_robot_series.hpp"
#include "fling/io/vtk_series.hpp"
#include "fling/robot/kinematics.hpp"
#include "viewer.hpp"

namespace fling::cli {

void write_results(const std::string& dir, const Scene& scene, const std::vector<VecX>& states, const MatX& controls,
                   const std::string& command, const std::vector<IterationLog>& convergence, nlohmann::json& summary) {
  const double h = scene.spec.time_step;
  std::filesystem::create_directories(dir);
  summary["files"]["mesh"] = write_vtk_series(dir, "mesh", scene.mesh, states, h);
  write_states_csv(dir + "/states.csv", states, h);
  summary["files"]["states"] = dir + "/states.csv";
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
    summary["files"]["robot"] = write_robot_series(dir, "robot", frames, parent_links(robot), h);
    write_link_frames_csv(dir + "/robot_frames.csv", robot.links, frames, h);
    write_joint_trajectory_csv(dir + "/controls.csv", used);
    write_ros_joint_trajectory_json(dir + "/joint_trajectory.json", used, robot.links.front());
    summary["files"]["joint_trajectory"] = dir + "/joint_trajectory.json";
    summary["files"]["robot_frames"] = dir + "/robot_frames.csv";
    summary["files"]["controls"] = dir + "/controls.csv";
  } else if (!scene.spec.handles.empty()) {
    std::vector<std::string> names;
    for (const auto& handle : scene.spec.handles) names.push_back(handle.name);
    for (size_t i = 0; i < states.size(); ++i) frames.push_back(scene.handle_frames(static_cast<double>(i) * h));
    write_link_frames_csv(dir + "/handles.csv", names, frames, h);
    summary["files"]["handles"] = dir + "/handles.csv";
  }
  const ViewerData viewer = viewer_data(scene, command, states, frames, controls, convergence);
  const ViewerPageOptions page;
  write_viewer_page(dir + "/index.html", viewer, viewer_script(), page);
  summary["files"]["viewer"] = dir + "/index.html";
  const int stride = viewer_frame_stride(static_cast<long long>(states.size()), 3LL * scene.mesh.num_nodes(), page);
  if (stride > 1) {
    std::fprintf(stderr, "fling: index.html shows every %d-th frame (and the last): %zu frames × %d nodes exceed its budget of %lld coordinates\n",
                 stride, states.size(), scene.mesh.num_nodes(), page.max_position_values);
    summary["viewer_frame_stride"] = stride;
  }
}

}  // namespace fling::cli
