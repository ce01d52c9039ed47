// SPDX-License-Identifier: MIT
#pragma once
/// Recorded signals as CSV, the shape every lab's logger writes: a header `time,<column>,…`, then one row per
/// sample time; an empty cell is a sample the recorder missed (a dropout), held as NaN. Motion capture
/// (ident/motion_data.hpp) and joint encoder logs (io/encoder_log.hpp) are both this, with their own column names.
#include <string>
#include <string_view>
#include <vector>

#include "fling/core/types.hpp"

namespace fling {

struct TimeSeriesTable {
  std::vector<std::string> columns;  ///< after "time", in file order
  VecX times;                        ///< strictly increasing, s
  MatX values;                       ///< #times × #columns; NaN where a sample is missing
};

/// @param what  what the file is, for messages ("motion file", "encoder log")
/// @throws InputError naming the file and the line or column: no samples, a first column that is not "time", a
///         row with the wrong number of cells, a missing time, a non-number, times not strictly increasing.
TimeSeriesTable read_time_series_csv(const std::string& path, std::string_view what);

/// The CSV text (full precision, 17 significant digits; NaN as an empty cell).
std::string format_time_series_csv(const std::vector<std::string>& columns, const VecX& times, const MatX& values);

/// Recorded values with gaps, prepared once for many interpolations (interpolate_samples below, per call).
class SampleInterpolator {
 public:
  SampleInterpolator(const VecX& sample_times, const MatX& values, double max_gap, double edge = 0);
  /// #times × #columns, as interpolate_samples.
  MatX at(const std::vector<double>& times) const;
  /// One time: #columns.
  VecX at(double time) const;

 private:
  double value(size_t column, double time) const;
  std::vector<std::vector<double>> times_, values_;  ///< per column, its present samples
  double max_gap_, edge_;
};

/// Recorded values at `times`: per column, the cubic through the two nearest present samples on each side (linear
/// when only one is present on a side within `max_gap`); NaN where either side's nearest sample is more than
/// `max_gap` s away or t lies outside the record by more than `edge` s (within it, the record's first or last value:
/// round-off in a clock offset, not a gap). A sample at t itself is taken as it is.
MatX interpolate_samples(const VecX& sample_times, const MatX& values, const std::vector<double>& times, double max_gap,
                         double edge = 0);

}  // namespace fling
