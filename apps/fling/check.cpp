// SPDX-License-Identifier: MIT
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_problem.hpp"
#ifdef FLING_WITH_IPOPT
#include "fling/opt/collocation/ipopt_solver.hpp"
#endif
#include <algorithm>
#include <vector>

namespace fling::cli {

namespace {
int g_exit_code = 0;
}
int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void add_check(CLI::App& app) {
  auto scene_path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("check", "Validate a scene file and report what it holds (runs nothing)");
  cmd->add_option("scene", *scene_path, "scene file (.json)")->required();
  cmd->callback([scene_path] {
    const Scene scene = load_scene(*scene_path);
    const StepModel& model = *scene.model;
    std::printf("%s: ok — %s\n", scene_path->c_str(), scene.spec.name.c_str());
    std::printf("  object: %d nodes, %d tets, mass %.6g kg, %d dofs\n", scene.mesh.num_nodes(), scene.mesh.num_tets(),
                model.system().node_mass.sum(), model.system().num_dofs());
    if (scene.mesh.num_tets() > 0) {
      int worst = -1;
      const double quality = worst_tet_quality(scene.mesh, &worst);
      std::printf("  mesh quality: worst tet %d, %.3g of a regular tet's volume for its longest edge\n", worst, quality);
      if (quality < kPoorTetQuality)
        std::printf("  warning: tet %d is a sliver (quality %.3g < %g): expect stiff, slow Newton steps there\n", worst,
                    quality, kPoorTetQuality);
    }
    std::printf("  energy terms:");
    for (const auto& term : model.system().terms) std::printf(" %s", std::string(term->name()).c_str());
    if (model.system().viscosity) std::printf(" viscosity (Kelvin-Voigt, %g Pa s)", model.system().viscosity->viscosity());
    if (model.system().strain_rate_damping)
      std::printf(" strain_rate_viscosity (rotation-free, %g Pa s)", model.system().strain_rate_damping->viscosity());
    std::printf("\n  anchors: %zu points on %zu handle(s)\n", scene.anchor_points.size(), scene.spec.handles.size());
    if (scene.has_robot()) {
      std::printf("  robot: %s (%s), %d controlled joints:", scene.robot->name.c_str(), scene.robot->source_file.c_str(),
                  scene.robot->num_controlled());
      for (const auto& name : controlled_names(*scene.robot)) std::printf(" %s", name.c_str());
      RobotData data(*scene.robot);
      forward_kinematics(*scene.robot, scene.initial_controls, data);
      std::printf("\n");
      for (const auto& h : scene.spec.handles) {
        const Vec3 p = link_frame(data, link_id(*scene.robot, h.link)).translation();
        std::printf("  handle %s = link %s at (%.4f, %.4f, %.4f) m at the initial configuration\n", h.name.c_str(),
                    h.link.c_str(), p.x(), p.y(), p.z());
      }
    }
    std::printf("  integrator: %s, h = %g s, %d steps (%g s), damping %g 1/s; linear solver %s\n",
                scene.spec.scheme.name.c_str(), scene.spec.time_step, scene.spec.steps,
                scene.spec.steps * scene.spec.time_step, scene.spec.damping,
                std::string(model.linear_solver_name()).c_str());
    if (scene.has_robot() && !scene.spec.controls_csv.empty()) {
      bool held = false;
      const MatX U = scene_controls(scene, "", held);  // reads, samples and checks it against the joint limits
      std::printf("  controls: %s, %d steps x %d joints, within the URDF's position limits\n",
                  scene.spec.controls_csv.c_str(), static_cast<int>(U.rows()), static_cast<int>(U.cols()));
    }
    if (scene.spec.objective) {
      const Objective objective = scene_objective(scene);  // builds it: objective errors surface here too
      std::printf("  objective: %d terms:", objective.size());
      std::vector<std::string> names;
      for (const auto& e : objective.terms())
        if (std::find(names.begin(), names.end(), e.name) == names.end()) names.push_back(e.name);
      for (const auto& n : names) std::printf(" %s", n.c_str());
      std::printf("\n");
    }
    if (!scene.spec.solver.ipopt.empty()) {
#ifdef FLING_WITH_IPOPT
      std::vector<IpoptOption> options;
      for (const SolverOptionSpec& o : scene.spec.solver.ipopt) options.push_back({o.name, o.value, *scene_path, o.field});
      validate_ipopt_options(options);  // names, types and ranges, by Ipopt's own registry
      std::printf("  solver/ipopt: %zu Ipopt option(s), all valid\n", options.size());
#else
      std::printf("  solver/ipopt: %zu option(s), not checked (built without Ipopt)\n", scene.spec.solver.ipopt.size());
#endif
    }
    if (scene.spec.initial_state == InitialState::equilibrium)
      std::printf("  initial state: static equilibrium (%d Newton iterations)\n", scene.equilibrium_iterations);
    else
      std::printf("  initial state: rest shape\n");
  });
}

}  // namespace fling::cli
