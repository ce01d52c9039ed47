// SPDX-License-Identifier: MIT
// `fling evaluate`: the command-line shell over fling::evaluate_controls.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "fling/api/evaluate_controls.hpp"
#include "fling/core/error.hpp"

namespace fling::cli {
namespace {

struct EvaluateArgs {
  std::string scene;
  std::string controls;
  bool gradient = false;
};

void run_evaluate(const EvaluateArgs& args) {
  const Scene scene = load_scene(args.scene);
  FLING_CHECK(scene.has_robot(), scene.spec.file, "/robot", "", "trajectory optimization needs a robot: its joint angles are the controls");
  bool held = false;
  const MatX U = scene_controls(scene, args.controls, held);
  const ControlsEvaluation e = evaluate_controls(scene, U, args.gradient);
  if (!e.ok) {
    std::printf("status,rollout_failed,%s\n", e.failure.c_str());
    set_exit_code(1);
    return;
  }
  std::printf("objective,%.17g\n", e.objective);
  for (const auto& [name, value] : e.terms) std::printf("term,%s,%.17g\n", name.c_str(), value);
  if (!args.gradient) return;
  const std::vector<std::string> joints = controlled_names(*scene.robot);
  std::printf("step,time,joint,dO_du\n");
  for (Eigen::Index i = 0; i < e.gradient.rows(); ++i)
    for (Eigen::Index j = 0; j < e.gradient.cols(); ++j)
      std::printf("%ld,%.17g,%s,%.17g\n", static_cast<long>(i), (i + 1) * scene.spec.time_step, joints[j].c_str(),
                  e.gradient(i, j));
}

}  // namespace

void add_evaluate(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Print the objective (and each term, and optionally dO/dU) of a joint trajectory");
  cmd->add_option("scene", args->scene, "scene file (.json) with a robot and an objective")->required();
  cmd->add_option("--controls", args->controls, "joint trajectory CSV (default: the scene's controls, or hold)");
  cmd->add_flag("--gradient", args->gradient, "also print dO/du_i for every step and joint (adjoint method), as CSV");
  cmd->callback([args] { run_evaluate(*args); });
}

}  // namespace fling::cli
