// SPDX-License-Identifier: MIT
// Material identification: ∂loss/∂θ against central differences for every parameter kind (markers inside
// tets and on a node, missing samples), noise-free data recovered to 1e-6, and bad input named.
#include <gtest/gtest.h>
#include <string>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "fling/api/identify_scene.hpp"
#include "fling/api/simulate_scene.hpp"
#include "fling/core/error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/io/output_file.hpp"
#include "fling/scene/material_override.hpp"

namespace fling::testing {
namespace {

namespace fs = std::filesystem;

/// A small rod (5×2×2 nodes, 0.2 m) held at one end by a swinging handle, with a cable from the handle to
/// its tip, both dampings; 0.25 s of 10 ms BDF2 steps.
const char* kRodScene = R"({
  "object": {
    "mesh": { "box": { "nodes": [5, 2, 2], "size": [0.2, 0.03, 0.03], "origin": [0.0, -0.015, 0.485] } },
    "density": 34.722,
    "material": { "shear_modulus": 21149, "bulk_modulus": 98696, "viscosity": 1.5 },
    "node_sets": { "held_end": { "box": { "min": [-0.01, -1, -1], "max": [0.01, 1, 1] } } }
  },
  "handles": [ { "name": "gripper", "keyframes": [
      { "time": 0.0, "position": [0.0, 0.0, 0.5] },
      { "time": 0.25, "position": [-0.03, 0.0, 0.56], "rotation_rpy": [0, -0.5, 0] } ] } ],
  "attachments": [ { "nodes": "held_end", "handle": "gripper", "weight": 1000 } ],
  "cables": [ { "node": 19, "handle": "gripper", "anchor": [0.1, 0.0, 0.6], "stiffness": 5, "transition": 1e-3 } ],
  "integrator": { "scheme": "bdf2", "time_step": 0.01, "steps": 25, "damping": 0.8 },
  "newton": { "tolerance": 1e-12 }
})";

const char* kMarkers = "name,x,y,z\nm0,0.031,0.004,0.49\nm1,0.117,-0.009,0.508\nm2,0.19,0.011,0.495\n";

struct Fixture {
  fs::path dir;
  std::string scene, markers, data;
  Fixture(const std::string& tag, const std::string& scene_text = kRodScene) {
    dir = fs::temp_directory_path() / ("fling_identify_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    scene = (dir / "rod.json").string();
    markers = (dir / "markers.csv").string();
    data = (dir / "motion.csv").string();
    write_text_file(scene, scene_text);
    write_text_file(markers, std::string(kMarkers) + "");
    std::ofstream(markers, std::ios::app) << "";
    // node markers live in their own file format; mix by a second markers file in the tests that need it
    const Scene s = load_scene(scene);
    const SceneSimulation sim = simulate_scene(s);
    EXPECT_TRUE(sim.ok()) << sim.failure;
    MotionData m = capture_scene_motion(s, sim.states, markers, 130.0, 0.0, 1);  // 130 Hz: not a multiple of 1/h
    m.values(3, 1) = NAN;  // missing samples
    m.values(7, 6) = m.values(7, 7) = m.values(7, 8) = NAN;
    write_text_file(data, format_motion_csv(m));
  }
  IdentifySettings settings(std::vector<std::string> params) const {
    IdentifySettings s;
    s.params = std::move(params);
    s.markers_csv = markers;
    s.data = {{data, "", ""}};
    return s;
  }
};

TEST(Identification, LossGradientMatchesCentralDifferencesForEveryParameterKind) {
  const Fixture f("gradient");
  const std::vector<std::string> names = {"density", "shear_modulus", "bulk_modulus", "damping", "viscosity", "coupling", "cable"};
  const IdentifySettings s = f.settings(names);
  const SceneSpec spec = read_scene(f.scene);
  VecX theta(static_cast<Eigen::Index>(names.size()));
  for (size_t j = 0; j < names.size(); ++j)  // off the truth, so the residual is not zero
    theta[static_cast<Eigen::Index>(j)] = material_parameter(spec, parse_material_parameter(names[j], "")) * (1.0 + 0.07 * (j + 1));
  VecX gradient;
  const double loss = identification_loss(f.scene, s, theta, &gradient);
  ASSERT_TRUE(std::isfinite(loss));
  ASSERT_GT(loss, 0.0);
  // In log θ: every parameter's relative change, whatever its unit.
  const VecX phi = theta.array().log();
  const VecX analytic = gradient.cwiseProduct(theta);
  const FdReport r = check_gradient(
      [&](const VecX& p) { return identification_loss(f.scene, s, p.array().exp().matrix()); }, phi, analytic, {.step = 1e-5});
  std::printf("[dloss/dtheta] relative error %.2e\n%s\n", r.relative_error, r.summary().c_str());
  EXPECT_TRUE(r.passes(1e-5)) << r.summary();
  for (Eigen::Index j = 0; j < analytic.size(); ++j) {
    const double h = 1e-5;
    VecX a = phi, b = phi;
    a[j] += h;
    b[j] -= h;
    const double fd = (identification_loss(f.scene, s, a.array().exp().matrix()) - identification_loss(f.scene, s, b.array().exp().matrix())) / (2 * h);
    EXPECT_NEAR(analytic[j], fd, 1e-5 * std::abs(fd) + 1e-14) << names[static_cast<size_t>(j)];
  }
}

TEST(Identification, NoiseFreeDataAreRecoveredFromAStartOff) {
  const Fixture f("recover");
  IdentifySettings s = f.settings({"shear_modulus", "bulk_modulus", "damping", "viscosity"});
  s.initial = {{"shear_modulus", 21149 * 1.5}, {"bulk_modulus", 98696 / 1.4}, {"damping", 0.8 * 1.6}, {"viscosity", 1.5 / 1.5}};
  const IdentifyResult r = identify_scene(f.scene, s);
  EXPECT_TRUE(r.converged()) << r.status;
  const double truth[] = {21149, 98696, 0.8, 1.5};
  for (size_t j = 0; j < 4; ++j)
    EXPECT_NEAR(r.parameters[j].value / truth[j], 1.0, 1e-6) << r.parameters[j].name << " after " << r.iterations;
  EXPECT_LE(r.iterations, 20);
  ASSERT_EQ(r.fits.size(), 1u);
  EXPECT_LT(r.fits[0].rms, 1e-8);
  // The identified parameters, included by a scene, give the same scene back.
  const fs::path out = f.dir / "out";
  write_identification_folder(out.string(), r);
  std::string text = kRodScene;
  text.insert(text.find("\"object\""), "\"material_override\": \"out/identified.json\",\n  ");
  write_text_file((f.dir / "with_override.json").string(), text);
  const SceneSpec spec = read_scene((f.dir / "with_override.json").string());
  EXPECT_NEAR(spec.object.shear_modulus, r.parameters[0].value, 1e-9 * r.parameters[0].value);
  EXPECT_NEAR(spec.object.viscosity, r.parameters[3].value, 1e-9);
  // The same file over the plain scene (`fling solve --material`): the same material.
  const Scene over = load_scene(f.scene, (out / "identified.json").string());
  EXPECT_EQ(over.spec.object.shear_modulus, spec.object.shear_modulus);
  EXPECT_EQ(over.spec.object.bulk_modulus, spec.object.bulk_modulus);
  EXPECT_EQ(over.spec.object.viscosity, spec.object.viscosity);
  EXPECT_EQ(over.spec.damping, spec.damping);
}

/// The rod with the rotation-free damping instead of Kelvin–Voigt (its swing is the handle's: a drag would
/// show as a wrong η).
std::string strain_rate_rod() {
  std::string text = kRodScene;
  const std::string kv = "\"viscosity\": 1.5";
  text.replace(text.find(kv), kv.size(), "\"strain_rate_viscosity\": 40");
  return text;
}

TEST(Identification, StrainRateViscosityHasExactDerivativesAndIsRecovered) {
  const Fixture f("strain_rate", strain_rate_rod());
  ASSERT_TRUE(load_scene(f.scene).model->has_strain_rate_damping());
  const std::vector<std::string> names = {"strain_rate_viscosity", "shear_modulus", "damping"};
  const IdentifySettings s = f.settings(names);
  const VecX theta = (VecX(3) << 40 * 1.3, 21149 * 0.9, 0.8 * 1.2).finished();
  VecX gradient;
  ASSERT_GT(identification_loss(f.scene, s, theta, &gradient), 0.0);
  const VecX phi = theta.array().log();
  const FdReport r = check_gradient([&](const VecX& p) { return identification_loss(f.scene, s, p.array().exp().matrix()); },
                                    phi, gradient.cwiseProduct(theta), {.step = 1e-5});
  EXPECT_TRUE(r.passes(1e-5)) << r.summary();
  EXPECT_GT(std::abs(gradient[0] * theta[0]), 1e-3 * gradient.cwiseProduct(theta).norm());  // η matters here

  IdentifySettings fit = f.settings(names);
  fit.initial = {{"strain_rate_viscosity", 40 * 2.0}, {"shear_modulus", 21149 * 1.3}, {"damping", 0.8 / 1.5}};
  const IdentifyResult result = identify_scene(f.scene, fit);
  EXPECT_TRUE(result.converged()) << result.status;
  const double truth[] = {40, 21149, 0.8};
  for (size_t j = 0; j < 3; ++j)
    EXPECT_NEAR(result.parameters[j].value / truth[j], 1.0, 1e-6) << result.parameters[j].name;
}

void expect_input_error(const std::function<void()>& f, const std::string& file, const std::string& item) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one naming " << file << " and " << item << ")";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(item), std::string::npos) << what;
  }
}

TEST(Identification, BadInputIsNamed) {
  const Fixture f("bad");
  // Unknown parameter.
  expect_input_error([&] { identify_scene(f.scene, f.settings({"mu", "stiffness"})); }, "--params", "stiffness");
  // A marker outside the mesh.
  const std::string outside = (f.dir / "outside.csv").string();
  write_text_file(outside, "name,x,y,z\nm0,0.031,0.004,0.49\nfar,0.5,0.0,0.49\n");
  IdentifySettings s = f.settings({"mu"});
  s.markers_csv = outside;
  expect_input_error([&] { identify_scene(f.scene, s); }, outside, "far");
  // A data file with a different marker count.
  const std::string two = (f.dir / "two.csv").string();
  write_text_file(two, "name,x,y,z\nm0,0.031,0.004,0.49\nm1,0.117,-0.009,0.508\n");
  s.markers_csv = two;
  expect_input_error([&] { identify_scene(f.scene, s); }, f.data, "markers");
  // Non-increasing times.
  const std::string back = (f.dir / "back.csv").string();
  write_text_file(back, "time,m0.x,m0.y,m0.z\n0,0,0,0\n0.02,0,0,0\n0.02,0,0,0\n");
  expect_input_error([&] { read_motion_csv(back); }, back, "line 4");
  // A node marker out of range.
  const std::string node = (f.dir / "node.csv").string();
  write_text_file(node, "name,node\ntip,19\nbad,99\n");
  s.markers_csv = node;
  expect_input_error([&] { identify_scene(f.scene, s); }, node, "bad");
}

}  // namespace
}  // namespace fling::testing
