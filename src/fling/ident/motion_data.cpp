// SPDX-License-Identifier: MIT
#include "fling/ident/motion_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {

int MotionData::num_observed() const { return static_cast<int>((values.array() == values.array()).count()); }

MotionData read_motion_csv(const std::string& path) {
  const std::string text = read_input_file(path, "motion file", kMaxTextInputBytes);
  const std::vector<CsvLine> lines = csv_lines(text);
  MotionData d;
  d.file = path;
  FLING_CHECK(!lines.empty(), path, "", "", "no samples in the motion file");
  const std::string first(lines.front().text);
  std::vector<std::string> header;
  for (std::string_view field : csv_fields(lines.front().text)) header.emplace_back(field);
  FLING_CHECK(header[0] == "time", path, "header", first, "the first column must be \"time\"");
  FLING_CHECK(header.size() >= 4 && (header.size() - 1) % 3 == 0, path, "header", first,
              "expected time, then x, y, z columns per marker (<name>.x,<name>.y,<name>.z)");
  for (size_t c = 1; c < header.size(); c += 3) {
    const std::string& col = header[c];
    const std::string name = col.size() > 2 ? col.substr(0, col.size() - 2) : "";
    FLING_CHECK(!name.empty() && col.substr(col.size() - 2) == ".x" && header[c + 1] == name + ".y" &&
                    header[c + 2] == name + ".z",
                path, detail::concat("header column ", c + 1), col, "expected <name>.x,<name>.y,<name>.z");
    d.marker_names.push_back(name);
  }
  std::vector<std::vector<double>> rows;
  std::vector<double> times;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::string line(lines[k].text);
    const std::vector<std::string_view> cells = csv_fields(lines[k].text);
    const std::string item = detail::concat("line ", lines[k].number);
    FLING_CHECK(cells.size() == header.size(), path, item, line, "expected ", header.size(), " cells, found ",
                cells.size());
    std::vector<double> values(cells.size() - 1, nan);
    double t = nan;
    for (size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) {
        FLING_CHECK(c > 0, path, item, line, "the time is missing");
        continue;
      }
      const double v = csv_number(cells[c], path, item + ", column " + header[c]);
      if (c == 0) t = v;
      else values[c - 1] = v;
    }
    FLING_CHECK(times.empty() || t > times.back(), path, item, std::string(cells[0]), "times must be strictly increasing (previous ",
                times.empty() ? 0.0 : times.back(), ")");
    times.push_back(t);
    rows.push_back(std::move(values));
  }
  FLING_CHECK(!rows.empty(), path, "", "", "no samples in the motion file");
  d.times = Eigen::Map<const VecX>(times.data(), static_cast<Eigen::Index>(times.size()));
  d.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(header.size() - 1));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) d.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return d;
}

std::string format_motion_csv(const MotionData& d) {
  std::string out = "time";
  for (const std::string& n : d.marker_names) out += "," + n + ".x," + n + ".y," + n + ".z";
  out += "\n";
  char buffer[64];
  for (Eigen::Index r = 0; r < d.times.size(); ++r) {
    std::snprintf(buffer, sizeof buffer, "%.17g", d.times[r]);
    out += buffer;
    for (Eigen::Index c = 0; c < d.values.cols(); ++c) {
      out += ",";
      if (std::isnan(d.values(r, c))) continue;
      std::snprintf(buffer, sizeof buffer, "%.17g", d.values(r, c));
      out += buffer;
    }
    out += "\n";
  }
  return out;
}

void check_motion_markers(const MotionData& d, const std::vector<Marker>& markers) {
  FLING_CHECK(d.num_markers() == static_cast<int>(markers.size()), d.file, "header",
              detail::concat(d.num_markers(), " markers"), "the markers file defines ", markers.size(), " markers");
  for (size_t j = 0; j < markers.size(); ++j)
    FLING_CHECK(d.marker_names[j] == markers[j].name, d.file, detail::concat("header marker ", j + 1), d.marker_names[j],
                "expected the markers file's marker ", markers[j].name, " here (same order)");
}

TimeStencil time_stencil(double t, double h, int steps) {
  TimeStencil s;
  if (steps < 3) {  // too few states for a cubic: the nearest state
    s.first = std::clamp(static_cast<int>(std::lround(t / h)), 0, steps);
    return s;
  }
  const double u = t / h;
  s.first = std::clamp(static_cast<int>(std::floor(u)) - 1, 0, steps - 3);
  const double x = u - s.first;  // the nodes are at 0, 1, 2, 3
  s.weights = {-(x - 1) * (x - 2) * (x - 3) / 6.0, x * (x - 2) * (x - 3) / 2.0, -x * (x - 1) * (x - 3) / 2.0,
               x * (x - 1) * (x - 2) / 6.0};
  return s;
}

MatX sample_markers(const std::vector<Marker>& markers, const std::vector<VecX>& states, double h, const VecX& times) {
  const int n = static_cast<int>(states.size()) - 1;
  MatX out(times.size(), 3 * static_cast<Eigen::Index>(markers.size()));
  std::vector<VecX> positions(states.size());
  for (size_t k = 0; k < states.size(); ++k) positions[k] = marker_positions(markers, states[k]);
  for (Eigen::Index r = 0; r < times.size(); ++r) {
    const TimeStencil s = time_stencil(times[r], h, n);
    VecX p = VecX::Zero(out.cols());
    for (int j = 0; j < 4; ++j)
      if (s.weights[j] != 0.0) p += s.weights[j] * positions[static_cast<size_t>(s.first + j)];
    out.row(r) = p.transpose();
  }
  return out;
}

MotionData capture_motion(const std::vector<Marker>& markers, const std::vector<VecX>& states, double h, double rate,
                          double noise, unsigned long long seed) {
  FLING_CHECK(rate > 0 && std::isfinite(rate), "", "--capture-rate", std::to_string(rate), "must be positive (Hz)");
  FLING_CHECK(noise >= 0 && std::isfinite(noise), "", "--noise", std::to_string(noise), "must be >= 0 (m)");
  FLING_CHECK(states.size() >= 2, "", "states", std::to_string(states.size()), "need at least one step");
  const double end = (static_cast<double>(states.size()) - 1) * h;
  const int count = static_cast<int>(std::floor(end * rate * (1 + 1e-12))) + 1;
  MotionData d;
  for (const Marker& m : markers) d.marker_names.push_back(m.name);
  d.times.resize(count);
  for (int r = 0; r < count; ++r) d.times[r] = std::min(r / rate, end);
  d.values = sample_markers(markers, states, h, d.times);
  if (noise > 0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise);
    for (Eigen::Index r = 0; r < d.values.rows(); ++r)
      for (Eigen::Index c = 0; c < d.values.cols(); ++c) d.values(r, c) += gauss(rng);
  }
  return d;
}

}  // namespace fling
