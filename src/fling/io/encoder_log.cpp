// SPDX-License-Identifier: MIT
#include "fling/io/encoder_log.hpp"

#include <algorithm>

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

}  // namespace fling
