// SPDX-License-Identifier: MIT
#pragma once
/// Motion-capture data (`time,<marker>.x,<marker>.y,<marker>.z,…`, one row per capture time, m; an empty cell
/// is a missing sample) and the simulated markers at the capture times, which need not be multiples of h.
#include <array>
#include <string>
#include <vector>

#include "fling/ident/markers.hpp"

namespace fling {

struct MotionData {
  std::string file;                       ///< where it was read from (for errors)
  std::vector<std::string> marker_names;  ///< in column order
  VecX times;                             ///< strictly increasing, s
  MatX values;                            ///< #times × 3·#markers, m; NaN where a sample is missing

  int num_markers() const { return static_cast<int>(marker_names.size()); }
  /// How many values are present (not NaN).
  int num_observed() const;
};

/// Reads a motion CSV. Throws InputError naming the file and the row or column: a malformed header, a row
/// with the wrong number of cells, a non-number, times not strictly increasing.
MotionData read_motion_csv(const std::string& path);
/// The CSV text of `data` (full precision; missing samples as empty cells).
std::string format_motion_csv(const MotionData& data);

/// Checks that `data` holds exactly `markers` (same count and names, in order); InputError naming the file.
void check_motion_markers(const MotionData& data, const std::vector<Marker>& markers);

/// Interpolation in time between the steps' states: the cubic through the four states x_k … x_{k+3} around t
/// (k = ⌊t/h⌋ − 1, clamped to [0, n − 3]); weights are Lagrange's, exact at t = j·h, error O(h⁴).
struct TimeStencil {
  int first = 0;                          ///< k
  std::array<double, 4> weights{1, 0, 0, 0};  ///< of x_k … x_{k+3} (only the first used when n < 3)
};
/// @param t ∈ [0, n·h] (s); @param steps n ≥ 1
TimeStencil time_stencil(double t, double h, int steps);

/// The markers at `times` from the states x_0 … x_n of a rollout with step h: #times × 3·#markers, m.
MatX sample_markers(const std::vector<Marker>& markers, const std::vector<VecX>& states, double h, const VecX& times);

/// Motion-capture-style data from a rollout: the markers at t = 0, 1/rate, 2/rate, … ≤ n·h (each sample by
/// `sample_markers`), plus independent Gaussian noise of standard deviation `noise` (m) on every coordinate
/// from std::mt19937_64 seeded with `seed` (reproducible on one standard library).
MotionData capture_motion(const std::vector<Marker>& markers, const std::vector<VecX>& states, double h, double rate,
                          double noise, unsigned long long seed);

}  // namespace fling
