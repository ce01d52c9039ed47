// SPDX-License-Identifier: MIT
#include "fling/core/smooth_penalty.hpp"

namespace fling {

PenaltyValue smooth_penalty(double p, double k, double delta) {
  if (p <= 0.0) return {0.0, 0.0, 0.0, 0.0};
  if (p <= delta) {
    const double s = p / delta, s2 = s * s, s3 = s2 * s;
    return {k * delta * delta * (0.25 * s3 * s - 0.1 * s3 * s2), k * delta * (s3 - 0.5 * s3 * s), k * (3.0 * s2 - 2.0 * s3),
            (k / delta) * (6.0 * s - 6.0 * s2)};
  }
  const double q = p - delta;
  return {0.15 * k * delta * delta + 0.5 * k * delta * q + 0.5 * k * q * q, k * (0.5 * delta + q), k, 0.0};
}

}  // namespace fling
