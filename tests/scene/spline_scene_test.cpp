// SPDX-License-Identifier: MIT
// Scenes with spline controls: the spline and its joint terms are built from the scene, per-step joint terms
// are left out, and a spline the scene cannot support is an error naming the file, the field and the value.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "fling/core/error.hpp"
#include "fling/scene/scene_problem.hpp"
#include "fling/scene/scene_spline.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

/// scenes/<name>.json with its URDF path made absolute and `solver` merged in, written to a temporary file.
std::string scene_file(const std::string& name, const nlohmann::json& solver) {
  nlohmann::json j;
  std::ifstream(kScenes + name + ".json") >> j;
  j["robot"]["urdf"] = kScenes + j["robot"]["urdf"].get<std::string>();
  for (const auto& [k, v] : solver.items()) j["solver"][k] = v;
  const auto dir = std::filesystem::temp_directory_path() / ("fling_spline_scene_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".json")).string();
  std::ofstream(path) << j.dump(2);
  return path;
}

nlohmann::json spline(double spacing) { return {{"controls", {{"spline", {{"knot_spacing", spacing}}}}}}; }

TEST(SplineScene, BuildsTheSplineAndItsJointTermsInsteadOfThePerStepOnes) {
  const Scene scene = load_scene(scene_file("pendulum_hit_1", spline(0.025)));
  const Objective objective = scene_objective(scene);
  for (const auto& e : objective.terms()) EXPECT_EQ(e.name.rfind("joint_", 0), std::string::npos) << e.name;
  const Problem p = build_problem(scene, objective);
  ASSERT_TRUE(p.spline);
  EXPECT_EQ(p.spline->num_knots(), 27);  // ⌈0.6667 / 0.025⌉
  EXPECT_EQ(p.spline_term_names, (std::vector<std::string>{"joint_acceleration", "joint_limits"}));
  // Without a spline: one joint term of each kind per step, as before.
  const Scene per_step = load_scene(kScenes + "pendulum_hit_1.json");
  int joint_terms = 0;
  const Objective per_step_objective = scene_objective(per_step);
  for (const auto& e : per_step_objective.terms()) joint_terms += e.name.rfind("joint_", 0) == 0;
  EXPECT_EQ(joint_terms, 2 * per_step.spec.steps);
}

std::string error_of(const std::string& path) {
  try {
    const Scene scene = load_scene(path);
    build_problem(scene, scene_objective(scene));
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "/solver/controls/spline/knot_spacing") << e.what();
    return e.what();
  }
  return "";
}

TEST(SplineScene, TooFewKnotsOrKnotsFinerThanTheStepAreErrors) {
  const std::string few = error_of(scene_file("pendulum_hit_1", spline(0.25)));  // ⌈0.667/0.25⌉ = 3 < 4
  EXPECT_NE(few.find("needs at least 4"), std::string::npos) << few;
  EXPECT_NE(few.find("0.25"), std::string::npos) << few;
  const std::string fine = error_of(scene_file("pendulum_hit_1", spline(0.005)));  // h = 0.0111
  EXPECT_NE(fine.find("at least the time step"), std::string::npos) << fine;
  EXPECT_EQ(error_of(scene_file("pendulum_hit_1", spline(0.16))), "");  // 5 intervals
}

}  // namespace
}  // namespace fling
