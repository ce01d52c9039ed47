#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs the benchmarks and writes bench/results/<stamp>-<mode>.csv (one row per benchmark and aggregate),
# a side file <stamp>-<mode>.machine.txt (CPU, cores, build type, date, commit, load), and prints a short
# table. Not part of `make test`.
#
#   bash bench/run.sh BUILD_DIR          quick: every physics benchmark, steps and rollouts up to 1k nodes,
#                                        factorizations and the rollout floor (RolloutFloor) at 5k nodes,
#                                        the solver parts at 68 and 1k nodes,
#                                        the solver figures' quick sweep (fling_sweep, bench/plot.py), and
#                                        what a Newton iteration costs in rollouts (bench/iteration_cost.py)
#   bash bench/run.sh BUILD_DIR --full   everything, up to the 10k-node rollouts of every backend and
#                                        scheme and the long sweeps (hours on 2 cores)
#
# When BUILD_DIR has bench/diffpd/diffpd_rollout (an optional target against an external DiffPD build,
# bench/diffpd/README.md), the ratio of DiffPD's forward + backward to fling's rollout is printed too (68 and
# 1025 nodes; 5100 with --full); without it that part is skipped.
#
# The sweep writes bench/results/<stamp>-<mode>-sweep/ (points.csv, fig3/5/8/9.csv, knots.csv, the PNGs,
# tables.md).
#
# Environment: REPS (repetitions of the fast benchmarks, default 3; medians are reported), MICRO (0: skip the
# Google Benchmark part, run only the sweep), ITERATION_COST (0: skip the iteration costs),
# FIGURES (the sweep's figures, default fig3,fig5,fig8,fig9,knots; empty: no sweep), SWEEP_ARGS (more arguments
# for fling_sweep, e.g. "--budget 30"),
# OMP_NUM_THREADS (default: all cores), OMP_WAIT_POLICY (default passive: on a shared machine, libgomp's
# spinning idle workers otherwise steal the core the factorization runs on; see docs/benchmarks.md).
set -euo pipefail

usage() { echo "usage: bash bench/run.sh BUILD_DIR [--full]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
build=$1
mode=quick
[[ ${2:-} == --full ]] && mode=full
[[ $# -le 2 && ( -z ${2:-} || ${2:-} == --full ) ]] || usage

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
for b in bench_physics bench_linear_solver bench_step bench_solvers fling_sweep; do
  [[ -x $build/bench/$b ]] || { echo "missing $build/bench/$b: cmake --build $build --target $b" >&2; exit 1; }
done

reps=${REPS:-3}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-$(nproc)}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
stamp=$(date +%Y%m%d-%H%M%S)
out=$here/results
mkdir -p "$out"
base=$out/$stamp-$mode
tmp=$out/$stamp-$mode  # raw JSON goes to $tmp.*.json.tmp (git-ignored)

{
  echo "date: $(date -Iseconds)"
  echo "mode: $mode"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
  echo "nproc: $(nproc)"
  echo "omp_num_threads: $OMP_NUM_THREADS"
  echo "omp_wait_policy: $OMP_WAIT_POLICY"
  echo "blas: $(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3 2>/dev/null || echo unknown)"
  echo "build_type: $(grep -m1 '^CMAKE_BUILD_TYPE:' "$build/CMakeCache.txt" | cut -d= -f2)"
  echo "compiler: $(grep -m1 '^CMAKE_CXX_COMPILER:' "$build/CMakeCache.txt" | cut -d= -f2)"
  echo "arch: -march=$(grep -m1 '^FLING_ARCH:' "$build/CMakeCache.txt" | cut -d= -f2) (CMake FLING_ARCH; x86-64-v3 is the portable default, native this CPU only)"
  echo "commit: $(git -C "$here/.." rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$here/.." diff --quiet 2>/dev/null || echo ' (dirty)')"
  echo "loadavg_start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "repetitions: $reps (medians reported for repeated benchmarks)"
} > "$base.machine.txt"

# run BINARY NAME REPS FILTER [extra args]: one benchmark invocation, JSON to $tmp.NAME.json.tmp.
runs=()
run() {
  local bin=$1 name=$2 n=$3 filter=$4
  shift 4
  echo "== $bin $name (repetitions $n)" >&2
  "$build/bench/$bin" --benchmark_filter="$filter" --benchmark_repetitions="$n" \
    --benchmark_report_aggregates_only="$([[ $n -gt 1 ]] && echo true || echo false)" \
    --benchmark_out="$tmp.$name.json.tmp" --benchmark_out_format=json "$@" >&2
  runs+=("$tmp.$name.json.tmp")
}

small='/(17x2x2|41x5x5)/'
if [[ ${MICRO:-1} != 0 ]]; then
run bench_physics physics "$reps" '.' --benchmark_min_time=0.1
run bench_linear_solver solver_small "$reps" "$small"
run bench_step step_small "$reps" "$small"
if [[ $mode == quick ]]; then
  run bench_linear_solver solver_5k 1 '/51x10x10/'
  run bench_step floor_5k 1 'RolloutFloor/.*/51x10x10/'  # issue #25's rollout floor at 5100 nodes (~3 min)
else
  run bench_linear_solver solver_large 1 '/(51x10x10|101x10x10)/'
  run bench_step step_large 1 '/(51x10x10|101x10x10)/'
fi
[[ -x $build/bench/bench_fk ]] && run bench_fk fk "$reps" '.' --benchmark_min_time=0.1
run bench_solvers solvers_68 "$reps" 'along:17/' --benchmark_min_time=0.2
run bench_solvers solvers_1k 1 'along:41/'
run bench_solvers pendulum_floor "$reps" 'Pendulum'  # a Newton direction's Cholesky against a rollout
[[ $mode == full ]] && run bench_solvers solvers_10k 1 'along:101/'

echo "loadavg_end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$base.machine.txt"
python3 "$here/summarize.py" "$base.csv" "${runs[@]}"
echo "wrote $base.csv and $base.machine.txt"

# Issue #25's ratio to DiffPD, only when the build has diffpd_rollout (configured with -DFLING_DIFFPD_DIR=...,
# bench/diffpd/README.md): DiffPD's forward + backward against RolloutFloor/plain/chord, CPU seconds.
diffpd=$build/bench/diffpd/diffpd_rollout
if [[ -x $diffpd ]]; then
  : > "$base.diffpd.txt"
  for size in "17 2 2 $reps" "41 5 5 1" $([[ $mode == full ]] && echo "51_10_10_1"); do
    read -r nx ny nz n <<< "${size//_/ }"
    echo "== diffpd_rollout $nx $ny $nz (repetitions $n)" >&2
    "$diffpd" "$nx" "$ny" "$nz" --reps "$n" | tee -a "$base.diffpd.txt" >&2
  done
  python3 "$here/diffpd/ratio.py" "$base.diffpd.txt" "${runs[@]}"
else
  echo "(no $diffpd: the ratio to DiffPD is skipped; bench/diffpd/README.md builds it)"
fi
fi

# Issue #25's "what an iteration costs": Newton's iteration in rollouts on the Table I scenes (and DDP's
# against Newton's on the rods). Quick: the scenes that take seconds; --full: all eight (the two-arm cloths
# take minutes). The solves' folders are scratch ($tmp.iteration-cost*.tmp, git-ignored); the table is kept.
# ITERATION_COST=0 skips it.
if [[ ${ITERATION_COST:-1} != 0 ]]; then
  if [[ $mode == full ]]; then
    python3 "$here/iteration_cost.py" "$build" "$tmp.iteration-cost.tmp" --solvers newton --table "$base-iteration-cost.md"
    python3 "$here/iteration_cost.py" "$build" "$tmp.iteration-cost-ddp.tmp" --scenes whip_1,whip_2 --solvers newton,ddp \
      --table "$base-iteration-cost-ddp.md"
  else
    python3 "$here/iteration_cost.py" "$build" "$tmp.iteration-cost.tmp" --solvers newton \
      --scenes pendulum_hit_1,pendulum_hit_2,pendulum_hit_4,whip_1,whip_2,cloth_toss_1arm --table "$base-iteration-cost.md"
  fi
fi

figures=${FIGURES-fig3,fig5,fig8,fig9,knots}
if [[ -n $figures ]]; then
  sweep=$base-sweep
  # shellcheck disable=SC2086  # SWEEP_ARGS is a list of arguments
  "$build/bench/fling_sweep" --out "$sweep" --figures "$figures" $([[ $mode == full ]] && echo --full) ${SWEEP_ARGS:-}
  echo "loadavg_end_sweep: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$base.machine.txt"
  echo "date_end_sweep: $(date -Iseconds)" >> "$base.machine.txt"
  # Debian's python3-matplotlib belongs to /usr/bin/python3, which another python3 on PATH may shadow.
  py=""
  for candidate in python3 /usr/bin/python3; do
    if "$candidate" -c 'import matplotlib' 2>/dev/null; then py=$candidate; break; fi
  done
  if [[ -n $py ]]; then
    "$py" "$here/plot.py" "$sweep"
  else
    echo "no matplotlib (scripts/install-deps.sh installs python3-matplotlib): CSVs only in $sweep" >&2
  fi
fi
