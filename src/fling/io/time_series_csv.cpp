// SPDX-License-Identifier: MIT
#include "fling/io/time_series_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/core/input_file.hpp"
#include "fling/io/csv_text.hpp"

namespace fling {

TimeSeriesTable read_time_series_csv(const std::string& path, std::string_view what) {
  const std::string text = read_input_file(path, what, kMaxTextInputBytes);
  const std::vector<CsvLine> lines = csv_lines(text);
  FLING_CHECK(!lines.empty(), path, "", "", "no samples in the ", what);
  const std::string first(lines.front().text);
  std::vector<std::string> header;
  for (std::string_view field : csv_fields(lines.front().text)) header.emplace_back(field);
  FLING_CHECK(header[0] == "time", path, "header", first, "the first column must be \"time\"");
  TimeSeriesTable t;
  t.columns.assign(header.begin() + 1, header.end());
  std::vector<std::vector<double>> rows;
  std::vector<double> times;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::string line(lines[k].text);
    const std::vector<std::string_view> cells = csv_fields(lines[k].text);
    const std::string item = detail::concat("line ", lines[k].number);
    FLING_CHECK(cells.size() == header.size(), path, item, line, "expected ", header.size(), " cells, found ", cells.size());
    std::vector<double> values(cells.size() - 1, nan);
    double time = nan;
    for (size_t c = 0; c < cells.size(); ++c) {
      if (cells[c].empty()) {
        FLING_CHECK(c > 0, path, item, line, "the time is missing");
        continue;
      }
      const double v = csv_number(cells[c], path, item + ", column " + header[c]);
      if (c == 0) time = v;
      else values[c - 1] = v;
    }
    FLING_CHECK(times.empty() || time > times.back(), path, item, std::string(cells[0]),
                "times must be strictly increasing (previous ", times.empty() ? 0.0 : times.back(), ")");
    times.push_back(time);
    rows.push_back(std::move(values));
  }
  FLING_CHECK(!rows.empty(), path, "", "", "no samples in the ", what);
  t.times = Eigen::Map<const VecX>(times.data(), static_cast<Eigen::Index>(times.size()));
  t.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(t.columns.size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) t.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return t;
}

std::string format_time_series_csv(const std::vector<std::string>& columns, const VecX& times, const MatX& values) {
  std::string out = "time";
  for (const std::string& c : columns) out += "," + c;
  out += "\n";
  char buffer[64];
  for (Eigen::Index r = 0; r < times.size(); ++r) {
    std::snprintf(buffer, sizeof buffer, "%.17g", times[r]);
    out += buffer;
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      out += ",";
      if (std::isnan(values(r, c))) continue;
      std::snprintf(buffer, sizeof buffer, "%.17g", values(r, c));
      out += buffer;
    }
    out += "\n";
  }
  return out;
}

MatX interpolate_samples(const VecX& log_times, const MatX& positions, const std::vector<double>& times, double max_gap,
                         double edge) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MatX out = MatX::Constant(static_cast<Eigen::Index>(times.size()), positions.cols(), nan);
  for (Eigen::Index j = 0; j < positions.cols(); ++j) {
    std::vector<double> t, q;  // the present samples of this joint
    for (Eigen::Index r = 0; r < log_times.size(); ++r)
      if (!std::isnan(positions(r, j))) t.push_back(log_times[r]), q.push_back(positions(r, j));
    if (t.empty()) continue;
    for (size_t i = 0; i < times.size(); ++i) {
      // Within `edge` outside the record: at its end (round-off in a clock offset, not a gap).
      const double s = std::clamp(times[i], times[i] >= t.front() - edge ? t.front() : times[i],
                                  times[i] <= t.back() + edge ? t.back() : times[i]);
      const size_t hi = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), s) - t.begin());
      if (hi < t.size() && t[hi] == s) {
        out(static_cast<Eigen::Index>(i), j) = q[hi];
        continue;
      }
      if (hi == 0 || hi == t.size()) continue;
      const size_t lo = hi - 1;
      if (s - t[lo] > max_gap || t[hi] - s > max_gap) continue;
      double v = 0;
      if (lo >= 1 && hi + 1 < t.size() && t[lo] - t[lo - 1] <= max_gap && t[hi + 1] - t[hi] <= max_gap) {
        // The cubic through two present samples on each side (Lagrange): a fast marker's path curves between
        // samples (at 3 m/s and 100 m/s², linear interpolation at 180 Hz is off by 0.4 mm).
        const size_t k[4] = {lo - 1, lo, hi, hi + 1};
        for (int a = 0; a < 4; ++a) {
          double w = 1;
          for (int b = 0; b < 4; ++b)
            if (b != a) w *= (s - t[k[b]]) / (t[k[a]] - t[k[b]]);
          v += w * q[k[a]];
        }
      } else {
        const double w = (s - t[lo]) / (t[hi] - t[lo]);
        v = (1 - w) * q[lo] + w * q[hi];
      }
      out(static_cast<Eigen::Index>(i), j) = v;
    }
  }
  return out;
}

}  // namespace fling
