// SPDX-License-Identifier: MIT
#include "fling/estimator/clock_sync.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "fling/core/error.hpp"

namespace fling {
namespace {

constexpr int kMinOverlapSamples = 20;
constexpr double kMaxScanStep = 5e-3;   // s: well inside the basin of any arm motion slower than ~20 Hz
constexpr double kDerivativeStep = 1e-4;  // s, for ∂reference/∂t
constexpr int kScanSamples = 300;         // mocap samples the scan and the golden section look at, at most

/// The (mocap, reference) pairs at one offset. `allowed` (#samples·#points, optional) keeps the pair set fixed while
/// the refinement moves the offset, so the cost stays continuous there.
struct Pairs {
  std::vector<Vec3> mocap, robot;
  std::vector<int> sample, point;
  int num_samples = 0;  // samples with at least one pair
  std::vector<char> mask;  // #samples·#points, which pairs exist
};

class PairMaker {
 public:
  PairMaker(const VecX& times, const MatX& mocap, const std::function<Eigen::Matrix3Xd(double)>& reference,
            const std::string& source)
      : times_(times), mocap_(mocap), reference_(reference), source_(source), points_(mocap.cols() / 3) {}

  int points() const { return points_; }

  Eigen::Matrix3Xd reference_at(double t) const {
    Eigen::Matrix3Xd r = reference_(t);
    FLING_CHECK(r.cols() == points_, source_, "reference", std::to_string(r.cols()), "the reference gives ", r.cols(),
                " points at robot time ", t, " but the mocap has ", points_);
    return r;
  }

  /// `stride` > 1: every stride-th sample only (the scan needs the basin, not the last digit).
  Pairs at(double offset, const std::vector<char>* allowed = nullptr, int stride = 1) const {
    Pairs p;
    p.mask.assign(static_cast<size_t>(times_.size()) * points_, 0);
    for (Eigen::Index i = 0; i < times_.size(); i += stride) {
      bool any_mocap = false;
      for (int j = 0; j < points_; ++j) any_mocap = any_mocap || mocap_.row(i).segment<3>(3 * j).allFinite();
      if (!any_mocap) continue;  // a dropout: no need to ask for the reference
      const Eigen::Matrix3Xd r = reference_at(times_[i] + offset);
      bool paired = false;
      for (int j = 0; j < points_; ++j) {
        const size_t k = static_cast<size_t>(i) * points_ + j;
        const Vec3 m = mocap_.row(i).segment<3>(3 * j).transpose();
        if (!m.allFinite() || !r.col(j).allFinite() || (allowed && !(*allowed)[k])) continue;
        p.mocap.push_back(m);
        p.robot.push_back(r.col(j));
        p.sample.push_back(static_cast<int>(i));
        p.point.push_back(j);
        p.mask[k] = 1;
        paired = true;
      }
      p.num_samples += paired;
    }
    return p;
  }

 private:
  const VecX& times_;
  const MatX& mocap_;
  const std::function<Eigen::Matrix3Xd(double)>& reference_;
  const std::string& source_;
  int points_;
};

Eigen::Matrix3Xd stack(const std::vector<Vec3>& v) {
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(v.size()));
  for (size_t k = 0; k < v.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = v[k];
  return out;
}

/// Sum of squared residuals after the best rigid transform (+inf with fewer than 3 pairs).
double registered_sse(const Pairs& p, RigidTransform* transform = nullptr) {
  if (p.mocap.size() < 3) return std::numeric_limits<double>::infinity();
  const Eigen::Matrix3Xd m = stack(p.mocap), r = stack(p.robot);
  const RigidTransform X = fit_rigid_transform(m, r);
  if (transform) *transform = X;
  return ((X.rotation * m).colwise() + X.translation - r).squaredNorm();
}

/// Gauss–Newton's normal equations of (δ, δθ, δt) for r = R m + t − reference(t_mocap + δ) at the pairs `p`
/// (∂reference/∂t by central differences; a pair at the reference's edge, without one, only counts in the fit).
struct JointSystem {
  Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> g = Eigen::Matrix<double, 7, 1>::Zero();
};

JointSystem joint_system(const PairMaker& pairs, const VecX& times, const Pairs& p, const RigidTransform& X,
                         double offset) {
  JointSystem out;
  Eigen::Index last = -1;
  Eigen::Matrix3Xd ahead, behind;
  for (size_t k = 0; k < p.mocap.size(); ++k) {
    const int i = p.sample[k];
    if (i != last) {  // pairs come sample by sample
      ahead = pairs.reference_at(times[i] + offset + kDerivativeStep);
      behind = pairs.reference_at(times[i] + offset - kDerivativeStep);
      last = i;
    }
    const Vec3 velocity = (ahead.col(p.point[k]) - behind.col(p.point[k])) / (2 * kDerivativeStep);
    if (!velocity.allFinite()) continue;
    Eigen::Matrix<double, 3, 7> J;
    J.col(0) = -velocity;
    J.rightCols<6>() = registration_residual_jacobian(X, p.mocap[k]);
    out.H.noalias() += J.transpose() * J;
    out.g.noalias() += J.transpose() * (X.apply(p.mocap[k]) - p.robot[k]);
  }
  return out;
}

}  // namespace

ClockSyncEstimate synchronize_clocks(const VecX& mocap_times, const MatX& mocap,
                                     const std::function<Eigen::Matrix3Xd(double)>& reference, double max_offset,
                                     const std::string& source) {
  FLING_CHECK(mocap.rows() == mocap_times.size(), source, "mocap", std::to_string(mocap.rows()), "has ",
              mocap.rows(), " samples but there are ", mocap_times.size(), " mocap times");
  FLING_CHECK(mocap.cols() > 0 && mocap.cols() % 3 == 0, source, "mocap", std::to_string(mocap.cols()),
              "needs 3 columns (x, y, z) per point");
  FLING_CHECK(std::isfinite(max_offset) && max_offset > 0, source, "max_offset", std::to_string(max_offset),
              "must be > 0 s");
  for (Eigen::Index i = 0; i < mocap_times.size(); ++i) {
    FLING_CHECK(std::isfinite(mocap_times[i]) && (i == 0 || mocap_times[i] > mocap_times[i - 1]), source,
                detail::concat("mocap_times[", i, "]"), std::to_string(mocap_times[i]),
                "mocap times must be finite and strictly increasing");
  }
  const PairMaker pairs(mocap_times, mocap, reference, source);

  // Coarse scan. An offset where the clocks overlap on far fewer samples than the best overlap is not a candidate:
  // a short overlap (a quiet stretch of the recording) fits any transform well and would win for the wrong reason.
  const int n_grid = std::clamp(static_cast<int>(std::ceil(2 * max_offset / kMaxScanStep)) + 1, 41, 2001);
  const double step = 2 * max_offset / (n_grid - 1);
  std::vector<double> cost(n_grid);
  std::vector<int> overlap(n_grid);
  const int stride = std::max<int>(1, static_cast<int>((mocap_times.size() + kScanSamples - 1) / kScanSamples));
  for (int k = 0; k < n_grid; ++k) {
    const Pairs p = pairs.at(-max_offset + k * step, nullptr, stride);
    overlap[k] = p.num_samples;
    cost[k] = registered_sse(p) / std::max<size_t>(1, p.mocap.size());
  }
  const int most = *std::max_element(overlap.begin(), overlap.end());
  int best = -1;
  for (int k = 0; k < n_grid; ++k) {
    if (overlap[k] < std::max(1, most / 2) || !std::isfinite(cost[k])) continue;
    if (best < 0 || cost[k] < cost[best]) best = k;
  }
  FLING_CHECK(best >= 0, source, "mocap_times", detail::concat(mocap_times[0], " .. ", mocap_times[mocap_times.size() - 1]),
              "too little overlap between the clocks: no mocap sample meets a known reference for offsets in [",
              -max_offset, ", ", max_offset, "] s");

  // Refinement: golden section on [best − step, best + step] with the scan's samples and the pair set fixed (so the
  // cost stays continuous), to a fiftieth of the step; then Gauss–Newton on all samples, δ with the transform.
  const double lo_bracket = std::max(-max_offset, -max_offset + (best - 1) * step);
  const double hi_bracket = std::min(max_offset, -max_offset + (best + 1) * step);
  double lo = lo_bracket, hi = hi_bracket;
  std::vector<char> allowed = pairs.at(-max_offset + best * step, nullptr, stride).mask;
  for (const double end : {lo, hi}) {
    const std::vector<char> m = pairs.at(end, nullptr, stride).mask;
    for (size_t k = 0; k < allowed.size(); ++k) allowed[k] = allowed[k] && m[k];
  }
  const auto refined_cost = [&](double offset) { return registered_sse(pairs.at(offset, &allowed, stride)); };
  const double golden = 0.5 * (std::sqrt(5.0) - 1);
  double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
  double fa = refined_cost(a), fb = refined_cost(b);
  while (hi - lo > 0.02 * step) {
    if (fa <= fb) {
      hi = b, b = a, fb = fa;
      a = hi - golden * (hi - lo), fa = refined_cost(a);
    } else {
      lo = a, a = b, fa = fb;
      b = lo + golden * (hi - lo), fb = refined_cost(b);
    }
  }
  ClockSyncEstimate out;
  out.offset = 0.5 * (lo + hi);
  out.scan_step = step;
  Pairs p = pairs.at(out.offset);
  RigidTransform X;
  double sse = registered_sse(p, &X);
  {
    double mean = sse / std::max<size_t>(1, p.mocap.size());
    for (int it = 0; it < 8 && std::isfinite(mean); ++it) {
      const JointSystem s = joint_system(pairs, mocap_times, p, X, out.offset);
      const Eigen::Matrix<double, 7, 1> delta = s.H.ldlt().solve(-s.g);
      if (!delta.allFinite()) break;
      bool accepted = false;
      for (double scale = 1; scale > 0.1 && !accepted; scale *= 0.5) {
        const double trial = std::clamp(out.offset + scale * delta[0], lo_bracket, hi_bracket);
        Pairs q = pairs.at(trial);
        RigidTransform Y;
        const double trial_mean = registered_sse(q, &Y) / std::max<size_t>(1, q.mocap.size());
        if (trial_mean <= mean) out.offset = trial, mean = trial_mean, p = std::move(q), X = Y, accepted = true;
      }
      if (!accepted || std::abs(delta[0]) < 1e-9) break;
    }
    sse = mean * static_cast<double>(p.mocap.size());
  }

  out.num_samples = p.num_samples;
  FLING_CHECK(p.num_samples >= kMinOverlapSamples, source, "offset", detail::concat(out.offset, " s"),
              "too little overlap between the clocks at the best offset: ", p.num_samples,
              " mocap samples meet a known reference; need ", kMinOverlapSamples);
  const int n = static_cast<int>(p.mocap.size());
  const double noise = std::sqrt(sse / std::max(1, 3 * n - 7));  // per coordinate

  // A point that only jitters about its mean fits every offset equally well. Its jitter is compared with the noise
  // of the fit and with that of the mocap's second differences, which does not depend on the offset (at an offset
  // beyond the search range the fit's residual is large, and the motion would look small beside it).
  double movement = 0, d2 = 0;
  int count_d2 = 0;
  for (int j = 0; j < pairs.points(); ++j) {
    Vec3 sum = Vec3::Zero(), sum2 = Vec3::Zero();
    int count = 0;
    for (int k = 0; k < n; ++k)
      if (p.point[k] == j) sum += p.mocap[k], sum2 += p.mocap[k].cwiseAbs2(), ++count;
    if (count > 1) movement = std::max(movement, std::sqrt((sum2 / count - (sum / count).cwiseAbs2()).cwiseMax(0).sum()));
    for (Eigen::Index i = 1; i + 1 < mocap.rows(); ++i) {
      const Vec3 second = mocap.row(i + 1).segment<3>(3 * j) - 2 * mocap.row(i).segment<3>(3 * j) +
                          mocap.row(i - 1).segment<3>(3 * j);
      if (second.allFinite()) d2 += second.squaredNorm(), ++count_d2;
    }
  }
  const double jitter = count_d2 > 0 ? std::min(noise, std::sqrt(d2 / (18.0 * count_d2))) : noise;  // var = 6σ²
  FLING_CHECK(movement > std::max(3 * std::sqrt(3.0) * jitter, 1e-9), source, "mocap", detail::concat(movement, " m"),
              "the points never move (largest rms motion ", movement, " m against a noise of ", jitter,
              " m per coordinate): the clock offset is undetermined");
  FLING_CHECK(max_offset - std::abs(out.offset) > 0.01 * step, source, "offset", detail::concat(out.offset, " s"),
              "the best offset is at the edge of the search range [", -max_offset, ", ", max_offset,
              "] s: the true offset is beyond it (widen max_offset)");
  out.registration = register_points(stack(p.mocap), stack(p.robot), source);

  // Joint Gauss–Newton covariance of (δ, δθ, δt).
  const Eigen::Matrix<double, 7, 7> H = joint_system(pairs, mocap_times, p, X, out.offset).H;
  const Eigen::Matrix<double, 7, 7> C = noise * noise * H.inverse();
  out.offset_sigma = std::sqrt(C(0, 0));
  FLING_CHECK(std::isfinite(out.offset_sigma) && out.offset_sigma <= step, source, "offset",
              detail::concat(out.offset, " s"), "the clock offset is undetermined: its 1-sigma ", out.offset_sigma,
              " s exceeds the scan step ", step, " s (the points move too little, or along one line at constant speed)");
  out.registration.covariance = C.bottomRightCorner<6, 6>();
  out.registration.rotation_sigma = out.registration.covariance.diagonal().head<3>().cwiseSqrt();
  out.registration.translation_sigma = out.registration.covariance.diagonal().tail<3>().cwiseSqrt();
  return out;
}

}  // namespace fling
