// SPDX-License-Identifier: MIT
// The scene's "objective" section: every kind parsed, built on the YuMi holding the rod, and every error
// named with file, JSON pointer and value.
#include "fling/scene/objective_spec.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fling/core/error.hpp"
#include "fling/opt/terms/node_target_term.hpp"
#include "fling/opt/terms/node_velocity_term.hpp"
#include "fling/scene/scene.hpp"

namespace fling {
namespace {

using nlohmann::json;

const std::string kSource = FLING_SOURCE_DIR;

std::string write_temp(const std::string& name, const std::string& text) {
  // One folder per process: ctest runs tests in parallel processes that would race on shared files.
  const auto dir = std::filesystem::temp_directory_path() / ("fling_objective_spec_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// scenes/yumi_rod_wave.json, 4 steps of 25 ms from rest, without its CSV, with `objective`.
json yumi_rod(const json& objective) {
  std::ifstream in(kSource + "/scenes/yumi_rod_wave.json");
  json s = json::parse(in, nullptr, true, true);
  s["robot"]["urdf"] = kSource + "/robots/yumi/yumi.urdf";
  s.erase("controls");
  s["integrator"]["steps"] = 4;
  s["initial_state"] = "rest";
  s["object"]["node_sets"]["tip"] = {{"box", {{"min", {0.59, 0.1, 0.2}}, {"max", {0.61, 0.2, 0.27}}}}};
  s["objective"] = objective;
  return s;
}

/// A robot-free scene (a 3×2×2 box) with `objective`.
json plain_box(const json& objective) {
  return json{{"object",
               {{"mesh", {{"box", {{"nodes", {3, 2, 2}}, {"size", {0.2, 0.03, 0.03}}}}}},
                {"density", 34.722},
                {"material", {{"shear_modulus", 21149}, {"bulk_modulus", 98696}}}}},
              {"initial_state", "rest"},
              {"integrator", {{"time_step", 0.025}, {"steps", 4}}},
              {"objective", objective}};
}

const json kEveryKind = json::parse(R"({
  "targets": [{"name": "hit", "nodes": "tip", "time": 0.05, "position": [0.6, 0.15, 0.1], "weight": 1e3}],
  "placements": [{"nodes": [0, 1], "step": "final", "positions": [[0.1, 0.14, 0.22], [0.13, 0.14, 0.22]], "weight": 1e2}],
  "velocities": [{"nodes": "tip", "time": 0.075, "maximize_along": [0, 0, -2], "weight": 1},
                 {"nodes": {"indices": [3]}, "step": 1, "target": [0, 0, -1]}],
  "joint_acceleration": {"weight": 1e-4},
  "joint_velocity": {"weight": 0},
  "joint_limits": {"weight": 1e3, "margin": 0.05, "velocity": true, "velocity_margin": 0.05}
})");

TEST(ObjectiveSpec, ParsesEveryKind) {
  const SceneSpec s = read_scene(write_temp("every.json", yumi_rod(kEveryKind).dump()));
  ASSERT_TRUE(s.objective.has_value());
  const ObjectiveSpec& o = *s.objective;
  ASSERT_EQ(o.targets.size(), 1u);
  EXPECT_EQ(o.targets[0].name, "hit");
  EXPECT_EQ(o.targets[0].when.kind, StepSpec::Kind::time);
  EXPECT_DOUBLE_EQ(o.targets[0].when.time, 0.05);
  EXPECT_EQ(o.targets[0].when.where, "/objective/targets/0/time");
  EXPECT_DOUBLE_EQ(o.targets[0].weight, 1e3);
  ASSERT_EQ(o.placements.size(), 1u);
  EXPECT_EQ(o.placements[0].name, "placement");
  EXPECT_EQ(o.placements[0].when.kind, StepSpec::Kind::final);
  ASSERT_EQ(o.placements[0].positions.size(), 2u);
  EXPECT_DOUBLE_EQ(o.placements[0].positions[1].x(), 0.13);
  ASSERT_EQ(o.velocities.size(), 2u);
  EXPECT_TRUE(o.velocities[0].maximize_along.has_value() && !o.velocities[0].target.has_value());
  EXPECT_TRUE(o.velocities[1].target.has_value());
  EXPECT_EQ(o.velocities[1].when.kind, StepSpec::Kind::step);
  EXPECT_EQ(o.velocities[1].when.step, 1);
  EXPECT_DOUBLE_EQ(o.velocities[1].weight, 1.0);  // default
  ASSERT_TRUE(o.joint_acceleration && o.joint_velocity && o.joint_limits);
  EXPECT_DOUBLE_EQ(o.joint_acceleration->weight, 1e-4);
  EXPECT_DOUBLE_EQ(o.joint_velocity->weight, 0.0);
  EXPECT_DOUBLE_EQ(o.joint_limits->margin, 0.05);
  EXPECT_TRUE(o.joint_limits->velocity);
  EXPECT_DOUBLE_EQ(o.joint_limits->velocity_margin, 0.05);
}

TEST(ObjectiveSpec, SceneWithoutObjectiveHasNone) {
  json s = plain_box({});
  s.erase("objective");
  EXPECT_FALSE(read_scene(write_temp("none.json", s.dump())).objective.has_value());
}

TEST(ObjectiveSpec, BuildsOnTheYumiRod) {
  const Scene scene = load_scene(write_temp("every.json", yumi_rod(kEveryKind).dump()));
  const Objective o = build_objective(*scene.spec.objective, scene);
  const int n = 4;
  // hit, placement, 2 velocities, then per step: acceleration and limits (joint_velocity has weight 0).
  ASSERT_EQ(o.size(), 4 + 2 * n);
  EXPECT_EQ(o.terms()[0].name, "hit");
  EXPECT_EQ(o.terms()[1].name, "placement");
  EXPECT_EQ(o.terms()[2].name, "velocity");
  EXPECT_EQ(o.terms()[4].name, "joint_acceleration");
  EXPECT_EQ(o.terms()[4 + n].name, "joint_limits");
  EXPECT_EQ(o.terms()[0].term->stencil().states, std::vector<int>{2});     // t = 0.05 s = 2h
  EXPECT_EQ(o.terms()[1].term->stencil().states, std::vector<int>{n});     // final
  EXPECT_EQ(o.terms()[2].term->stencil().states, (std::vector<int>{2, 3}));  // v at t = 3h
  EXPECT_EQ(o.terms()[3].term->stencil().states, std::vector<int>{1});     // v at step 1 reads x_0 (fixed)
  EXPECT_EQ(o.max_control_step(), n - 1);
  const auto* tip = dynamic_cast<const NodeTargetTerm*>(o.terms()[0].term.get());
  ASSERT_NE(tip, nullptr);
  EXPECT_EQ(tip->nodes().size(), 4u);  // the far end face of the 17×2×2 rod

  // The robot holding its home pose and the rod at rest: no joint motion, no limit violated.
  const std::vector<VecX> states(n + 1, scene.initial_history[0]);
  MatX controls(n, scene.initial_controls.size());
  for (int k = 0; k < n; ++k) controls.row(k) = scene.initial_controls.transpose();
  const TrajectoryRef t{&states, &scene.initial_history[0], &controls, &scene.initial_controls, scene.spec.time_step};
  const auto by_name = o.values_by_name(t);
  ASSERT_EQ(by_name.size(), 5u);
  EXPECT_EQ(by_name[3].first, "joint_acceleration");
  EXPECT_EQ(by_name[3].second, 0.0);
  EXPECT_EQ(by_name[4].first, "joint_limits");
  EXPECT_EQ(by_name[4].second, 0.0);
  EXPECT_GT(by_name[0].second, 0.0);
  EXPECT_EQ(by_name[2].second, 0.5);  // v = 0 against v* = (0, 0, −1), weight 1; the maximized one is 0
}

/// The InputError's what() for a scene, or "" if its objective builds; the error must name `path`.
std::string error_of(const json& scene) {
  const std::string path = write_temp("bad.json", scene.dump());
  try {
    const Scene s = load_scene(path);
    build_objective(*s.spec.objective, s);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    return e.what();
  }
  return "";
}

json target_at(const std::string& key, const json& when) {
  return {{"targets", {{{"nodes", {0}}, {key, when}, {"position", {0, 0, 0}}}}}};
}

TEST(ObjectiveSpec, ErrorsNameFilePointerAndValue) {
  const auto expect = [](const json& scene, const std::vector<std::string>& parts) {
    const std::string e = error_of(scene);
    ASSERT_FALSE(e.empty()) << scene.dump();
    for (const std::string& p : parts) EXPECT_NE(e.find(p), std::string::npos) << "'" << p << "' not in: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << "one line: " << e;
  };
  expect(plain_box(target_at("time", 0.03)), {"/objective/targets/0/time = 0.03", "step grid"});
  expect(plain_box(target_at("time", 0.125)), {"/objective/targets/0/time = 0.125", "beyond"});
  expect(plain_box(target_at("step", 5)), {"/objective/targets/0/step = 5", "beyond the last step n = 4"});
  expect(plain_box(target_at("step", 0)), {"/objective/targets/0/step = 0", "fixed"});
  expect(plain_box(target_at("time", "last")), {"/objective/targets/0/time", "\"final\""});
  expect(plain_box(target_at("step", 1.5)), {"/objective/targets/0/step = 1.5"});
  json both = target_at("step", 1);
  both["targets"][0]["time"] = 0.025;
  expect(plain_box(both), {"/objective/targets/0", "exactly one of \"step\" and \"time\""});
  json empty_box = target_at("step", 1);
  empty_box["targets"][0]["nodes"] = {{"box", {{"min", {5, 5, 5}}, {"max", {6, 6, 6}}}}};
  expect(plain_box(empty_box), {"/objective/targets/0/nodes", "selects no nodes"});
  json unknown_set = target_at("step", 1);
  unknown_set["targets"][0]["nodes"] = "nowhere";
  expect(plain_box(unknown_set), {"/objective/targets/0/nodes = nowhere"});
  json typo = target_at("step", 1);
  typo["targets"][0]["wieght"] = 1;
  expect(plain_box(typo), {"/objective/targets/0/wieght"});
  expect(plain_box({{"targest", json::array()}}), {"/objective/targest"});

  const json placement = {{"placements", {{{"nodes", {0, 1, 2}}, {"step", "final"}, {"positions", {{0, 0, 0}, {1, 0, 0}}}}}}};
  expect(plain_box(placement), {"/objective/placements/0/positions = 2", "selection has 3 nodes"});
  const json bad_point = {{"placements", {{{"nodes", {0}}, {"step", 1}, {"positions", {{0, 0}}}}}}};
  expect(plain_box(bad_point), {"/objective/placements/0/positions/0 = [0,0]"});

  const json neither = {{"velocities", {{{"nodes", {0}}, {"step", 1}}}}};
  expect(plain_box(neither), {"/objective/velocities/0", "exactly one of \"target\" and \"maximize_along\""});
  const json zero_dir = {{"velocities", {{{"nodes", {0}}, {"step", 1}, {"maximize_along", {0, 0, 0}}}}}};
  expect(plain_box(zero_dir), {"/objective/velocities/0/maximize_along", "non-zero"});
  const json negative = {{"velocities", {{{"nodes", {0}}, {"step", 1}, {"target", {0, 0, 0}}, {"weight", -1}}}}};
  expect(plain_box(negative), {"/objective/velocities/0/weight = -1", "non-negative"});

  expect(plain_box({{"joint_limits", {{"weight", 1}}}}), {"/objective/joint_limits", "need a \"robot\""});
  expect(plain_box({{"joint_acceleration", {{"weight", 1e-4}}}}), {"/objective/joint_acceleration", "need a \"robot\""});
  expect(yumi_rod({{"joint_limits", {{"margin", 2.0}}}}), {"/objective/joint_limits/margin = 2", "half the range"});
  expect(yumi_rod({{"joint_limits", {{"margin", -0.1}}}}), {"/objective/joint_limits/margin = -0.1"});
  expect(yumi_rod({{"joint_limits", {{"velocity", "yes"}}}}), {"/objective/joint_limits/velocity"});
  expect(yumi_rod({{"joint_limits", {{"transition", -0.01}}}}), {"/objective/joint_limits/transition = -0.01", "non-negative"});
  expect(yumi_rod({{"joint_limits", {{"velocity_margin", 1.0}}}}), {"/objective/joint_limits/velocity_margin = 1", "[0, 1)"});
  expect(yumi_rod({{"joint_limits", {{"velocity_margin", -0.05}}}}), {"/objective/joint_limits/velocity_margin = -0.05"});
}

}  // namespace
}  // namespace fling
