// SPDX-License-Identifier: MIT
// Input files are regular files of bounded size (issue #24): a directory, a device, a FIFO or a symlink loop
// is refused at once with the file's name, never read forever or reported as an internal error.
#include "fling/core/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "fling/core/limits.hpp"
#include "support/mesh_checks.hpp"
#include "support/timing.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::input_error_of;
using testing::TempDir;
using testing::cpu_seconds;
using testing::time_bound;

TEST(InputFile, ReadsARegularFileWhole) {
  TempDir tmp;
  const std::string text("a\0b\nc", 5);
  EXPECT_EQ(read_input_file(tmp.write("f.txt", text), "test file", 100), text);
  EXPECT_TRUE(is_regular_input_file(tmp.path("f.txt")));
  EXPECT_EQ(input_file_problem(tmp.path("f.txt")), "");
}

TEST(InputFile, MissingFileIsNamed) {
  TempDir tmp;
  const auto e = input_error_of([&] { read_input_file(tmp.path("none.json"), "scene file", 100); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), tmp.path("none.json"));
  EXPECT_TRUE(contains(e->what(), "no such scene file"));
  EXPECT_EQ(input_file_problem(tmp.path("none.json")), "not found");
}

TEST(InputFile, DirectoryIsRefusedWithItsName) {
  TempDir tmp;
  std::filesystem::create_directories(tmp.path("d.json"));
  const auto e = input_error_of([&] { read_input_file(tmp.path("d.json"), "scene file", 100); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), tmp.path("d.json") + ": the scene file is a directory, not a regular file"));
  EXPECT_FALSE(is_regular_input_file(tmp.path("d.json")));
}

TEST(InputFile, SymlinkToDevZeroIsRefusedAtOnce) {
  TempDir tmp;
  std::filesystem::create_symlink("/dev/zero", tmp.path("zero.json"));
  const double start = cpu_seconds();
  const auto e = input_error_of([&] { read_input_file(tmp.path("zero.json"), "scene file", kMaxTextInputBytes); });
  EXPECT_LT(cpu_seconds() - start, time_bound(1.0));
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "zero.json: the scene file is a character device, not a regular file"));
  EXPECT_TRUE(contains(input_file_problem(tmp.path("zero.json")), "character device"));
}

TEST(InputFile, FifoIsRefusedWithoutWaitingForAWriter) {
  TempDir tmp;
  ASSERT_EQ(::mkfifo(tmp.path("pipe.csv").c_str(), 0600), 0);
  const auto e = input_error_of([&] { read_input_file(tmp.path("pipe.csv"), "joint trajectory file", 100); });
  ASSERT_TRUE(e);
  EXPECT_TRUE(contains(e->what(), "FIFO"));
}

TEST(InputFile, SymlinkLoopIsNamed) {
  TempDir tmp;
  std::filesystem::create_symlink(tmp.path("b.json"), tmp.path("a.json"));
  std::filesystem::create_symlink(tmp.path("a.json"), tmp.path("b.json"));
  const auto e = input_error_of([&] { read_input_file(tmp.path("a.json"), "scene file", 100); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->file(), tmp.path("a.json"));
  EXPECT_TRUE(contains(e->what(), "symlink loop"));
  EXPECT_TRUE(contains(input_file_problem(tmp.path("a.json")), "symlink loop"));
  EXPECT_FALSE(is_regular_input_file(tmp.path("a.json")));  // no exception, unlike std::filesystem
}

TEST(InputFile, TooLargeIsRefusedBeforeReading) {
  TempDir tmp;
  const auto e = input_error_of([&] { read_input_file(tmp.write("big.csv", std::string(101, 'x')), "CSV", 100); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->value(), "101 bytes");
  EXPECT_TRUE(contains(e->what(), "larger than the 100 bytes"));
}

TEST(Limits, CountsAndMemoryNameTheField) {
  const auto count = input_error_of([] { check_count(kMaxNodes + 1, kMaxNodes, "f.json", "/x", "v", "the nodes"); });
  ASSERT_TRUE(count);
  EXPECT_TRUE(contains(count->what(), "f.json: /x = v: the nodes is 715827883, more than the 715827882"));
  EXPECT_TRUE(input_error_of([] { check_count(-1, 10, "f", "/x", "-1", "n"); }));
  check_count(10, 10, "f", "/x", "10", "n");
  const auto memory = input_error_of([] { check_memory(1e30, "f.json", "/y", "3", "a trajectory"); });
  ASSERT_TRUE(memory);
  EXPECT_TRUE(contains(memory->what(), "a trajectory needs about 1e+21 GB, more than this machine's"));
  check_memory(1e6, "f", "/y", "", "a little");
  EXPECT_GT(physical_memory_bytes(), 0);
}

}  // namespace
}  // namespace fling
