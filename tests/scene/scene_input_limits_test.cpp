// SPDX-License-Identifier: MIT
// Scene input that used to crash, hang, allocate without bound or pass silently (issue #24), each now a clear
// InputError naming the file, the field and the value: deep nesting, duplicate keys, numbers beyond double
// range, integers beyond int, huge step counts and boxes, special files, controls outside the joint limits.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "fling/core/error.hpp"
#include "fling/core/limits.hpp"
#include "fling/mesh/box_mesh.hpp"
#include "fling/scene/scene.hpp"
#include "fling/scene/scene_spec.hpp"
#include "support/mesh_checks.hpp"
#include "support/timing.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::input_error_of;
using testing::TempDir;
using testing::cpu_seconds;
using testing::time_bound;

const std::string kScenes = std::string(FLING_SOURCE_DIR) + "/scenes/";

/// A small box scene with `integrator` and `extra` keys.
std::string box_scene(const std::string& nodes = "[3, 2, 2]", const std::string& integrator = "",
                      const std::string& extra = "") {
  return R"({"object": {"mesh": {"box": {"nodes": )" + nodes + R"(, "size": [0.2, 0.1, 0.1]}}, "density": 100,
  "material": {"shear_modulus": 1e4, "bulk_modulus": 1e5}},
  "initial_state": "rest")" + (integrator.empty() ? "" : ",\n  \"integrator\": " + integrator) + extra + "\n}";
}

std::optional<InputError> scene_error(const std::string& text) {
  return input_error_of([&] { read_scene_text(text, "s.json", "."); });
}

/// Whether `text` reads without error (the message of the error otherwise).
::testing::AssertionResult reads(const std::string& text) {
  try {
    read_scene_text(text, "s.json", ".");
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << e.what();
  }
  return ::testing::AssertionSuccess();
}

TEST(SceneInputLimits, JsonNested100kDeepIsAnErrorNotAStackOverflow) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const auto e = scene_error(box_scene("[3, 2, 2]", "", ",\n  \"_note\": " + deep));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), "s.json");
  EXPECT_TRUE(contains(e->what(), "JSON nested more than 100 levels deep (line 4)"));
  EXPECT_LT(e->field().size(), 90u);  // the pointer is shortened
  // The whole document being deep, too, and objects as well as arrays.
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  EXPECT_TRUE(scene_error(objects + "1" + std::string(100000, '}')));
  // 100 levels are allowed: the limit is on depth, not on what the scene needs.
  const std::string ok = std::string(98, '[') + std::string(98, ']');
  EXPECT_TRUE(reads(box_scene("[3, 2, 2]", "", ",\n  \"_note\": " + ok)));
}

TEST(SceneInputLimits, DuplicateKeysAreNamedWithTheirLines) {
  const auto e = scene_error(box_scene("[3, 2, 2]", "{\"steps\": 10,\n \"steps\": 20}"));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->field(), "/integrator/steps");
  EXPECT_TRUE(contains(e->what(), "duplicate key \"steps\" on line 5, first on line 4"));
  // The same key spelled with an escape is the same key.
  EXPECT_TRUE(scene_error(box_scene("[3, 2, 2]", "{\"steps\": 10, \"st\\u0065ps\": 20}")));
  // The same key in two different objects is fine.
  EXPECT_TRUE(reads(box_scene("[3, 2, 2]", "{\"steps\": 10}", ", \"newton\": {\"max_iterations\": 5}")));
  // Keys in comments are not keys.
  EXPECT_TRUE(reads(box_scene("[3, 2, 2]", "{\"steps\": 10 /* \"steps\": 2 */}")));
  EXPECT_TRUE(reads(box_scene("[3, 2, 2]", "{\"steps\": 10 // \"steps\": 2\n}")));
}

TEST(SceneInputLimits, NumberBeyondDoubleRangeNamesFileFieldAndLine) {
  const auto e = scene_error(box_scene("[3, 2, 2]", "{\n \"time_step\": 1e400}"));
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "s.json: /integrator/time_step = 1e400: number beyond the range of a double"));
  EXPECT_TRUE(contains(e->what(), "(line 5)"));
  EXPECT_TRUE(scene_error(box_scene("[3, 2, 2]", "{\"time_step\": -1e400}")));
  // Underflow is a number (0), as the parser reads it; the reader then says what is wrong with it.
  const auto tiny = scene_error(box_scene("[3, 2, 2]", "{\"time_step\": 1e-400}"));
  ASSERT_TRUE(tiny);
  EXPECT_TRUE(contains(tiny->what(), "must be positive"));
}

TEST(SceneInputLimits, IntegersBeyondIntAreErrorsNotTruncated) {
  const auto e = scene_error(box_scene("[3, 2, 2]", "{\"steps\": 4294967337}"));  // 2^32 + 41: truncates to 41
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "/integrator/steps = 4294967337: integer out of range"));
  EXPECT_TRUE(scene_error(box_scene("[4294967299, 2, 2]")));
  EXPECT_TRUE(scene_error(box_scene("[3, 2, 2]", "", ", \"cables\": [{\"node\": -9223372036854775808, \"handle\": "
                                                     "\"h\", \"anchor\": [0, 0, 0]}]")));
}

TEST(SceneInputLimits, HugeStepCountIsASizeErrorAtOnce) {
  const double start = cpu_seconds();
  const auto e = scene_error(box_scene("[3, 2, 2]", "{\"steps\": 1000000000}"));
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "/integrator/steps = 1000000000: the number of steps is 1000000000, more than"));
  // Steps set in code (fling simulate --steps) are checked by build_scene: the whole trajectory must fit an
  // int index (the optimizers' stacked X) and the memory.
  TempDir tmp;
  SceneSpec spec = read_scene(tmp.write("s.json", box_scene()));
  spec.steps = 100000000;
  spec.object.box->nodes = {100, 100, 10};
  const auto index = input_error_of([&] { build_scene(spec); });
  ASSERT_TRUE(index);
  EXPECT_TRUE(contains(index->what(), "/integrator/steps = 100000000: the size of the whole trajectory (3 x 100000 "
                                      "nodes x 100000000 steps + 1) is 30000000300000"));
  if (physical_memory_bytes() < std::int64_t{40} << 30) {  // 7000 steps of 1e5 nodes fit the ints, need ~51 GB
    spec.steps = 7000;
    const auto memory = input_error_of([&] { build_scene(spec); });
    ASSERT_TRUE(memory);
    EXPECT_TRUE(contains(memory->what(), "/integrator/steps = 7000: a trajectory of 7000 steps of 100000 nodes "
                                         "needs about"));
  }
  EXPECT_LT(cpu_seconds() - start, time_bound(5.0));
}

TEST(SceneInputLimits, HugeBoxesAreSizeErrorsNotOverflowOrBadAlloc) {
  const double start = cpu_seconds();
  const auto cube = scene_error(box_scene("[1000, 1000, 1000]"));  // 1e9 nodes: 3e9 dofs overflow an int
  ASSERT_TRUE(cube);
  EXPECT_TRUE(contains(cube->what(), "/object/mesh/box/nodes = [1000,1000,1000]: the number of nodes is 1000000000"));
  const auto overflow = scene_error(box_scene("[2000, 2000, 2000]"));  // 8e9 nodes: the product overflows an int
  ASSERT_TRUE(overflow);
  EXPECT_TRUE(contains(overflow->what(), "the number of nodes is 8000000000"));
  const auto memory = scene_error(box_scene("[150, 150, 150]"));  // fits the ints, not the memory
  ASSERT_TRUE(memory);
  EXPECT_TRUE(contains(memory->what(), "a box mesh of 3375000 nodes needs about"));
  // box_mesh itself, called from code.
  const auto direct = input_error_of([] { box_mesh(1 << 20, 1 << 20, 4, Vec3::Ones()); });
  ASSERT_TRUE(direct);
  EXPECT_TRUE(contains(direct->what(), "the number of nodes is 4398046511104"));
  EXPECT_LT(cpu_seconds() - start, time_bound(5.0));
}

TEST(SceneInputLimits, InvalidUtf8InAShownValueIsReplacedNotAnInternalError) {
  const auto e = scene_error("{\"object\": \"\xff\xfe\"}");
  ASSERT_TRUE(e);  // the parser rejects invalid UTF-8 in a string
  const auto value = scene_error("{\"object\": {\"point_mass\": {\"mass\": 1, \"position\": [0, 0, 0]}}, \"x\": 1}");
  ASSERT_TRUE(value);
  EXPECT_TRUE(contains(value->what(), "/x = 1: unknown field"));
}

TEST(SceneInputLimits, SpecialFilesAreRefusedWithTheirNames) {
  TempDir tmp;
  std::filesystem::create_symlink("/dev/zero", tmp.path("zero.json"));
  const auto zero = input_error_of([&] { read_scene(tmp.path("zero.json")); });
  ASSERT_TRUE(zero);
  EXPECT_TRUE(contains(zero->what(), "zero.json: the scene file is a character device"));
  std::filesystem::create_directories(tmp.path("dir.json"));
  const auto dir = input_error_of([&] { read_scene(tmp.path("dir.json")); });
  ASSERT_TRUE(dir);
  EXPECT_TRUE(contains(dir->what(), "dir.json: the scene file is a directory"));
  std::filesystem::create_symlink(tmp.path("b.json"), tmp.path("a.json"));
  std::filesystem::create_symlink(tmp.path("a.json"), tmp.path("b.json"));
  const auto loop = input_error_of([&] { read_scene(tmp.path("a.json")); });
  ASSERT_TRUE(loop);
  EXPECT_TRUE(contains(loop->what(), "a.json: cannot open file: too many levels of symbolic links"));
  // A mesh file, a URDF or a controls CSV that is a special file or a loop: named with the scene's field.
  const std::string mesh_scene = R"({"object": {"mesh": {"file": "zero.msh"}, "density": 1,
    "material": {"shear_modulus": 1, "bulk_modulus": 1}}, "initial_state": "rest"})";
  std::filesystem::create_symlink("/dev/zero", tmp.path("zero.msh"));
  const auto mesh = input_error_of([&] { load_scene(tmp.write("m.json", mesh_scene)); });
  ASSERT_TRUE(mesh);
  EXPECT_TRUE(contains(mesh->what(), "m.json: /object/mesh/file = zero.msh: mesh file is a character device"));
  std::filesystem::create_symlink(tmp.path("l2.msh"), tmp.path("l1.msh"));
  std::filesystem::create_symlink(tmp.path("l1.msh"), tmp.path("l2.msh"));
  std::string loop_scene = mesh_scene;
  loop_scene.replace(loop_scene.find("zero.msh"), 8, "l1.msh");
  const auto mesh_loop = input_error_of([&] { load_scene(tmp.write("l.json", loop_scene)); });
  ASSERT_TRUE(mesh_loop);
  EXPECT_TRUE(contains(mesh_loop->what(), "/object/mesh/file = l1.msh: mesh file is in a symlink loop"));
}

TEST(SceneInputLimits, ControlsOutsideTheJointLimitsNameJointStepAndLimit) {
  const Scene scene = load_scene(kScenes + "yumi_rod_wave.json");
  TempDir tmp;
  // yumi_joint_1_l is limited to ±2.9409 rad; the plan swings it to 3.2 rad by t = 1 s.
  const std::string csv = tmp.write("far.csv",
                                    "time,yumi_joint_1_l,yumi_joint_2_l,yumi_joint_7_l,yumi_joint_3_l,yumi_joint_4_l,"
                                    "yumi_joint_5_l,yumi_joint_6_l\n"
                                    "0,0,-2.268928027593,2.356194490192,0.523598775598,0,0.698131700798,0\n"
                                    "1,3.2,-2.268928027593,2.356194490192,0.523598775598,0,0.698131700798,0\n");
  bool held = false;
  const auto e = input_error_of([&] { scene_controls(scene, csv, held); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), csv);
  EXPECT_EQ(e->field(), "yumi_joint_1_l at step 37");  // the first step past 2.9409 rad (3.2·37/40 = 2.96)
  EXPECT_TRUE(contains(e->what(), "outside the joint's position limits [-2.94088, 2.94088] of"));
  EXPECT_TRUE(contains(e->what(), "yumi.urdf (t = 0.925 s)"));
  // The scene's own plan is inside, and holding the initial configuration always is.
  EXPECT_EQ(scene_controls(scene, "", held).rows(), 40);
  EXPECT_FALSE(held);
}

}  // namespace
}  // namespace fling
