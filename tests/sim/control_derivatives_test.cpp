// SPDX-License-Identifier: MIT
// The step residual's derivatives with respect to the robot's joint values, on systems the YuMi carries
// (support/robot_systems): ∂g/∂u against central differences of g(x, a(u)), and ∂²(λᵀg)/∂u², ∂²(λᵀg)/∂x∂u
// against central differences of (∂g/∂u)ᵀλ; at a solved step and at a random configuration.
#include <gtest/gtest.h>

#include "fling/core/error.hpp"
#include "fling/core/finite_diff.hpp"
#include "fling/sim/control_derivatives.hpp"
#include "fling/sim/rollout.hpp"
#include "support/random.hpp"
#include "support/robot_cases.hpp"
#include "support/robot_systems.hpp"

namespace fling::testing {
namespace {

constexpr double kTolerance = 1e-6;

/// A step model of the case, a state x and a configuration u at which to differentiate.
class ControlDerivatives : public ::testing::TestWithParam<CarriedSystem> {
 protected:
  ControlDerivatives()
      : model_(GetParam().system, BdfScheme::bdf2(), 0.01),
        history_(history_at_rest(GetParam().x0, model_.scheme())) {}

  const RobotPoints& points() const { return *GetParam().points; }

  VecX anchors(const VecX& u) const {
    RobotPointsData data(points());
    robot_points_forward(points(), u, data);
    return data.a;
  }

  /// g(x, a(u)) = M ẍ + ∇W, written out independently of the solver.
  VecX residual(const VecX& x, const VecX& u) const {
    const BdfScheme& scheme = model_.scheme();
    VecX acc = scheme.c[0] * x;
    for (int j = 1; j <= scheme.history_size(); ++j) acc += scheme.c[j] * history_[j - 1];
    VecX grad;
    model_.system().gradient(x, anchors(u), grad);
    const double h = model_.time_step();
    return model_.mass_diagonal().cwiseProduct(acc) / (h * h) + grad;
  }

  /// ∂g/∂u at (x, u) through the API under test.
  MatX dg_du(const VecX& x, const VecX& u) const {
    RobotPointsData pdata(points());
    ControlDerivativesData data(model_, points());
    robot_points_forward(points(), u, pdata);
    robot_points_jacobian(points(), pdata);
    control_jacobian(model_, x, pdata, data);
    return data.dg_du;
  }

  /// (x, u) pairs to test: the solution of one step after the arm moved from u0, and the same state carried
  /// rigidly (translated with the first anchor) to a random configuration inside the limits.
  std::vector<std::pair<VecX, VecX>> samples() const {
    const CarriedSystem& c = GetParam();
    const VecX u1 = c.u0 + uniform_vector(static_cast<int>(c.u0.size()), -0.03, 0.03);
    std::vector<const VecX*> ptrs;
    for (const VecX& h : history_) ptrs.push_back(&h);
    StepData step(model_);
    EXPECT_EQ(solve_step(model_, ptrs, anchors(u1), step), StepStatus::converged);
    const VecX u2 = random_configuration(points().robot(), 0.05);
    const Vec3 shift = anchors(u2).head<3>() - anchors(u1).head<3>();
    VecX x2 = step.x;
    for (int i = 0; i < model_.system().num_nodes(); ++i) x2.segment<3>(3 * i) += shift;
    return {{step.x, u1}, {x2, u2}};
  }

  StepModel model_;
  History history_;
};

TEST_P(ControlDerivatives, ResidualJacobianMatchesFiniteDifferences) {
  for (const auto& [x, u] : samples()) {
    const MatX analytic = dg_du(x, u);
    ASSERT_EQ(analytic.rows(), model_.system().num_dofs());
    ASSERT_EQ(analytic.cols(), points().num_controls());
    const FdReport r = check_jacobian([&](const VecX& v) { return residual(x, v); }, u, analytic);
    EXPECT_TRUE(r.passes(kTolerance)) << r.summary();
    EXPECT_GT(analytic.norm(), 1.0);  // the arm does move the object
  }
}

TEST_P(ControlDerivatives, SecondOrderContractionsMatchFiniteDifferences) {
  for (const auto& [x, u] : samples()) {
    const VecX lambda = uniform_vector(model_.system().num_dofs(), -1.0, 1.0);
    RobotPointsData pdata(points());
    ControlDerivativesData data(model_, points());
    robot_points_forward(points(), u, pdata);
    robot_points_jacobian(points(), pdata);
    control_jacobian(model_, x, pdata, data);
    control_second_derivatives(model_, points(), x, lambda, pdata, data);

    // ∂(λᵀg)/∂u = (∂g/∂u)ᵀλ; its u- and x-Jacobians are the two contractions.
    const FdReport r_uu =
        check_jacobian([&](const VecX& v) -> VecX { return dg_du(x, v).transpose() * lambda; }, u, data.d2g_uu);
    EXPECT_TRUE(r_uu.passes(kTolerance)) << "d2g_uu: " << r_uu.summary();
    EXPECT_LE((data.d2g_uu - data.d2g_uu.transpose()).norm(), 1e-10 * (1.0 + data.d2g_uu.norm()));
    const FdReport r_xu = check_jacobian([&](const VecX& y) -> VecX { return dg_du(y, u).transpose() * lambda; }, x,
                                         data.d2g_xu.transpose());
    EXPECT_TRUE(r_xu.passes(kTolerance)) << "d2g_xu: " << r_xu.summary();
  }
}

TEST_P(ControlDerivatives, EnergyPartVanishesExactlyForCouplingOnly) {
  // Eq. 3's ∇ₓW is linear in a: only the kinematic part of ∂²(λᵀg)/∂u² remains, and ∂²(λᵀg)/∂x∂u = 0.
  // A cable's contributions do not vanish.
  const auto [x, u] = samples().front();
  RobotPointsData pdata(points());
  ControlDerivativesData data(model_, points());
  robot_points_forward(points(), u, pdata);
  robot_points_jacobian(points(), pdata);
  control_jacobian(model_, x, pdata, data);
  control_second_derivatives(model_, points(), x, uniform_vector(model_.system().num_dofs(), -1, 1), pdata, data);
  const bool has_cable = GetParam().name.find("pendulum") != std::string::npos;
  EXPECT_EQ(data.d2w_aa.isZero(0.0), !has_cable);
  EXPECT_EQ(data.d2g_xu.isZero(0.0), !has_cable);
  EXPECT_GT(data.d2g_uu.norm(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Carried, ControlDerivatives, ::testing::ValuesIn(all_carried_systems()),
                         [](const ::testing::TestParamInfo<CarriedSystem>& info) { return info.param.name; });

TEST(ControlDerivativesData, RejectsPointsThatAreNotTheSystemsAnchors) {
  const CarriedSystem bar = yumi_gripped_bar();
  const StepModel model(bar.system, BdfScheme::bdf1(), 0.01);
  const RobotPoints one_point(bar.points->robot_ptr(), {bar.points->points().front()});
  EXPECT_THROW(ControlDerivativesData(model, one_point), InputError);
}

}  // namespace
}  // namespace fling::testing
