// SPDX-License-Identifier: MIT
#include "sweep_plan.hpp"

#include <algorithm>

namespace fling {
namespace {

SolverSetting solver(const std::string& name, int iterations) {
  SolverSetting s;
  s.solver = name;
  s.max_iterations = iterations;
  return s;
}

bool wanted(const std::vector<std::string>& figures, const std::string& f) {
  return std::find(figures.begin(), figures.end(), f) != figures.end();
}

}  // namespace

std::vector<SweepPoint> sweep_plan(bool full, const std::vector<std::string>& figures, const PlanOverrides& overrides) {
  std::vector<SweepPoint> plan;
  const auto scenes_or = [&](std::vector<std::string> defaults) {
    return overrides.scenes.empty() ? defaults : overrides.scenes;
  };
  if (wanted(figures, "fig3")) {
    // Time per iteration is what is compared, so a few iterations suffice; the cloths are the costly ones.
    // iLQR beside DDP: the stagewise counterpart of Gauss–Newton (no tensor terms, one backward pass unless
    // Q_uu needs a larger λ), so Newton vs iLQR compares the two factorizations of the same model.
    std::vector<int> horizons = full ? std::vector<int>{10, 20, 40, 80, 120, 160} : std::vector<int>{10, 20, 40};
    if (!overrides.horizons.empty()) horizons = overrides.horizons;
    const int iterations = full ? 5 : 2;
    for (const std::string& scene : scenes_or({"pendulum_hit_1", "whip_1", "cloth_toss_1arm", "cloth_toss_2arm"}))
      for (const char* name : {"newton", "ilqr", "ddp"})
        for (int n_t : horizons) plan.push_back({"fig3", scene, n_t, solver(name, iterations)});
  }
  if (wanted(figures, "fig5")) {
    for (const std::string& scene : scenes_or({"pendulum_hit_1", "whip_1"})) {
      const int iterations = full ? 60 : (scene == "whip_1" ? 5 : 30);
      for (double lambda : {1e-5, 1e-4, 1e-3, 1e-2, 1e-1}) {
        SolverSetting s = solver("ddp", iterations);
        s.lambda = lambda;
        s.adaptive = false;
        plan.push_back({"fig5", scene, 0, s});
      }
      plan.push_back({"fig5", scene, 0, solver("ddp", iterations)});  // adaptive from the default λ
    }
  }
  if (wanted(figures, "fig8")) {
    std::vector<std::string> scenes = {"pendulum_hit_1", "whip_1"};
    if (full) scenes.push_back("cloth_toss_1arm");
    for (const std::string& scene : scenes_or(scenes)) {
      const int iterations = full ? 60 : (scene == "whip_1" ? 10 : 30);
      for (const char* name : {"newton", "ddp"}) plan.push_back({"fig8", scene, 0, solver(name, iterations)});
    }
  }
  if (wanted(figures, "fig9")) {
    // The reduced whip: whip_1 over the same 1 s in 20 steps instead of 40.
    std::vector<std::string> names = {"newton", "ddp"};
    if (have_ipopt()) names.push_back("ipopt");
    for (const std::string& name : names) {
      SolverSetting s = solver(name, name == "ipopt" ? (full ? 500 : 150) : (full ? 60 : 20));
      s.track_violation = true;
      plan.push_back({"fig9", "whip_1", 20, s});
    }
  }
  if (wanted(figures, "knots")) {
    // whip_1's 1 s with knots every 25 ms (40 knots × 7 joints at every n_t): Fig. 3's question when the
    // decision vector does not grow with the steps.
    std::vector<int> horizons = full ? std::vector<int>{40, 80, 160, 320, 640} : std::vector<int>{40, 80, 160};
    if (!overrides.horizons.empty()) horizons = overrides.horizons;
    std::vector<std::string> names = {"newton", "ilqr", "ddp"};
    if (have_ipopt()) names.push_back("ipopt");
    for (const std::string& scene : scenes_or({"whip_1"}))
      for (const std::string& name : names)
        for (int n_t : horizons) {
          SweepPoint p{"knots", scene, n_t, solver(name, full ? 4 : 2)};
          p.knot_spacing = 0.025;
          plan.push_back(p);
        }
  }
  if (!overrides.solvers.empty())
    std::erase_if(plan, [&](const SweepPoint& p) { return !wanted(overrides.solvers, p.setting.solver); });
  if (overrides.iterations > 0)
    for (SweepPoint& p : plan) p.setting.max_iterations = overrides.iterations;
  return plan;
}

}  // namespace fling
