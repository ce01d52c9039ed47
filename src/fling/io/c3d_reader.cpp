// SPDX-License-Identifier: MIT
#include "fling/io/c3d_reader.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/core/limits.hpp"
#include "fling/io/c3d_parameters.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {
namespace {

/// The 512-byte header's words used here, by their byte offsets (words are 1-based in the C3D manual:
/// word n is at byte 2(n − 1)).
constexpr std::uint64_t kHeaderBytes = 512;
constexpr std::uint64_t kHeaderPoints = 2, kHeaderAnalog = 4, kHeaderFirstFrame = 6, kHeaderLastFrame = 8;
constexpr std::uint64_t kHeaderScale = 12, kHeaderDataStart = 16, kHeaderRate = 20;
constexpr std::uint8_t kKey = 0x50;

/// How the frames of the data section are laid out, from the parameters (the header's copies where a
/// parameter is absent).
struct C3dLayout {
  std::int64_t points = 0;
  std::int64_t analog_per_frame = 0;  ///< analog values after the points of each frame (channels × samples)
  std::int64_t frames = 0;
  std::string frames_field;           ///< where the count came from, for messages
  double rate = 0;                    ///< frames per second
  double scale = 0;                   ///< POINT:SCALE: < 0 float samples, > 0 int16 samples × scale
  double metres = 0;                  ///< metres per unit of POINT:UNITS
  std::uint64_t data_offset = 0;      ///< byte of the first frame
  bool floats() const { return scale < 0; }
  std::int64_t word_bytes() const { return floats() ? 4 : 2; }
};

/// The frame count and where it came from. POINT:FRAMES is one int16 word: files of more than 65535 frames
/// hold 65535 there (or −1) and the count in POINT:LONG_FRAMES (a float) or TRIAL:ACTUAL_START_FIELD/END_FIELD
/// (two words each, low first); without POINT:FRAMES, the header's first and last frame.
std::pair<std::int64_t, std::string> frame_count(const C3dBytes& b, const C3dParameters& ps) {
  const C3dParameter* frames = ps.find("POINT", "FRAMES");
  const std::int64_t short_count = frames ? c3d_count(b, *frames) : -1;
  if (short_count >= 0 && short_count < 65535) return {short_count, "POINT:FRAMES"};
  if (const C3dParameter* long_frames = ps.find("POINT", "LONG_FRAMES"))
    return {c3d_count(b, *long_frames), "POINT:LONG_FRAMES"};
  const C3dParameter* start = ps.find("TRIAL", "ACTUAL_START_FIELD");
  const C3dParameter* end = ps.find("TRIAL", "ACTUAL_END_FIELD");
  if (start && end) {
    const std::int64_t first = c3d_count(b, *start, 0) + 65536 * c3d_count(b, *start, 1);
    const std::int64_t last = c3d_count(b, *end, 0) + 65536 * c3d_count(b, *end, 1);
    FLING_CHECK(last >= first, b.file(), end->field(), std::to_string(last), "ends before TRIAL:ACTUAL_START_FIELD (",
                first, ")");
    return {last - first + 1, end->field()};
  }
  if (short_count >= 0) return {short_count, "POINT:FRAMES"};
  const std::int64_t first = b.word(kHeaderFirstFrame, "header/first_frame");
  const std::int64_t last = b.word(kHeaderLastFrame, "header/last_frame");
  FLING_CHECK(last >= first, b.file(), "header/last_frame", std::to_string(last), "before header/first_frame (",
              first, ")");
  return {last - first + 1, "header/last_frame"};
}

double metres_per_unit(const C3dBytes& b, const C3dParameters& ps) {
  const C3dParameter* units = ps.find("POINT", "UNITS");
  FLING_CHECK(units != nullptr, b.file(), "POINT:UNITS", "", "missing: the length unit of the points (mm, cm or m)");
  const std::vector<std::string> text = c3d_strings(b, *units, 1);
  std::string u = text.empty() ? "" : text[0];
  for (char& c : u)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "m") return 1.0;
  throw InputError(b.file(), "POINT:UNITS", shown_token(text.empty() ? "" : text[0]), "expected mm, cm or m");
}

/// Analog values per frame: ANALOG:USED channels × ANALOG:RATE / POINT:RATE samples (a whole number); without
/// ANALOG:USED, the header's count of analog values per frame.
std::int64_t analog_values_per_frame(const C3dBytes& b, const C3dParameters& ps, double rate) {
  const C3dParameter* used = ps.find("ANALOG", "USED");
  if (!used) return b.word(kHeaderAnalog, "header/analog_per_frame");
  const std::int64_t channels = c3d_count(b, *used);
  if (channels == 0) return 0;
  const C3dParameter* analog_rate = ps.find("ANALOG", "RATE");
  FLING_CHECK(analog_rate != nullptr, b.file(), "ANALOG:RATE", "", "missing, with ANALOG:USED = ", channels);
  const double ratio = c3d_number(b, *analog_rate) / rate;
  const double samples = std::round(ratio);
  FLING_CHECK(samples >= 1 && samples <= 65535 && std::abs(ratio - samples) <= 1e-6 * samples, b.file(), "ANALOG:RATE",
              std::to_string(c3d_number(b, *analog_rate)), "must be a whole multiple of POINT:RATE (", rate, ")");
  return channels * static_cast<std::int64_t>(samples);
}

C3dLayout read_layout(const C3dBytes& b, const C3dParameters& ps) {
  C3dLayout l;
  const C3dParameter* used = ps.find("POINT", "USED");
  l.points = used ? c3d_count(b, *used) : b.word(kHeaderPoints, "header/points");
  FLING_CHECK(l.points > 0, b.file(), used ? "POINT:USED" : "header/points", "0", "no 3-D points in the file");
  const C3dParameter* rate = ps.find("POINT", "RATE");
  l.rate = rate ? c3d_number(b, *rate) : b.real(kHeaderRate, "header/rate");
  FLING_CHECK(std::isfinite(l.rate) && l.rate > 0, b.file(), rate ? "POINT:RATE" : "header/rate",
              std::to_string(l.rate), "the frame rate must be > 0 (Hz)");
  const C3dParameter* scale = ps.find("POINT", "SCALE");
  l.scale = scale ? c3d_number(b, *scale) : b.real(kHeaderScale, "header/scale");
  FLING_CHECK(std::isfinite(l.scale) && l.scale != 0, b.file(), scale ? "POINT:SCALE" : "header/scale",
              std::to_string(l.scale), "must be < 0 (float samples) or > 0 (int16 samples times the scale)");
  l.metres = metres_per_unit(b, ps);
  l.analog_per_frame = analog_values_per_frame(b, ps, l.rate);
  std::tie(l.frames, l.frames_field) = frame_count(b, ps);
  FLING_CHECK(l.frames > 0, b.file(), l.frames_field, "0", "no frames in the file");
  const C3dParameter* start = ps.find("POINT", "DATA_START");
  const std::string start_field = start ? "POINT:DATA_START" : "header/data_start";
  const std::int64_t block = start ? c3d_count(b, *start) : b.word(kHeaderDataStart, "header/data_start");
  FLING_CHECK(block >= 2, b.file(), start_field, std::to_string(block), "the data start after the header (block >= 2)");
  l.data_offset = static_cast<std::uint64_t>(block - 1) * 512;
  FLING_CHECK(l.data_offset < b.size(), b.file(), start_field, std::to_string(block),
              "points past the end of the file (", b.size(), " bytes)");
  const std::int64_t frame_bytes = (4 * l.points + l.analog_per_frame) * l.word_bytes();  // < 2^35
  const std::uint64_t available = b.size() - l.data_offset;
  FLING_CHECK(static_cast<std::uint64_t>(l.frames) <= available / static_cast<std::uint64_t>(frame_bytes), b.file(),
              l.frames_field, std::to_string(l.frames), "needs ", frame_bytes, " bytes per frame from byte ",
              l.data_offset, " but the file holds only ", available, " bytes there: truncated");
  return l;
}

/// POINT:LABELS, then LABELS2, LABELS3, … (each holds at most 255), until there is one per point.
std::vector<std::string> point_labels(const C3dBytes& b, const C3dParameters& ps, std::int64_t points) {
  std::vector<std::string> labels;
  for (int k = 1; static_cast<std::int64_t>(labels.size()) < points; ++k) {
    const C3dParameter* p = ps.find("POINT", k == 1 ? "LABELS" : "LABELS" + std::to_string(k));
    if (!p) break;
    const std::int64_t wanted = points - static_cast<std::int64_t>(labels.size());
    for (std::string& s : c3d_strings(b, *p, wanted)) labels.push_back(std::move(s));
  }
  labels.resize(static_cast<std::size_t>(points));
  for (std::size_t j = 0; j < labels.size(); ++j)
    if (labels[j].empty()) labels[j] = detail::concat("M", j + 1);
  return labels;
}

}  // namespace

MotionData read_motion_c3d_bytes(std::string_view bytes, const std::string& file) {
  C3dBytes b(bytes, file);
  b.require(0, kHeaderBytes, "header");
  const std::uint8_t key = b.byte(1, "header/key");
  FLING_CHECK(key == kKey, file, "header/key", std::to_string(key),
              "not a C3D file (its second byte must be 80, 0x50)");
  const std::uint8_t block = b.byte(0, "header/parameter_block");
  FLING_CHECK(block >= 2 && (block - 1) * std::uint64_t{512} < b.size(), file, "header/parameter_block",
              std::to_string(block), "the parameters must start after the header and inside the file (", b.size(),
              " bytes)");
  const C3dParameters ps = read_c3d_parameters(b, (block - 1) * std::uint64_t{512});
  const C3dLayout l = read_layout(b, ps);

  MotionData d;
  d.file = file;
  d.marker_names = point_labels(b, ps, l.points);
  const std::int64_t columns = 3 * l.points;
  check_count(l.frames, kMaxCount, file, l.frames_field, std::to_string(l.frames), "frames");
  check_memory(8.0 * static_cast<double>(l.frames) * static_cast<double>(columns), file, l.frames_field,
               std::to_string(l.frames), "the samples");
  d.times.resize(l.frames);
  d.values.resize(l.frames, columns);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t w = static_cast<std::uint64_t>(l.word_bytes());
  const std::uint64_t frame_bytes = static_cast<std::uint64_t>(4 * l.points + l.analog_per_frame) * w;
  const std::string field = "POINT data";
  for (std::int64_t k = 0; k < l.frames; ++k) {
    d.times[k] = static_cast<double>(k) / l.rate;
    for (std::int64_t j = 0; j < l.points; ++j) {
      const std::uint64_t at =
          l.data_offset + static_cast<std::uint64_t>(k) * frame_bytes + static_cast<std::uint64_t>(4 * j) * w;
      const double residual = l.floats() ? b.real(at + 3 * w, field) : b.int16(at + 3 * w, field);
      if (residual < 0) {  // the manual's mark of an invalid sample
        d.values.row(k).segment(3 * j, 3).setConstant(nan);
        continue;
      }
      for (std::uint64_t c = 0; c < 3; ++c) {
        const double v = l.floats() ? b.real(at + c * w, field) : l.scale * b.int16(at + c * w, field);
        FLING_CHECK(std::isfinite(v) && std::isfinite(residual), file,
                    detail::concat("POINT data, frame ", k + 1, ", ", d.marker_names[static_cast<std::size_t>(j)], ".",
                                   "xyz"[c]),
                    std::to_string(v), "not a finite number");
        d.values(k, 3 * j + static_cast<Eigen::Index>(c)) = v * l.metres;
      }
    }
  }
  return d;
}

MotionData read_motion_c3d(const std::string& path) {
  return read_motion_c3d_bytes(read_input_file(path, "C3D file", kMaxC3dInputBytes), path);
}

}  // namespace fling
