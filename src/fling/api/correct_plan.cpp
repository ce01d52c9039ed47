// SPDX-License-Identifier: MIT
#include "fling/api/correct_plan.hpp"

#include <ctime>

#include "fling/core/error.hpp"

namespace fling {

PlanCorrection correct_plan(const Scene& scene, const MatX& U0, const PlantSpec& plant_spec, const CorrectSettings& settings,
                            const std::function<void(const CorrectionTrial&, const CorrectorState&)>& on_trial) {
  const std::clock_t cpu = std::clock();
  const TrialCorrector corrector(scene, settings);
  PlanCorrection c;
  c.observations = corrector.observations();
  c.plant = build_plant(scene, plant_spec);
  c.lead = settings.lead;
  c.state = corrector.start(U0);
  while (!c.state.finished) {
    const int k = static_cast<int>(c.state.trials.size());
    PlantRun run = run_plant(c.plant, c.observations, scene,
                             advanced(commanded_from_controls(scene, c.state.next.controls), settings.lead), k);
    FLING_CHECK(k > 0 || run.ok, plant_spec.file, "", "", "the plan fails on the plant: ", run.failure);
    const TrialMeasurement measured = measurement_of(run);
    corrector.record(c.state, measured.values, plant_spec.file);
    CorrectionTrial t;
    static_cast<TrialRecord&>(t) = c.state.trials.back();
    if (run.ok)
      for (const TaskObservation& o : c.observations)
        t.true_miss.push_back(observation_miss(o, observe(o, run.states, c.plant.spec.refine, scene.spec.time_step)));
    t.run = std::move(run);
    c.trials.push_back(std::move(t));
    if (on_trial) on_trial(c.trials.back(), c.state);
  }
  c.best_trial = c.state.best_trial;
  c.cpu_seconds = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  return c;
}

}  // namespace fling
