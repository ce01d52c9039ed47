// SPDX-License-Identifier: MIT
#include "fling/io/encoder_log.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/io/time_series_csv.hpp"

namespace fling {

EncoderLog read_encoder_log(const std::string& path) {
  TimeSeriesTable t = read_time_series_csv(path, "encoder log");
  FLING_CHECK(!t.columns.empty(), path, "header", "time", "expected time, then one column per joint");
  for (size_t c = 0; c < t.columns.size(); ++c) {
    FLING_CHECK(!t.columns[c].empty(), path, detail::concat("header column ", c + 2), "", "a joint name is empty");
    for (size_t d = 0; d < c; ++d)
      FLING_CHECK(t.columns[d] != t.columns[c], path, detail::concat("header column ", c + 2), t.columns[c], "repeats a joint");
  }
  EncoderLog log;
  log.file = path;
  log.joint_names = std::move(t.columns);
  log.times = std::move(t.times);
  log.positions = std::move(t.values);
  return log;
}

std::string format_encoder_log(const EncoderLog& log) { return format_time_series_csv(log.joint_names, log.times, log.positions); }

MatX encoder_positions(const EncoderLog& log, const std::vector<std::string>& joints) {
  MatX out(log.times.size(), static_cast<Eigen::Index>(joints.size()));
  for (size_t j = 0; j < joints.size(); ++j) {
    const auto at = std::find(log.joint_names.begin(), log.joint_names.end(), joints[j]);
    FLING_CHECK(at != log.joint_names.end(), log.file, "header", joints[j], "the log has no column for this controlled joint");
    out.col(static_cast<Eigen::Index>(j)) = log.positions.col(at - log.joint_names.begin());
  }
  return out;
}

MatX interpolate_encoders(const VecX& log_times, const MatX& positions, const std::vector<double>& times, double max_gap) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MatX out = MatX::Constant(static_cast<Eigen::Index>(times.size()), positions.cols(), nan);
  for (Eigen::Index j = 0; j < positions.cols(); ++j) {
    std::vector<double> t, q;  // the present samples of this joint
    for (Eigen::Index r = 0; r < log_times.size(); ++r)
      if (!std::isnan(positions(r, j))) t.push_back(log_times[r]), q.push_back(positions(r, j));
    if (t.empty()) continue;
    for (size_t i = 0; i < times.size(); ++i) {
      const double s = times[i];
      const size_t hi = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), s) - t.begin());
      if (hi < t.size() && t[hi] == s) {
        out(static_cast<Eigen::Index>(i), j) = q[hi];
        continue;
      }
      if (hi == 0 || hi == t.size()) continue;
      const size_t lo = hi - 1;
      if (s - t[lo] > max_gap || t[hi] - s > max_gap) continue;
      const double w = (s - t[lo]) / (t[hi] - t[lo]);
      out(static_cast<Eigen::Index>(i), j) = (1 - w) * q[lo] + w * q[hi];
    }
  }
  return out;
}

}  // namespace fling
