// SPDX-License-Identifier: MIT
#include "fling/scene/scene.hpp"

#include "fling/core/smooth_penalty.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>
#include <fstream>

#include "fling/core/error.hpp"
#include "fling/scene/handle_path.hpp"

namespace fling {
namespace {

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

std::string write_temp(const std::string& name, const std::string& text) {
  // One folder per process: ctest runs tests in parallel processes that would race on shared files.
  const auto dir = std::filesystem::temp_directory_path() / ("fling_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// A valid minimal scene with `patch` spliced in at the top level (a trailing comma-separated member).
std::string scene_with(const std::string& patch, const std::string& object = "") {
  const std::string obj = object.empty()
                              ? R"({"mesh": {"box": {"nodes": [3, 2, 2], "size": [0.2, 0.03, 0.03]}},
                                   "density": 34.722, "material": {"shear_modulus": 21149, "bulk_modulus": 98696}})"
                              : object;
  return "{\"object\": " + obj + ", \"initial_state\": \"rest\"" + (patch.empty() ? "" : ", " + patch) + "}";
}

/// The InputError's message for a scene text, or "" if it loads.
std::string error_of(const std::string& text) {
  const std::string path = write_temp("bad.json", text);
  try {
    load_scene(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    return e.what();
  }
  return "";
}

TEST(Scene, DefaultSceneBuildsAtEquilibrium) {
  const Scene s = load_scene(kScenes + "rod_swing.json");
  EXPECT_EQ(s.mesh.num_nodes(), 68);
  EXPECT_EQ(s.spec.steps, 40);
  EXPECT_DOUBLE_EQ(s.spec.time_step, 0.025);
  EXPECT_EQ(s.anchor_points.size(), 8u);  // two node layers of the held end
  EXPECT_GT(s.equilibrium_iterations, 0);
  // At equilibrium the gradient of W vanishes.
  VecX g;
  s.model->system().gradient(s.initial_history[0], s.anchors_at(0.0), g);
  EXPECT_LT(g.norm(), 1e-6 * s.model->force_scale());
  // Anchors coincide with the attached nodes' rest positions at t = 0.
  const VecX a0 = s.anchors_at(0.0);
  for (int node : s.node_sets.at("held_end")) {
    bool found = false;
    for (size_t j = 0; j < s.anchor_points.size(); ++j)
      found |= (a0.segment<3>(3 * j) - s.mesh.rest.row(node).transpose()).norm() < 1e-12;
    EXPECT_TRUE(found) << "node " << node;
  }
}

TEST(Scene, PendulumSceneIsOnePointMassOnACable) {
  const Scene s = load_scene(kScenes + "pendulum_swing.json");
  EXPECT_EQ(s.mesh.num_nodes(), 1);
  EXPECT_EQ(s.mesh.num_tets(), 0);
  EXPECT_DOUBLE_EQ(s.model->system().node_mass[0], 0.045);
  // Hanging at rest: straight below the anchor, the cable's force φ'(stretch) (k = 2000 N/m, δ = 1 mm,
  // the default) carrying m g — inside the transition, so stretched more than m g / k.
  const Vec3 x = s.initial_history[0].head<3>();
  EXPECT_NEAR(x.x(), 0.0, 1e-9);
  const double stretch = 0.5 - x.z() - 0.3;
  EXPECT_NEAR(smooth_penalty(stretch, 2000, 1e-3).de, 0.045 * 9.81, 1e-9);
  EXPECT_GT(stretch, 0.045 * 9.81 / 2000);
}

TEST(Scene, HandlePathInterpolatesAndHolds) {
  HandleSpec h;
  h.keyframes = {{0.0, Vec3(0, 0, 0), Vec3::Zero()}, {1.0, Vec3(1, 0, 0), Vec3(0, 0, M_PI / 2)}};
  h.smooth = false;
  EXPECT_NEAR(handle_pose(h, 0.5).translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(handle_pose(h, 2.0).translation().x(), 1.0, 1e-12);
  const Mat3 R = handle_pose(h, 0.5).linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), M_PI / 4, 1e-12);
  h.smooth = true;
  EXPECT_NEAR(handle_pose(h, 0.25).translation().x(), 0.25 * 0.25 * (3 - 0.5), 1e-12);
}

struct BadScene {
  std::string name, text, expected_field, expected_words;
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.name; }

class SceneErrors : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneErrors, NameTheFileTheFieldAndTheValue) {
  const BadScene& c = GetParam();
  const std::string message = error_of(c.text);
  ASSERT_FALSE(message.empty()) << c.name << " loaded without error";
  EXPECT_NE(message.find(c.expected_field), std::string::npos) << message;
  EXPECT_NE(message.find(c.expected_words), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    All, SceneErrors,
    ::testing::Values(
        BadScene{"syntax", "{\"object\": ", "", "JSON syntax error at line"},
        BadScene{"unknown_field", scene_with("\"gravty\": [0, 0, -9.81]"), "/gravty", "unknown field"},
        BadScene{"wrong_type", scene_with("\"gravity\": \"down\""), "/gravity", "expected an array"},
        BadScene{"non_positive_step", scene_with("\"integrator\": {\"time_step\": -0.01}"), "/integrator/time_step",
                 "must be positive"},
        BadScene{"zero_steps", scene_with("\"integrator\": {\"steps\": 0}"), "/integrator/steps", "at least 1"},
        BadScene{"negative_cable_transition",
                 scene_with("\"handles\": [{\"name\": \"h\", \"keyframes\": [{\"time\": 0, \"position\": [0, 0, 0.5]}]}], "
                            "\"cables\": [{\"handle\": \"h\", \"anchor\": [0, 0, 0.5], \"transition\": -1}]"),
                 "/cables/0/transition", "must be >= 0"},
        BadScene{"negative_damping", scene_with("\"integrator\": {\"damping\": -1}"), "/integrator/damping",
                 "must be a finite number >= 0"},
        BadScene{"negative_strain_rate_viscosity", scene_with("", R"({"mesh": {"box": {"nodes": [3, 2, 2], "size": [0.2, 0.03, 0.03]}},
                   "density": 34.722, "material": {"shear_modulus": 21149, "bulk_modulus": 98696, "strain_rate_viscosity": -5}})"),
                 "/object/material/strain_rate_viscosity", "must be a finite number >= 0"},
        BadScene{"extends_not_a_string", scene_with("\"extends\": 3"), "/extends", "must be the path of the base scene"},
        BadScene{"extends_missing_base", scene_with("\"extends\": \"no_such_base.json\""), "/extends", "file not found"},
        BadScene{"unknown_scheme", scene_with("\"integrator\": {\"scheme\": \"rk4\"}"), "/integrator/scheme", "rk4"},
        BadScene{"missing_mesh_file", scene_with("", R"({"mesh": {"file": "nope.msh"}, "density": 1,
                   "material": {"shear_modulus": 1, "bulk_modulus": 1}})"),
                 "nope.msh", ""},
        BadScene{"empty_node_set",
                 scene_with("\"handles\": [{\"name\": \"g\", \"position\": [0, 0, 0]}], \"attachments\": [{\"nodes\": "
                            "{\"box\": {\"min\": [5, 5, 5], \"max\": [6, 6, 6]}}, \"handle\": \"g\"}]"),
                 "/attachments/0/nodes", "selects no nodes"},
        BadScene{"unknown_handle",
                 scene_with("\"attachments\": [{\"nodes\": [0, 1], \"handle\": \"hand\"}]"), "/attachments/0/handle",
                 "no such handle"},
        BadScene{"node_out_of_range",
                 scene_with("\"handles\": [{\"name\": \"g\", \"position\": [0, 0, 0]}], \"attachments\": [{\"nodes\": "
                            "[0, 99], \"handle\": \"g\"}]"),
                 "/attachments/0/nodes", "99"},
        BadScene{"negative_modulus", scene_with("", R"({"mesh": {"box": {"nodes": [3, 2, 2], "size": [0.2, 0.03, 0.03]}},
                   "density": 34.722, "material": {"shear_modulus": -5, "bulk_modulus": 98696}})"),
                 "/object/material/shear_modulus", "must be positive"},
        BadScene{"flat_box", scene_with("", R"({"mesh": {"box": {"nodes": [3, 1, 2], "size": [0.2, 0.03, 0.03]}},
                   "density": 34.722, "material": {"shear_modulus": 5, "bulk_modulus": 9}})"),
                 "/object/mesh/box/nodes", "at least 2"},
        BadScene{"free_body_equilibrium",
                 "{\"object\": {\"mesh\": {\"box\": {\"nodes\": [3, 2, 2], \"size\": [0.2, 0.03, 0.03]}}, \"density\": "
                 "34.7, \"material\": {\"shear_modulus\": 21149, \"bulk_modulus\": 98696}}}",
                 "/initial_state", "did not converge"},
        BadScene{"unknown_solver_key", scene_with("\"solver\": {\"ipopt_options\": {}}"), "/solver/ipopt_options",
                 "unknown field"},
        BadScene{"ipopt_option_not_a_value", scene_with("\"solver\": {\"ipopt\": {\"tol\": [1e-9]}}"),
                 "/solver/ipopt/tol", "a number, a string or a boolean"},
        BadScene{"zero_max_iterations", scene_with("\"solver\": {\"max_iterations\": 0}"), "/solver/max_iterations",
                 "at least 1"},
        BadScene{"unknown_ipopt_hessian", scene_with("\"solver\": {\"ipopt_hessian\": \"exact\"}"),
                 "/solver/ipopt_hessian", "expected \"gauss_newton\" or \"full\""},
        BadScene{"negative_ipopt_proximal", scene_with("\"solver\": {\"ipopt_proximal\": -1}"),
                 "/solver/ipopt_proximal", "must be >= 0"},
        BadScene{"zero_knot_spacing", scene_with("\"solver\": {\"controls\": {\"spline\": {\"knot_spacing\": 0}}}"),
                 "/solver/controls/spline/knot_spacing", "must be > 0"},
        BadScene{"negative_knot_spacing",
                 scene_with("\"solver\": {\"controls\": {\"spline\": {\"knot_spacing\": -0.025}}}"),
                 "/solver/controls/spline/knot_spacing", "must be > 0"},
        BadScene{"unknown_controls_kind", scene_with("\"solver\": {\"controls\": {\"bezier\": {}}}"),
                 "/solver/controls/bezier", "unknown field"},
        BadScene{"zero_accuracy", scene_with("\"solver\": {\"accuracy\": 0}"), "/solver/accuracy", "must be > 0"},
        BadScene{"negative_accuracy", scene_with("\"solver\": {\"accuracy\": -1e-3}"), "/solver/accuracy",
                 "must be > 0"},
        BadScene{"zero_accuracy_levels", scene_with("\"solver\": {\"accuracy_levels\": 0}"),
                 "/solver/accuracy_levels", "at least 1 level"},
        BadScene{"fractional_accuracy_levels", scene_with("\"solver\": {\"accuracy_levels\": 2.5}"),
                 "/solver/accuracy_levels", "integer"},
        BadScene{"zero_export_rate", scene_with("\"solver\": {\"export_rate\": 0}"), "/solver/export_rate",
                 "must be > 0"},
        BadScene{"keyframes_out_of_order",
                 scene_with("\"handles\": [{\"name\": \"g\", \"keyframes\": [{\"time\": 0, \"position\": [0, 0, 0]}, "
                            "{\"time\": 0, \"position\": [1, 0, 0]}]}]"),
                 "/handles/0/keyframes/1/time", "increase strictly"}),
    [](const auto& info) { return info.param.name; });

TEST(Scene, IpoptOptionsKeepTheirTextAndTheirField) {
  const std::string path = write_temp(
      "ipopt.json",
      scene_with("\"solver\": {\"ipopt\": {\"comment\": \"a note\", \"tol\": 1e-9, \"max_iter\": 50, "
                 "\"hessian_approximation\": \"limited-memory\", \"accept_every_trial_step\": true}}"));
  const SceneSpec s = read_scene(path);
  ASSERT_EQ(s.solver.ipopt.size(), 4u);  // the comment is a note, not an option
  auto find = [&](const std::string& name) {
    for (const SolverOptionSpec& o : s.solver.ipopt)
      if (o.name == name) return o;
    return SolverOptionSpec{};
  };
  EXPECT_DOUBLE_EQ(std::stod(find("tol").value), 1e-9);
  EXPECT_EQ(find("tol").field, "/solver/ipopt/tol");
  EXPECT_EQ(find("max_iter").value, "50");
  EXPECT_EQ(find("hessian_approximation").value, "limited-memory");
  EXPECT_EQ(find("accept_every_trial_step").value, "yes");
  EXPECT_EQ(s.solver.ipopt_proximal, 0.0);  // off unless given
  const std::string with_proximal = write_temp("ipopt_proximal.json", scene_with("\"solver\": {\"ipopt_proximal\": 1.5}"));
  EXPECT_EQ(read_scene(with_proximal).solver.ipopt_proximal, 1.5);
  EXPECT_FALSE(s.solver.ipopt_exact_hessian);  // Gauss–Newton unless given
  const std::string with_full = write_temp("ipopt_hessian.json", scene_with("\"solver\": {\"ipopt_hessian\": \"full\"}"));
  EXPECT_TRUE(read_scene(with_full).solver.ipopt_exact_hessian);
  EXPECT_FALSE(s.solver.max_iterations.has_value());
  const std::string with_cap = write_temp("max_iterations.json", scene_with("\"solver\": {\"max_iterations\": 400}"));
  EXPECT_EQ(read_scene(with_cap).solver.max_iterations, 400);
}

TEST(Scene, DampingReachesTheStepModelsStencil) {
  const Scene plain = load_scene(write_temp("undamped.json", scene_with("\"integrator\": {\"time_step\": 0.01}")));
  const Scene damped =
      load_scene(write_temp("damped.json", scene_with("\"integrator\": {\"time_step\": 0.01, \"damping\": 3}")));
  EXPECT_EQ(plain.model->scheme().damping, 0.0);
  EXPECT_EQ(damped.model->scheme().damping, 3.0);
  const BdfScheme expected = BdfScheme::bdf2().with_damping(3.0, 0.01);
  for (size_t j = 0; j < expected.c.size(); ++j) EXPECT_DOUBLE_EQ(damped.model->scheme().c[j], expected.c[j]);
  EXPECT_DOUBLE_EQ(damped.model->scheme().c[0], 2.0 + 1.5 * 3.0 * 0.01);
}

TEST(Scene, NewtonSectionReachesTheStepModelAndBadValuesAreNamed) {
  const Scene s = load_scene(write_temp("newton.json", scene_with("\"newton\": {\"branch_selection_depth\": 0}")));
  EXPECT_EQ(s.model->options().branch_selection_depth, 0);
  EXPECT_EQ(load_scene(write_temp("default.json", scene_with(""))).model->options().branch_selection_depth,
            NewtonOptions{}.branch_selection_depth);
  const std::string deep = error_of(scene_with("\"newton\": {\"branch_selection_depth\": 9}"));
  EXPECT_NE(deep.find("/newton/branch_selection_depth"), std::string::npos) << deep;
  EXPECT_NE(deep.find("9"), std::string::npos) << deep;
  const std::string text = error_of(scene_with("\"newton\": {\"branch_selection_depth\": \"deep\"}"));
  EXPECT_NE(text.find("/newton/branch_selection_depth"), std::string::npos) << text;
  const Scene chord = load_scene(write_temp("chord.json", scene_with("\"newton\": {\"chord_contraction\": 0.5}")));
  EXPECT_EQ(chord.model->options().chord_contraction, 0.5);
  const std::string one = error_of(scene_with("\"newton\": {\"chord_contraction\": 1}"));
  EXPECT_NE(one.find("/newton/chord_contraction"), std::string::npos) << one;
}

TEST(Scene, AVariantExtendsItsBaseByAMergePatch) {
  const std::string base = write_temp("variant_base.json",
                                      scene_with("\"integrator\": {\"time_step\": 0.01, \"steps\": 7}, \"name\": \"base\""));
  const std::string variant = write_temp("variant.json", R"({"extends": "variant_base.json", "name": "variant",
      "object": {"material": {"strain_rate_viscosity": 50}}, "integrator": {"steps": 9}})");
  const SceneSpec b = read_scene(base), v = read_scene(variant);
  EXPECT_EQ(v.name, "variant");
  EXPECT_EQ(v.steps, 9);
  EXPECT_EQ(v.time_step, b.time_step);  // untouched keys of a merged object stay
  EXPECT_EQ(v.object.shear_modulus, b.object.shear_modulus);
  EXPECT_EQ(b.object.strain_rate_viscosity, 0.0);
  EXPECT_EQ(v.object.strain_rate_viscosity, 50.0);
  EXPECT_TRUE(load_scene(variant).model->has_strain_rate_damping());
  // A variant of a variant, and a cycle named.
  const std::string second = write_temp("variant2.json", R"({"extends": "variant.json", "integrator": {"steps": 11}})");
  EXPECT_EQ(read_scene(second).steps, 11);
  EXPECT_EQ(read_scene(second).object.strain_rate_viscosity, 50.0);
  write_temp("cycle_a.json", R"({"extends": "cycle_b.json"})");
  const std::string b_path = write_temp("cycle_b.json", R"({"extends": "cycle_a.json"})");
  try {
    read_scene(b_path);
    ADD_FAILURE() << "a cycle loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/extends"), std::string::npos) << e.what();
  }
}

TEST(Scene, MissingSceneFileIsAnError) {
  try {
    load_scene("/nonexistent/scene.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scene.json");
  }
}

}  // namespace
}  // namespace fling
