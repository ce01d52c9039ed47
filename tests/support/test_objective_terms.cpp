// SPDX-License-Identifier: MIT
#include "support/test_objective_terms.hpp"

namespace fling::testing {
namespace {

class NodeTerm final : public ObjectiveTerm {
 public:
  NodeTerm(int node, int step, Vec3 p, double w, double c) : node_(node), step_(step), p_(p), w_(w), c_(c) {}
  std::string_view name() const override { return "test_node"; }
  Stencil stencil() const override { return {{step_}, {}}; }
  double value(const TrajectoryRef& t) const override {
    const Vec3 x = t.x(step_).segment<3>(3 * node_);
    return 0.5 * w_ * (x - p_).squaredNorm() + c_ * x.z() * x.z() * x.z();
  }
  void gradient(const TrajectoryRef& t, VecX& g) const override {
    const Vec3 x = t.x(step_).segment<3>(3 * node_);
    g = VecX::Zero(t.x(step_).size());
    g.segment<3>(3 * node_) = w_ * (x - p_);
    g[3 * node_ + 2] += 3 * c_ * x.z() * x.z();
  }
  void hessian(const TrajectoryRef& t, Triplets& H) const override {
    const Vec3 x = t.x(step_).segment<3>(3 * node_);
    for (int d = 0; d < 3; ++d) H.emplace_back(3 * node_ + d, 3 * node_ + d, w_ + (d == 2 ? 6 * c_ * x.z() : 0.0));
  }

 private:
  int node_, step_;
  Vec3 p_;
  double w_, c_;
};

class VelocityTerm final : public ObjectiveTerm {
 public:
  VelocityTerm(int node, int step, Vec3 d, double w) : node_(node), step_(step), d_(d), w_(w) {}
  std::string_view name() const override { return "test_velocity"; }
  Stencil stencil() const override {
    Stencil s;
    if (step_ - 1 >= 1) s.states.push_back(step_ - 1);
    s.states.push_back(step_);
    return s;
  }
  double value(const TrajectoryRef& t) const override {
    return w_ * d_.dot(t.x(step_).segment<3>(3 * node_) - t.x(step_ - 1).segment<3>(3 * node_)) / t.time_step;
  }
  void gradient(const TrajectoryRef& t, VecX& g) const override {
    const Eigen::Index nx = t.x(step_).size();
    const Stencil s = stencil();
    g = VecX::Zero(nx * static_cast<Eigen::Index>(s.states.size()));
    const Eigen::Index last = nx * (static_cast<Eigen::Index>(s.states.size()) - 1);
    g.segment<3>(last + 3 * node_) = w_ * d_ / t.time_step;
    if (s.states.size() == 2) g.segment<3>(3 * node_) = -w_ * d_ / t.time_step;
  }
  void hessian(const TrajectoryRef&, Triplets&) const override {}

 private:
  int node_, step_;
  Vec3 d_;
  double w_;
};

class ControlTerm final : public ObjectiveTerm {
 public:
  ControlTerm(int step, int node, double w, double m) : step_(step), node_(node), w_(w), m_(m) {}
  std::string_view name() const override { return "test_control"; }
  Stencil stencil() const override {
    Stencil s{{step_ + 1}, {}};
    if (step_ - 1 >= 0) s.controls.push_back(step_ - 1);
    s.controls.push_back(step_);
    return s;
  }
  double value(const TrajectoryRef& t) const override {
    return 0.5 * w_ * (t.u(step_) - t.u(step_ - 1)).squaredNorm() + 0.5 * m_ * t.u(step_)[0] * t.x(step_ + 1)[3 * node_];
  }
  void gradient(const TrajectoryRef& t, VecX& g) const override {
    const Eigen::Index nx = t.x(0).size(), nc = t.num_controls();
    const bool prev = step_ - 1 >= 0;
    g = VecX::Zero(nx + (prev ? 2 : 1) * nc);
    const VecX du = t.u(step_) - t.u(step_ - 1);
    const Eigen::Index uk = nx + (prev ? nc : 0);
    g.segment(uk, nc) = w_ * du;
    if (prev) g.segment(nx, nc) = -w_ * du;
    g[uk] += 0.5 * m_ * t.x(step_ + 1)[3 * node_];
    g[3 * node_] += 0.5 * m_ * t.u(step_)[0];
  }
  void hessian(const TrajectoryRef& t, Triplets& H) const override {
    const int nx = static_cast<int>(t.x(0).size()), nc = t.num_controls();
    const bool prev = step_ - 1 >= 0;
    const int uk = nx + (prev ? nc : 0);
    for (int j = 0; j < nc; ++j) {
      H.emplace_back(uk + j, uk + j, w_);
      if (prev) {
        H.emplace_back(nx + j, nx + j, w_);
        H.emplace_back(uk + j, nx + j, -w_);
        H.emplace_back(nx + j, uk + j, -w_);
      }
    }
    H.emplace_back(uk, 3 * node_, 0.5 * m_);
    H.emplace_back(3 * node_, uk, 0.5 * m_);
  }

 private:
  int step_, node_;
  double w_, m_;
};

}  // namespace

std::shared_ptr<const ObjectiveTerm> test_node_term(int node, int step, const Vec3& p, double w, double c) {
  return std::make_shared<NodeTerm>(node, step, p, w, c);
}
std::shared_ptr<const ObjectiveTerm> test_velocity_term(int node, int step, const Vec3& d, double w) {
  return std::make_shared<VelocityTerm>(node, step, d, w);
}
std::shared_ptr<const ObjectiveTerm> test_control_term(int step, int node, double w, double m) {
  return std::make_shared<ControlTerm>(step, node, w, m);
}

}  // namespace fling::testing
