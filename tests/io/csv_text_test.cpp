// SPDX-License-Identifier: MIT
// The CSV pieces every reader shares (io/csv_text.hpp), and the readers of markers and captured motion
// reading their files as safely as the other inputs.
#include "fling/io/csv_text.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "fling/ident/markers.hpp"
#include "fling/ident/motion_data.hpp"
#include "fling/io/output_file.hpp"
#include "support/mesh_checks.hpp"
#include "support/timing.hpp"

namespace fling {
namespace {

using testing::contains;
using testing::cpu_seconds;
using testing::input_error_of;
using testing::TempDir;
using testing::time_bound;

TEST(CsvText, LinesSkipBlanksCommentsAndTheByteOrderMarkAndKeepTheirNumbers) {
  const std::string text = "\xEF\xBB\xBFtime,a\r\n\n# a comment\n  0, 1 \r\n\t\n0.5,2";
  const std::vector<CsvLine> lines = csv_lines(text);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].text, "time,a");
  EXPECT_EQ(lines[0].number, 1);
  EXPECT_EQ(lines[1].text, "0, 1");
  EXPECT_EQ(lines[1].number, 4);
  EXPECT_EQ(lines[2].text, "0.5,2");  // no newline at the end
  EXPECT_EQ(lines[2].number, 6);
  EXPECT_TRUE(csv_lines("").empty());
  EXPECT_TRUE(csv_lines("\n \n#x\n").empty());
}

TEST(CsvText, FieldsAreTrimmedAndATrailingCommaGivesAnEmptyOne) {
  EXPECT_EQ(csv_fields(" a ,b,\tc"), (std::vector<std::string_view>{"a", "b", "c"}));
  EXPECT_EQ(csv_fields("a,b,"), (std::vector<std::string_view>{"a", "b", ""}));
  EXPECT_EQ(csv_fields(""), (std::vector<std::string_view>{""}));
  EXPECT_EQ(csv_fields(",,"), (std::vector<std::string_view>{"", "", ""}));
}

TEST(CsvText, FiniteNumbersOnly) {
  EXPECT_EQ(finite_number("1.5"), 1.5);
  EXPECT_EQ(finite_number("+2e-3"), 2e-3);
  EXPECT_EQ(finite_number("-0.25"), -0.25);
  for (const char* bad : {"", "+", "x", "1.5x", "1 2", "inf", "-inf", "nan", "1e999", "0x10"})
    EXPECT_FALSE(finite_number(bad).has_value()) << bad;
}

TEST(CsvText, MarkersAndMotionFromADeviceOrADirectoryAreRefusedAtOnceWithTheirNames) {
  // These two readers used std::getline on whatever the path opened: /dev/zero grew one line until the
  // allocation failed (`fling control --markers /dev/zero`: "internal error: std::bad_alloc").
  TempDir tmp;
  std::filesystem::create_symlink("/dev/zero", tmp.path("zero.csv"));
  std::filesystem::create_directories(tmp.path("folder.csv"));
  ASSERT_EQ(::mkfifo(tmp.path("pipe.csv").c_str(), 0600), 0);
  for (const std::string name : {"zero.csv", "folder.csv", "pipe.csv"}) {
    const std::string path = tmp.path(name);
    const double start = cpu_seconds();
    const auto markers = input_error_of([&] { read_markers_csv(path); });
    const auto motion = input_error_of([&] { read_motion_csv(path); });
    EXPECT_LT(cpu_seconds() - start, time_bound(1.0)) << name;
    ASSERT_TRUE(markers) << name;
    ASSERT_TRUE(motion) << name;
    EXPECT_TRUE(contains(markers->what(), path + ": the markers file is")) << markers->what();
    EXPECT_TRUE(contains(motion->what(), path + ": the motion file is")) << motion->what();
  }
}

TEST(CsvText, MarkersAndMotionNameTheLineOfABadValue) {
  TempDir tmp;
  const std::string markers = tmp.path("markers.csv"), motion = tmp.path("motion.csv");
  write_text_file(markers, "# markers\nname,x,y,z\n\nm0,0,0,0\nm1,0,1e999,0\n");
  const auto m = input_error_of([&] { read_markers_csv(markers); });
  ASSERT_TRUE(m);
  EXPECT_TRUE(contains(m->what(), "line 5 (m1)")) << m->what();
  EXPECT_TRUE(contains(m->what(), "expected a finite number")) << m->what();
  write_text_file(motion, "time,m0.x,m0.y,m0.z\n0,0,0,0\n0.01,0,,0\n0.02,0,nan,0\n");
  const auto d = input_error_of([&] { read_motion_csv(motion); });
  ASSERT_TRUE(d);
  EXPECT_TRUE(contains(d->what(), "line 4, column m0.y")) << d->what();
  write_text_file(motion, "time,m0.x,m0.y,m0.z\n0,0,0,0\n0.01,0,,0\n");
  const MotionData ok = read_motion_csv(motion);
  EXPECT_EQ(ok.num_observed(), 5);  // an empty cell is a marker not seen
}

}  // namespace
}  // namespace fling
