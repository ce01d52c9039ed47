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

SampleInterpolator::SampleInterpolator(const VecX& sample_times, const MatX& values, double max_gap, double edge)
    : times_(static_cast<size_t>(values.cols())), values_(static_cast<size_t>(values.cols())), max_gap_(max_gap), edge_(edge) {
  for (Eigen::Index j = 0; j < values.cols(); ++j)
    for (Eigen::Index r = 0; r < sample_times.size(); ++r)
      if (!std::isnan(values(r, j))) times_[static_cast<size_t>(j)].push_back(sample_times[r]), values_[static_cast<size_t>(j)].push_back(values(r, j));
}

double SampleInterpolator::value(size_t column, double time) const {
  const std::vector<double>& t = times_[column];
  const std::vector<double>& q = values_[column];
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (t.empty()) return nan;
  // Within `edge` outside the record: at its end (round-off in a clock offset, not a gap).
  double s = time;
  if (s < t.front() && s >= t.front() - edge_) s = t.front();
  if (s > t.back() && s <= t.back() + edge_) s = t.back();
  const size_t hi = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), s) - t.begin());
  if (hi < t.size() && t[hi] == s) return q[hi];
  if (hi == 0 || hi == t.size()) return nan;
  const size_t lo = hi - 1;
  if (s - t[lo] > max_gap_ || t[hi] - s > max_gap_) return nan;
  if (lo >= 1 && hi + 1 < t.size() && t[lo] - t[lo - 1] <= max_gap_ && t[hi + 1] - t[hi] <= max_gap_) {
    // The cubic through two present samples on each side (Lagrange): a fast marker's path curves between
    // samples (at 3 m/s and 100 m/s², linear interpolation at 180 Hz is off by 0.4 mm).
    const size_t k[4] = {lo - 1, lo, hi, hi + 1};
    double v = 0;
    for (int a = 0; a < 4; ++a) {
      double w = 1;
      for (int b = 0; b < 4; ++b)
        if (b != a) w *= (s - t[k[b]]) / (t[k[a]] - t[k[b]]);
      v += w * q[k[a]];
    }
    return v;
  }
  const double w = (s - t[lo]) / (t[hi] - t[lo]);
  return (1 - w) * q[lo] + w * q[hi];
}

VecX SampleInterpolator::at(double time) const {
  VecX out(static_cast<Eigen::Index>(times_.size()));
  for (size_t j = 0; j < times_.size(); ++j) out[static_cast<Eigen::Index>(j)] = value(j, time);
  return out;
}

MatX SampleInterpolator::at(const std::vector<double>& times) const {
  MatX out(static_cast<Eigen::Index>(times.size()), static_cast<Eigen::Index>(times_.size()));
  for (size_t i = 0; i < times.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = at(times[i]).transpose();
  return out;
}

MatX interpolate_samples(const VecX& sample_times, const MatX& values, const std::vector<double>& times, double max_gap,
                         double edge) {
  return SampleInterpolator(sample_times, values, max_gap, edge).at(times);
}

}  // namespace fling
