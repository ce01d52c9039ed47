// SPDX-License-Identifier: MIT
#include "fling/estimator/tracking_fit.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "fling/core/error.hpp"
#include "fling/ident/levenberg_marquardt.hpp"
#include "fling/robot/joint_tracking.hpp"

namespace fling {
namespace {

constexpr int kMinValues = 10;
constexpr double kScanStep = 5e-4;  // s, of the pure-delay scan that starts Levenberg–Marquardt
constexpr double kMaxCorrelation = 0.999;

double median_interval(std::vector<double> t) {
  if (t.size() < 2) return 0;
  for (size_t i = 0; i + 1 < t.size(); ++i) t[i] = t[i + 1] - t[i];
  t.pop_back();
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

/// r(d, T) = track(q_cmd; d, T)(t) − q_enc(t) over the encoder values without NaN.
class TrackingResidual {
 public:
  TrackingResidual(const std::vector<double>& command_times, const MatX& command_positions, const VecX& initial,
                   const VecX& encoder_times, const MatX& encoder_positions, double max_delay)
      : command_times_(command_times), command_positions_(command_positions), initial_(initial) {
    // A lag much shorter than the spacing of the command's samples or of the encoder's shows only next to the
    // command's kinks (it rounds them off over ~T): ∂r/∂v there is a secant over T up to a quarter of that spacing
    // (at most a tenth of max_delay: sparse commands, e.g. one ramp, have kinks far apart).
    const double spacing = std::max(median_interval(command_times), median_interval(
        std::vector<double>(encoder_times.data(), encoder_times.data() + encoder_times.size())));
    const double probe_T = std::min(0.25 * spacing, 0.1 * max_delay);
    min_probe_v_ = std::max(1e-12, probe_T * probe_T);
    for (Eigen::Index k = 0; k < encoder_times.size(); ++k) {
      if (encoder_times[k] < 0) {
        ++before_zero_;  // at rest at `initial`: no need to run the model there
        continue;
      }
      at_times_.push_back(encoder_times[k]);
    }
    for (Eigen::Index k = 0; k < encoder_positions.rows(); ++k)
      for (Eigen::Index j = 0; j < encoder_positions.cols(); ++j)
        if (std::isfinite(encoder_positions(k, j))) {
          entries_.push_back({static_cast<int>(k), static_cast<int>(j)});
          measured_.push_back(encoder_positions(k, j));
        }
  }

  int size() const { return static_cast<int>(entries_.size()); }

  VecX operator()(double d, double T) const {
    const Eigen::Index nj = initial_.size();
    const JointTracking tracking{VecX::Constant(nj, d), VecX::Constant(nj, std::max(T, 0.0))};
    const MatX q = track_joint_trajectory(command_times_, command_positions_, initial_, tracking, at_times_);
    VecX r(size());
    for (int e = 0; e < size(); ++e) {
      const auto [k, j] = entries_[e];
      r[e] = (k < before_zero_ ? initial_[j] : q(k - before_zero_, j)) - measured_[e];
    }
    return r;
  }

  /// In (D, v) = (d + T, T²): the parameters the data resolve at every T (see the header).
  VecX at(const VecX& phi) const {
    const double T = std::sqrt(std::max(phi[1], 0.0));
    return (*this)(phi[0] - T, T);
  }

  /// ∂r/∂(D, v) by central differences, forward ones in v next to v = 0 (v < the probe).
  MatX jacobian(const VecX& phi, const VecX& r) const {
    MatX J(size(), 2);
    const double hD = 1e-6, hv = std::max(min_probe_v_, 1e-4 * phi[1]);
    VecX a = phi, b = phi;
    a[0] += hD, b[0] -= hD;
    J.col(0) = (at(a) - at(b)) / (2 * hD);
    a = phi, b = phi;
    a[1] += hv;
    if (phi[1] > hv) {
      b[1] -= hv;
      J.col(1) = (at(a) - at(b)) / (2 * hv);
    } else {
      J.col(1) = (at(a) - r) / hv;
    }
    return J;
  }

 private:
  const std::vector<double>& command_times_;
  const MatX& command_positions_;
  const VecX& initial_;
  std::vector<double> at_times_;
  int before_zero_ = 0;
  double min_probe_v_ = 0;  // s²
  std::vector<std::pair<int, int>> entries_;
  std::vector<double> measured_;
};

void check_inputs(const std::vector<double>& command_times, const MatX& command_positions, const VecX& initial,
                  const VecX& encoder_times, const MatX& encoder_positions, double max_delay,
                  const std::string& source) {
  const Eigen::Index nj = initial.size();
  FLING_CHECK(nj > 0, source, "initial", "[]", "needs one value per joint");
  FLING_CHECK(!command_times.empty() && command_positions.rows() == static_cast<Eigen::Index>(command_times.size()) &&
                  command_positions.cols() == nj,
              source, "command_positions", detail::concat(command_positions.rows(), "x", command_positions.cols()),
              "needs ", command_times.size(), " rows (one per command time) and ", nj, " columns (one per joint)");
  FLING_CHECK(std::abs(command_times.front()) <= 1e-9, source, "command_times[0]", std::to_string(command_times.front()),
              "the command must start at t = 0");
  for (size_t i = 1; i < command_times.size(); ++i)
    FLING_CHECK(std::isfinite(command_times[i]) && command_times[i] >= command_times[i - 1], source,
                detail::concat("command_times[", i, "]"), std::to_string(command_times[i]), "must be ascending");
  FLING_CHECK(command_positions.allFinite() && initial.allFinite(), source, "command_positions", "NaN",
              "the command must be finite");
  FLING_CHECK(encoder_positions.rows() == encoder_times.size() && encoder_positions.cols() == nj, source,
              "encoder_positions", detail::concat(encoder_positions.rows(), "x", encoder_positions.cols()), "needs ",
              encoder_times.size(), " rows (one per encoder time) and ", nj, " columns (one per joint)");
  for (Eigen::Index k = 0; k < encoder_times.size(); ++k)
    FLING_CHECK(std::isfinite(encoder_times[k]) && (k == 0 || encoder_times[k] >= encoder_times[k - 1]), source,
                detail::concat("encoder_times[", k, "]"), std::to_string(encoder_times[k]), "must be ascending");
  FLING_CHECK(std::isfinite(max_delay) && max_delay > 0, source, "max_delay", std::to_string(max_delay),
              "must be > 0 s");
  const double range = std::max((command_positions.colwise().maxCoeff() - command_positions.colwise().minCoeff()).maxCoeff(),
                                 (command_positions.row(0).transpose() - initial).cwiseAbs().maxCoeff());
  FLING_CHECK(range > 1e-12, source, "command_positions", detail::concat("range ", range),
              "the command never moves: a delay and a lag show only in motion");
}

}  // namespace

TrackingEstimate fit_tracking(const std::vector<double>& command_times, const MatX& command_positions,
                              const VecX& initial, const VecX& encoder_times, const MatX& encoder_positions,
                              double max_delay, const std::string& source) {
  check_inputs(command_times, command_positions, initial, encoder_times, encoder_positions, max_delay, source);
  const TrackingResidual residual(command_times, command_positions, initial, encoder_times, encoder_positions, max_delay);
  const int m = residual.size();
  FLING_CHECK(m >= kMinValues, source, "encoder_positions", detail::concat(m, " values"), "too few encoder samples: ",
              m, " values without NaN; need ", kMinValues);

  // Start: the best pure delay D = d + T on a grid up to 2·max_delay (to first order a lag is a delay), then the
  // best of a few splits of it into d and T.
  const int n_scan = std::clamp(static_cast<int>(std::ceil(2 * max_delay / kScanStep)) + 1, 21, 401);
  double D0 = 0, best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_scan; ++k) {
    const double D = 2 * max_delay * k / (n_scan - 1), c = residual(D, 0).squaredNorm();
    if (c < best) best = c, D0 = D;
  }
  VecX phi0(2);
  phi0 << D0, 0;
  for (const double share : {0.25, 0.5, 0.75}) {
    const double T = share * D0, c = residual(D0 - T, T).squaredNorm();
    if (c < best) best = c, phi0[1] = T * T;
  }

  const double inf = std::numeric_limits<double>::infinity();
  LmOptions options;
  options.cost_tolerance = 1e-10;  // relative: far below what the noise lets one resolve
  options.step_tolerance = 1e-9;   // s in D (and s² in v: 1e-9 s² moves T by < 0.1 ms above T = 5 ms)
  LmResult fit = levenberg_marquardt(
      [&](const VecX& x, VecX& r, MatX& J) {
        r = residual.at(x);
        J = residual.jacobian(x, r);
        return r.allFinite();
      },
      phi0, VecX::Zero(2), VecX::Constant(2, inf), options);
  VecX phi = fit.phi;
  if (phi[0] - std::sqrt(phi[1]) < 0) {
    // The unconstrained best wants d < 0: the optimum is on d = 0, a fit of T alone (D = T, v = T²), whose
    // Jacobian chains through (D, v) at the current T.
    const double T0 = phi[0];
    VecX x0(1);
    x0 << T0;
    fit = levenberg_marquardt(
        [&](const VecX& x, VecX& r, MatX& J) {
          VecX dv(2);
          dv << x[0], x[0] * x[0];
          r = residual.at(dv);
          MatX chain(2, 1);
          chain << 1, 2 * x[0];
          J = residual.jacobian(dv, r) * chain;
          return r.allFinite();
        },
        x0, VecX::Zero(1), VecX::Constant(1, inf), options);
    phi << fit.phi[0], fit.phi[0] * fit.phi[0];
  }

  TrackingEstimate out;
  out.solver_status = fit.status;
  out.num_samples = m;
  const VecX r = residual.at(phi);
  const MatX J = residual.jacobian(phi, r);
  out.rms_residual = std::sqrt(r.squaredNorm() / m);
  out.lag = std::sqrt(phi[1]);
  out.delay = phi[0] - out.lag;

  const Eigen::Matrix2d H = J.transpose() * J;
  const double correlation = -H(0, 1) / std::sqrt(H(0, 0) * H(1, 1));  // of (D, v), from H⁻¹ of a 2 × 2
  FLING_CHECK(std::abs(correlation) <= kMaxCorrelation, source, "encoder_positions",
              detail::concat("correlation ", correlation),
              "delay and lag are not separable: the estimates of d + T and T^2 are correlated beyond ", kMaxCorrelation,
              " (the logged motion shows a shift but no change of shape, e.g. the middle of a ramp)");
  const Eigen::Matrix2d C = r.squaredNorm() / std::max(1, m - 2) * H.inverse();
  const double sigma_v = std::sqrt(C(1, 1));
  out.lag_sigma = std::sqrt(out.lag * out.lag + sigma_v) - out.lag;
  const double slope = sigma_v > 0 ? out.lag_sigma / sigma_v : 0;  // effective dT/dv over its 1σ interval
  out.delay_sigma = std::sqrt(std::max(0.0, C(0, 0) + slope * slope * C(1, 1) - 2 * slope * C(0, 1)));
  FLING_CHECK(std::isfinite(out.delay_sigma) && std::isfinite(out.lag_sigma) && out.delay_sigma <= max_delay &&
                  out.lag_sigma <= max_delay,
              source, "encoder_positions", detail::concat("sigma_d ", out.delay_sigma, " s, sigma_T ", out.lag_sigma, " s"),
              "delay and lag are not separable: their 1-sigma exceeds max_delay ", max_delay,
              " s (the logged motion shows a shift but no change of shape)");
  FLING_CHECK(out.delay < max_delay, source, "max_delay", detail::concat(max_delay, " s"),
              "the best delay ", out.delay, " s is at or beyond max_delay: the true delay is beyond the search range");
  return out;
}

}  // namespace fling
