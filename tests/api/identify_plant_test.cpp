// SPDX-License-Identifier: MIT
// Issues 20 and 22 chained: a plan run on a plant, its motion captured (`fling execute --markers`), and the
// material identified from that capture with the joints as the robot executed them (`fling identify
// --controls`): the plant's material back, where the commanded joints (the plant's tracking delay unmodelled)
// bias it.
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "fling/api/execute_plan.hpp"
#include "fling/api/identify_scene.hpp"
#include "fling/io/csv.hpp"
#include "fling/io/output_file.hpp"
#include "fling/opt/newton_solver.hpp"

namespace fling {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

TEST(IdentifyFromPlant, ExecutedJointsRecoverThePlantsStiffness) {
  const std::string scene_path = kScenes + "whip_1.json";
  const Scene scene = load_scene(scene_path);
  // Any motion that shakes the rod will do: a few Newton iterations towards whip_1's task.
  NewtonSolverOptions o;
  o.max_iterations = 4;
  bool held = false;
  const MatX plan = solve_newton(build_problem(scene, scene_objective(scene)), scene_controls(scene, "", held), o).controls;
  const PlantSpec plant = read_plant_text(
      R"({"overrides": {"stiffness": {"scale": 1.3}}, "tracking": {"delay": 0.015}, "noise": {"position": 1e-4, "seed": 2}, "refine": 1})",
      "plant.json");
  PlanExecution e = execute_plan(scene, commanded_from_controls(scene, plan), plant);
  ASSERT_TRUE(e.run.ok) << e.run.failure;
  capture_execution(e, kScenes + "whip_1_markers.csv", 100);
  ASSERT_EQ(e.capture.num_markers(), 8);
  EXPECT_EQ(e.capture.times.size(), 101);  // 0 … 1 s at 100 Hz
  const fs::path dir = fs::temp_directory_path() / ("fling_identify_plant_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  write_execution_folder(dir.string(), scene, e);
  ASSERT_TRUE(fs::exists(dir / "motion.csv"));

  IdentifySettings s;
  s.params = {"shear_modulus", "bulk_modulus"};
  s.markers_csv = kScenes + "whip_1_markers.csv";
  s.data = {{(dir / "motion.csv").string(), "", (dir / "controls.csv").string()}};  // the joints as executed
  const IdentifyResult executed = identify_scene(scene_path, s);
  ASSERT_TRUE(executed.converged()) << executed.status;
  const double mu = 1.3 * scene.spec.object.shear_modulus, kappa = 1.3 * scene.spec.object.bulk_modulus;
  EXPECT_NEAR(executed.parameters[0].value / mu, 1.0, 0.02);
  EXPECT_NEAR(executed.parameters[1].value / kappa, 1.0, 0.05);
  EXPECT_LT(executed.fits[0].rms, 2e-4);  // the noise, 1e-4 m
  // The commanded joints: the fit absorbs the 15 ms delay into the material and fits worse.
  JointTrajectory sent{controlled_names(*scene.robot), {0.0}, MatX(plan.rows() + 1, plan.cols()), ""};
  for (int i = 0; i < plan.rows(); ++i) sent.times.push_back((i + 1) * scene.spec.time_step);
  sent.positions.row(0) = scene.initial_controls.transpose();
  sent.positions.bottomRows(plan.rows()) = plan;
  s.data[0].controls = (dir / "commanded.csv").string();
  write_joint_trajectory_csv(s.data[0].controls, sent);
  const IdentifyResult biased = identify_scene(scene_path, s);
  EXPECT_GT(biased.fits[0].rms, 5 * executed.fits[0].rms);
  EXPECT_GT(std::abs(biased.parameters[0].value / mu - 1.0), 2 * std::abs(executed.parameters[0].value / mu - 1.0));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fling
