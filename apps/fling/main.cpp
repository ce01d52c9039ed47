// SPDX-License-Identifier: MIT
// fling: the command line. One file per subcommand; this one only wires them up and reports errors.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "commands.hpp"
#include "fling/core/build_info.hpp"
#include "fling/core/error.hpp"
#include "fling/core/heap_reuse.hpp"

int main(int argc, char** argv) {
  // libgomp's idle workers otherwise spin after each parallel region and steal the core the sparse
  // factorization needs (docs/benchmarks.md: 1k-node rollout 3.5-5.5 s spinning vs 2.1 s passive).
  // Must precede the first parallel region; a user's own setting wins.
  setenv("OMP_WAIT_POLICY", "passive", 0);
  fling::keep_freed_heap_for_reuse();
  CLI::App app{"fling: plans dynamic robot manipulation of deformable objects (implicit FEM, trajectory optimization)"};
  app.set_version_flag("--version", fling::build_description());
  app.require_subcommand(1);
  fling::cli::add_simulate(app);
  fling::cli::add_check(app);
  fling::cli::add_solve(app);
  fling::cli::add_evaluate(app);
  fling::cli::add_identify(app);
  fling::cli::add_execute(app);
  fling::cli::add_control(app);
  fling::cli::add_ingest(app);
  fling::cli::add_correct(app);
  fling::cli::add_render(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const fling::InputError& e) {
    std::fprintf(stderr, "fling: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fling: internal error: %s\n", e.what());
    return 3;
  }
  return fling::cli::exit_code();
}
