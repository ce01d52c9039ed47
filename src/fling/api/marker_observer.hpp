// SPDX-License-Identifier: MIT
#pragma once
/// The controller's view of the object when it sees only markers (issue 21's second observation mode): the
/// model's state estimated step by step — predicted by one model step from the last estimates and the
/// controls sent, then corrected to the markers measured at that time by the smallest elastic change that
/// fits them:
///   δ = argmin ½ δᵀ A δ / e + ½ ‖C δ − (y − C x̂⁻)‖² / σ²,   x̂ = x̂⁻ + δ,
/// with A = ∂g/∂x_{i+1} at the prediction (inertia and stiffness: a correction costs the energy it would take
/// the model to make it), C the markers' (linear) map, σ the marker noise and e the prior energy scale of the
/// model's error. The BDF history the controllers read is the estimates' (x̂_s, x̂_{s−1}, …), so velocities
/// follow from the corrected positions.
#include <Eigen/SparseCholesky>
#include <vector>

#include "fling/ident/markers.hpp"
#include "fling/scene/scene.hpp"

namespace fling {

class MarkerObserver {
 public:
  /// @param noise  σ, m (a floor of 1e-6 m keeps the fit finite for noise-free markers)
  /// @param prior_energy  e, J (> 0): larger trusts the markers more
  MarkerObserver(const Scene& model_scene, std::vector<Marker> markers, double noise, double prior_energy);

  /// Advances the estimate by one model step: the step x̂_s → x̂_{s+1} with the control u_s sent, corrected
  /// to the markers measured at t_{s+1} (#markers·3; NaN for a marker not seen then: the prediction carries it).
  /// False when the model's step fails (the estimate then holds the uncorrected best iterate).
  bool update(const VecX& control_sent, const VecX& measured);
  /// The estimates x̂_0 … x̂_s.
  const std::vector<VecX>& estimates() const { return estimates_; }
  /// x̂_s, x̂_{s−1}, … (`size` of them; before 0 at rest).
  History history(int size) const;
  const std::vector<Marker>& markers() const { return markers_; }

 private:
  const Scene& scene_;
  std::vector<Marker> markers_;
  double weight_;  ///< e / σ²
  SpMat markers_map_;     ///< C (#markers·3 × #x)
  SpMat markers_normal_;  ///< CᵀC
  SpMat jacobian_;        ///< A, in the model's pattern
  SpMat system_;          ///< A + (e/σ²) CᵀC: one pattern for every step, analysed once
  Eigen::SimplicialLDLT<SpMat> solver_;
  AssemblyScratch scratch_;
  std::vector<VecX> estimates_;
  std::vector<VecX> window_;  ///< the next model step's history
  VecX previous_anchors_;
  StepData data_;
};

}  // namespace fling
