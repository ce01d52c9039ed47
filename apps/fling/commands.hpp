// SPDX-License-Identifier: MIT
#pragma once
#include <CLI/CLI.hpp>

namespace fling::cli {

/// `fling simulate SCENE --out DIR`: forward simulation, ParaView series, states CSV, summary.json.
void add_simulate(CLI::App& app);
/// `fling solve SCENE --solver newton --out DIR`: trajectory optimization; controls, states, convergence log.
void add_solve(CLI::App& app);
/// `fling evaluate SCENE --controls FILE [--gradient]`: the objective, each term, and optionally dO/dU.
void add_evaluate(CLI::App& app);
/// `fling identify SCENE --data MOTION.csv (or .c3d) --markers M.csv --params mu,kappa`: material identification.
void add_identify(CLI::App& app);
/// `fling execute SCENE --plan DIR --plant PLANT.json`: the plan on a mismatched plant (api/execute_plan.hpp).
void add_execute(CLI::App& app);
/// `fling ingest SCENE TRIAL_DIR --markers M.csv --robot-markers R.csv`: a lab's recording of a throw to the
/// measured task observations, with the frame, clocks and tracking estimated from it (api/trial_ingest.hpp).
void add_ingest(CLI::App& app);
/// `fling correct SCENE --state DIR --measured TRIAL` (a robot, one throw per call) or `--plan DIR --plant PLANT.json`
/// (a simulated plant): trial-to-trial correction (controller/trial_corrector.hpp, api/correct_plan.hpp).
void add_correct(CLI::App& app);
/// `fling control SCENE --plan DIR --plant PLANT.json --controller mpc`: closed loop (api/closed_loop.hpp).
void add_control(CLI::App& app);
/// `fling check SCENE`: validates and builds a scene, prints what it holds, runs nothing.
void add_check(CLI::App& app);

/// `fling render DIR --frames 0,10,20 --out pic.png`: a still picture of DIR/index.html by headless Chromium.
void add_render(CLI::App& app);

/// The process exit code the subcommand that ran asked for (0 unless a simulation failed).
int exit_code();
void set_exit_code(int code);

}  // namespace fling::cli
