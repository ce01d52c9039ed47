// SPDX-License-Identifier: MIT
#include "fling/api/marker_observer.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "fling/core/error.hpp"

namespace fling {

MarkerObserver::MarkerObserver(const Scene& model_scene, std::vector<Marker> markers, double noise, double prior_energy)
    : scene_(model_scene),
      markers_(std::move(markers)),
      weight_(prior_energy / std::pow(std::max(noise, 1e-6), 2)),
      window_(model_scene.initial_history),
      data_(*model_scene.model) {
  FLING_CHECK(prior_energy > 0, "", "observer prior energy", std::to_string(prior_energy), "must be > 0 J");
  FLING_CHECK(!markers_.empty(), "", "markers", "", "the marker observer needs at least one marker");
  const Eigen::Index nx = model_scene.model->system().num_dofs(), nm = static_cast<Eigen::Index>(markers_.size());
  Triplets c;
  for (Eigen::Index k = 0; k < nm; ++k)
    for (int a = 0; a < 4; ++a)
      for (int d = 0; d < 3; ++d)
        c.emplace_back(3 * k + d, 3 * markers_[static_cast<size_t>(k)].nodes[a] + d, markers_[static_cast<size_t>(k)].weights[a]);
  markers_map_.resize(3 * nm, nx);
  markers_map_.setFromTriplets(c.begin(), c.end());
  markers_normal_ = SpMat(markers_map_.transpose()) * markers_map_;
  jacobian_ = model_scene.model->pattern().hessian_structure();
  system_ = jacobian_ + weight_ * markers_normal_;
  solver_.analyzePattern(system_);
  window_.resize(static_cast<size_t>(model_scene.model->scheme().history_size()), window_.back());
  estimates_.push_back(window_[0]);
}

bool MarkerObserver::update(const VecX& control_sent, const VecX& measured) {
  const int s = static_cast<int>(estimates_.size()) - 1;
  const VecX anchors = scene_.anchors_for(control_sent);
  std::vector<const VecX*> history(window_.size());
  for (size_t l = 0; l < window_.size(); ++l) history[l] = &window_[l];
  solve_step(*scene_.model, history, anchors, data_, false, nullptr, s > 0 ? &previous_anchors_ : nullptr);
  const bool ok = data_.status == StepStatus::converged;
  VecX x = data_.x;
  // The correction: (A + (e/σ²) CᵀC) δ = (e/σ²) Cᵀ (y − C x̂⁻).
  std::vector<const VecX*> states{&x};
  states.insert(states.end(), history.begin(), history.end());
  scene_.model->step_jacobian(states, anchors, jacobian_, scratch_);
  VecX residual = measured - marker_positions(markers_, x);
  const bool complete = residual.allFinite();
  SpMat normal;  // CᵀC over the markers seen at this step
  if (!complete) {
    // Markers missing at this step (dropouts): their rows leave C, the prediction carries them.
    SpMat seen(residual.size(), residual.size());
    for (Eigen::Index r = 0; r < residual.size(); ++r)
      if (std::isfinite(residual[r])) seen.insert(r, r) = 1;
      else residual[r] = 0;
    const SpMat C = seen * markers_map_;
    normal = SpMat(C.transpose()) * C;
  }
  const SpMat& CtC = complete ? markers_normal_ : normal;
  const VecX rhs = weight_ * (markers_map_.transpose() * residual);
  bool solved = false;
  if (complete) {
    system_ = jacobian_ + weight_ * markers_normal_;
    solver_.factorize(system_);
    solved = solver_.info() == Eigen::Success && (solver_.vectorD().array() > 0).all();
    if (solved) x += solver_.solve(rhs);
  } else {
    const Eigen::SimplicialLDLT<SpMat> partial(SpMat(jacobian_ + weight_ * CtC));
    solved = partial.info() == Eigen::Success && (partial.vectorD().array() > 0).all();
    if (solved) x += partial.solve(rhs);
  }
  if (!solved) {
    // The exact ∂g/∂x is indefinite here (a buckling rod): its inertia part alone.
    SpMat inertia(x.size(), x.size());
    inertia.reserve(Eigen::VectorXi::Constant(x.size(), 1));
    for (Eigen::Index i = 0; i < x.size(); ++i) inertia.insert(i, i) = scene_.model->lag_mass(0)[i];
    const Eigen::SimplicialLDLT<SpMat> fallback(inertia + weight_ * CtC);
    x += fallback.solve(rhs);
  }
  previous_anchors_ = anchors;
  for (size_t l = window_.size() - 1; l > 0; --l) window_[l] = window_[l - 1];
  window_[0] = x;
  estimates_.push_back(x);
  return ok;
}

History MarkerObserver::history(int size) const {
  History h;
  const int s = static_cast<int>(estimates_.size()) - 1;
  for (int l = 0; l < size; ++l) h.push_back(estimates_[static_cast<size_t>(std::max(s - l, 0))]);
  return h;
}

}  // namespace fling
