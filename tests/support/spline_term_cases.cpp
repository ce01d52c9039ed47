// SPDX-License-Identifier: MIT
#include "support/spline_term_cases.hpp"

#include <limits>

#include "fling/opt/spline/spline_joint_limit_term.hpp"
#include "fling/opt/spline/spline_regularizer_term.hpp"
#include "support/random.hpp"

namespace fling::testing {

std::vector<SplineTermCase> all_spline_term_cases() {
  std::mt19937 gen(19);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto random_matrix = [&](int rows, int cols, double scale) {
    MatX m(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) m(i, j) = scale * unit(gen);
    return m;
  };
  std::vector<SplineTermCase> cases;
  const double inf = std::numeric_limits<double>::infinity();
  for (const double horizon : {0.6, 0.55}) {  // a multiple of Δ = 0.1, and a partial last interval
    const std::string h = horizon == 0.6 ? "_whole" : "_partial";
    for (const int nc : {1, 3}) {
      const VecX u0 = random_matrix(nc, 1, 0.3);
      const ControlSpline spline(0.1, horizon, u0);
      const MatX K = random_matrix(spline.num_knots(), nc, 0.5);
      const std::string n = "_nc" + std::to_string(nc) + h;
      cases.push_back({"velocity" + n, std::make_shared<SplineRegularizerTerm>(spline, 1, 0.7), K, nc});
      cases.push_back({"acceleration" + n, std::make_shared<SplineRegularizerTerm>(spline, 2, 1e-3), K, nc});
      // Bounds crossed by some samples: |u| ≤ 0.5 from knots in ±0.5 around u_{−1} in ±0.3; speeds of a few rad/s.
      ControlLimits limits;
      limits.lower = VecX::Constant(nc, -0.25);
      limits.upper = VecX::Constant(nc, 0.3);
      limits.velocity = VecX::Constant(nc, 2.0);
      if (nc == 3) {  // a continuous joint without a velocity limit
        limits.lower[1] = -inf;
        limits.upper[1] = inf;
        limits.velocity[1] = inf;
      }
      for (const double tau : {0.0, 0.05})
        for (const bool velocity : {false, true}) {
          const std::string name = std::string("limits") + (velocity ? "_velocity" : "") + (tau > 0 ? "_c3" : "_c1") + n;
          cases.push_back({name,
                           std::make_shared<SplineJointLimitTerm>(spline, limits, 0.02, 30.0, velocity, tau, 0.1), K,
                           nc});
        }
    }
  }
  return cases;
}

}  // namespace fling::testing
