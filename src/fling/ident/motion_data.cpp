// SPDX-License-Identifier: MIT
#include "fling/ident/motion_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/time_series_csv.hpp"

namespace fling {

int MotionData::num_observed() const { return static_cast<int>((values.array() == values.array()).count()); }

MotionData read_motion_csv(const std::string& path) {
  TimeSeriesTable t = read_time_series_csv(path, "motion file");
  MotionData d;
  d.file = path;
  const std::vector<std::string>& header = t.columns;
  std::string first = "time";
  for (const std::string& c : header) first += "," + c;
  FLING_CHECK(!header.empty() && header.size() % 3 == 0, path, "header", first,
              "expected time, then x, y, z columns per marker (<name>.x,<name>.y,<name>.z)");
  for (size_t c = 0; c < header.size(); c += 3) {
    const std::string& col = header[c];
    const std::string name = col.size() > 2 ? col.substr(0, col.size() - 2) : "";
    FLING_CHECK(!name.empty() && col.substr(col.size() - 2) == ".x" && header[c + 1] == name + ".y" &&
                    header[c + 2] == name + ".z",
                path, detail::concat("header column ", c + 2), col, "expected <name>.x,<name>.y,<name>.z");
    d.marker_names.push_back(name);
  }
  d.times = std::move(t.times);
  d.values = std::move(t.values);
  return d;
}

std::string format_motion_csv(const MotionData& d) {
  std::vector<std::string> columns;
  for (const std::string& n : d.marker_names)
    for (const char* axis : {".x", ".y", ".z"}) columns.push_back(n + axis);
  return format_time_series_csv(columns, d.times, d.values);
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
