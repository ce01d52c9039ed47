// SPDX-License-Identifier: MIT
// The C3D reader against files of an independent writer (tests/support/c3d_writer.py, written from the C3D
// manual): every processor and sample format, analog channels skipped, invalid samples, units, LABELS2, more
// than 65535 frames; bad files refused with the file and the field named; no input but an InputError's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fling/core/error.hpp"
#include "fling/io/c3d_binary.hpp"
#include "fling/io/c3d_reader.hpp"
#include "fling/io/motion_file.hpp"
#include "support/input_error.hpp"

namespace fling::testing {
namespace {

namespace fs = std::filesystem;

/// A temporary folder for the writer's files, removed at exit.
struct CaseFolder {
  fs::path dir = fs::temp_directory_path() / ("fling_c3d_" + std::to_string(::getpid()));
  CaseFolder() { fs::create_directories(dir); }
  ~CaseFolder() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

const fs::path& case_folder() {
  static const CaseFolder folder;
  return folder.dir;
}

/// Runs the writer once for those of `names` not written yet (each with its CSV of intended values).
void write_cases(const std::vector<std::string>& names) {
  std::string missing;
  for (const std::string& name : names)
    if (!fs::exists(case_folder() / (name + ".c3d"))) missing += " " + name;
  if (missing.empty()) return;
  const std::string command = std::string(FLING_PYTHON3) + " " + FLING_SOURCE_DIR + "/tests/support/c3d_writer.py " +
                              case_folder().string() + missing;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

/// The writer's file of case `name`, written on first use.
std::string case_file(const std::string& name, const std::string& extension = ".c3d") {
  write_cases({name});
  return (case_folder() / (name + extension)).string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The writer's "# tolerance T" (m): 0 for float samples, half a scale step for int16 ones.
double tolerance_of(const std::string& csv) {
  std::ifstream in(csv);
  std::string hash, word;
  double t = -1;
  in >> hash >> word >> t;
  EXPECT_EQ(word, "tolerance") << csv;
  return t;
}

/// Reads case `name` and compares it with what the writer meant: names and times exactly, values within the
/// writer's tolerance (exactly for floats), NaN exactly where the writer marked a sample invalid.
MotionData expect_matches_writer(const std::string& name) {
  const std::string csv = case_file(name, ".csv");
  const MotionData want = read_motion_csv(csv);
  const double tolerance = tolerance_of(csv);
  const MotionData got = read_motion_c3d(case_file(name));
  EXPECT_EQ(got.file, case_file(name));
  EXPECT_EQ(got.marker_names, want.marker_names);
  EXPECT_EQ(got.times.size(), want.times.size());
  EXPECT_EQ(got.values.rows(), want.values.rows());
  EXPECT_EQ(got.values.cols(), want.values.cols());
  if (got.values.rows() != want.values.rows() || got.values.cols() != want.values.cols()) return got;
  int time_mismatches = 0, nan_mismatches = 0;
  double worst = 0;
  for (Eigen::Index r = 0; r < want.values.rows(); ++r) {
    time_mismatches += got.times[r] != want.times[r];
    for (Eigen::Index c = 0; c < want.values.cols(); ++c) {
      const double a = got.values(r, c), b = want.values(r, c);
      if (std::isnan(a) || std::isnan(b)) nan_mismatches += std::isnan(a) != std::isnan(b);
      else worst = std::max(worst, std::abs(a - b));
    }
  }
  EXPECT_EQ(time_mismatches, 0) << name;
  EXPECT_EQ(nan_mismatches, 0) << name;
  EXPECT_LE(worst, tolerance) << name;
  EXPECT_EQ(got.num_observed(), want.num_observed()) << name;
  return got;
}

TEST(C3dReader, IntelFloatIsReadExactly) {
  const MotionData d = expect_matches_writer("intel_float");
  EXPECT_EQ(d.num_markers(), 3);
  EXPECT_EQ(d.times.size(), 4);
  EXPECT_EQ(d.times[0], 0.0);  // the first stored frame is t = 0
  EXPECT_EQ(d.times[1], 1.0 / 100.0);
  EXPECT_TRUE(std::isnan(d.values(1, 6)) && std::isnan(d.values(1, 7)) && std::isnan(d.values(1, 8)));  // residual −1
  EXPECT_EQ(d.num_observed(), 3 * 3 * 4 - 3);
}

TEST(C3dReader, IntelInt16TimesScaleWithAnalogChannelsSkipped) { expect_matches_writer("intel_int"); }
TEST(C3dReader, DecFloatInCentimetresWithLockedParameters) { expect_matches_writer("dec_float"); }
TEST(C3dReader, DecInt16WithTenAnalogSamplesPerFrame) { expect_matches_writer("dec_int"); }
TEST(C3dReader, BigEndianFloatWithParametersBeforeTheirGroupsAndMixedCaseNames) { expect_matches_writer("mips_float"); }
TEST(C3dReader, BigEndianInt16) { expect_matches_writer("mips_int"); }

TEST(C3dReader, LabelsContinueInLabels2AndAnEmptyLabelIsNamedByItsIndex) {
  const MotionData d = expect_matches_writer("labels2");
  ASSERT_EQ(d.num_markers(), 260);
  EXPECT_EQ(d.marker_names[2], "M3");
  EXPECT_EQ(d.marker_names[254], "L254");
  EXPECT_EQ(d.marker_names[255], "L255");  // the first of POINT:LABELS2
  EXPECT_EQ(d.marker_names[259], "L259");
}

TEST(C3dReader, MoreThan65535FramesCountedFromTheTrialFields) {
  const MotionData d = expect_matches_writer("long_frames");
  EXPECT_EQ(d.times.size(), 70000);
}

TEST(C3dReader, MoreThan65535FramesFromPointLongFrames) {
  const MotionData d = expect_matches_writer("long_frames_float");
  EXPECT_EQ(d.times.size(), 65600);
}

TEST(C3dReader, HeaderWordsStandInForAbsentPointParameters) {  // no POINT:USED, RATE, SCALE, DATA_START, FRAMES
  const MotionData d = expect_matches_writer("header_words");
  EXPECT_EQ(d.num_markers(), 3);
}

TEST(C3dReader, DecFloatsDecodeTheManualsConstants) {
  EXPECT_EQ(dec_float_value(0x4080, 0x0000), 1.0);   // 0.5 × 2^1
  EXPECT_EQ(dec_float_value(0xC080, 0x0000), -1.0);
  EXPECT_EQ(dec_float_value(0x40C0, 0x0000), 1.5);
  EXPECT_EQ(dec_float_value(0x3ECC, 0xCCCD), static_cast<double>(0.1f));  // 0.1 rounded to 24 bits
  EXPECT_EQ(dec_float_value(0x0000, 0x1234), 0.0);   // exponent 0, sign clear: zero
  EXPECT_TRUE(std::isnan(dec_float_value(0x8000, 0x0000)));  // the reserved operand
}

TEST(C3dReader, BadFilesNameTheFileAndTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bad_wrong_key", "header/key"},
      {"bad_truncated", "POINT:FRAMES"},
      {"bad_truncated_header", "header"},
      {"bad_parameter_block", "header/parameter_block"},
      {"bad_processor", "parameters/processor"},
      {"bad_units", "POINT:UNITS = furlong"},
      {"bad_no_units", "POINT:UNITS"},
      {"bad_rate_zero", "POINT:RATE"},
      {"bad_rate_nan", "POINT:RATE"},
      {"bad_data_start", "POINT:DATA_START = 400"},
      {"bad_next_past_end", "parameters/TRIAL/next = 30000"},
      {"bad_next_loop", "parameters/RATE/next = -20"},
      {"bad_frames_huge", "POINT:FRAMES = 60000"},
      {"bad_dims_past_end", "parameters/JUNK/data"},
      {"bad_analog_rate", "ANALOG:RATE"},
      {"bad_sample_nan", "POINT data, frame 4, marker2.x"},
  };
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.first);
  write_cases(names);
  for (const auto& [name, field] : cases) {
    const std::string file = case_file(name);
    const std::string what = input_error_message([&] { read_motion_c3d(file); });
    EXPECT_NE(what.find(file + ": " + field), std::string::npos) << name << ": " << what;
  }
}

TEST(C3dReader, EveryTruncationAndEveryByteSetTo0xFFIsAnInputErrorOrARead) {
  const std::string good = bytes_of(case_file("intel_int"));
  ASSERT_GT(good.size(), 1024u);
  int refused = 0;
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::string_view cut = std::string_view(good).substr(0, n);
    const std::string what = input_error_message([&] { read_motion_c3d_bytes(cut, "cut.c3d"); });
    refused += !what.empty();
  }
  EXPECT_EQ(refused, static_cast<int>(good.size()));  // every proper prefix misses bytes the layout needs
  for (std::size_t k = 0; k < good.size(); ++k) {
    std::string bad = good;
    bad[k] = '\xff';
    try {
      read_motion_c3d_bytes(bad, "flipped.c3d");
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("flipped.c3d: "), std::string::npos) << e.what();
    }
  }
}

TEST(C3dReader, MotionFileDispatchesOnTheExtension) {
  const MotionData c3d = read_motion_file(case_file("intel_float"));
  EXPECT_EQ(c3d.num_markers(), 3);
  const MotionData csv = read_motion_file(case_file("intel_float", ".csv"));
  EXPECT_EQ(csv.marker_names, c3d.marker_names);
  const fs::path upper = fs::path(case_file("intel_float")).replace_extension(".C3D");
  fs::copy_file(case_file("intel_float"), upper, fs::copy_options::overwrite_existing);
  EXPECT_EQ(read_motion_file(upper.string()).num_markers(), 3);
  const std::string trc = (fs::path(case_file("intel_float")).parent_path() / "motion.trc").string();
  const std::string what = input_error_message([&] { read_motion_file(trc); });
  EXPECT_NE(what.find(trc + ": extension = .trc"), std::string::npos) << what;
}

}  // namespace
}  // namespace fling::testing
