#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Issue #25's side-by-side table, measured interleaved: per round and bar size, fling's RolloutFloor
# (bench_step, plain and kept, default options), the reference solver (/work/shared/perf/reference_rollout.cpp,
# built as its README says) and DiffPD's forward + backward (diffpd_rollout), each with the load average.
#
#   bash bench/diffpd/side_by_side.sh BUILD_DIR REFERENCE_BINARY OUT.log [ROUNDS_SMALL [ROUNDS_5K]]
#
# ROUNDS_SMALL (default 3) rounds at 68 and 1025 nodes, ROUNDS_5K (default 1) at 5100; each round runs
# every program REPS times (default 3; once at 5100) and logs every figure; bench/diffpd/side_by_side.py
# takes the medians. A missing program is skipped. Environment: DIFFPD_THREADS (thread_ct, default 1),
# DIFFPD_TOL (default 1e-5). No OMP_* variable is set here (what a library user gets).
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: bash bench/diffpd/side_by_side.sh BUILD_DIR REFERENCE_BINARY OUT.log [ROUNDS_SMALL [ROUNDS_5K]]" >&2; exit 2; }
build=$1 ref=$2 log=$3 rounds_small=${4:-3} rounds_5k=${5:-1}
reps=${REPS:-3}
step=$build/bench/bench_step diffpd=$build/bench/diffpd/diffpd_rollout
[[ -x $step ]] || { echo "missing $step" >&2; exit 1; }
[[ -x $ref ]] || { echo "no reference binary $ref: skipped" >&2; ref=""; }
[[ -x $diffpd ]] || { echo "no $diffpd (configure with -DFLING_DIFFPD_DIR=...): DiffPD skipped" >&2; diffpd=""; }

note() { echo "$*" | tee -a "$log"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }
note "# $(date -Iseconds) commit $(git -C "$(dirname "$0")" rev-parse --short HEAD) build $build"
note "# bench_step $(sha256sum "$step" | cut -c1-12) reference ${ref:+$(sha256sum "$ref" | cut -c1-12)} diffpd ${diffpd:+$(sha256sum "$diffpd" | cut -c1-12)}"

one_round() {  # NX NY NZ REPS ROUND
  local nx=$1 ny=$2 nz=$3 n=$4 round=$5 label="$1x$2x$3"
  note "== round $round $label load_before $(load)"
  local json
  json=$(mktemp)
  "$step" --benchmark_filter="RolloutFloor/(plain|kept)/chord/$label/" --benchmark_repetitions="$n" \
    --benchmark_out="$json" --benchmark_out_format=json > /dev/null
  python3 - "$json" "$label" "$round" <<'EOF' | tee -a "$log"
import json, sys
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") == "iteration":
        kind = b["name"].split("/")[1]
        print(f"fling {kind} {sys.argv[2]} round {sys.argv[3]} cpu {b['rollout_cpu_s']:.6g} wall {b['rollout_s']:.6g} "
              f"its {b['newton_its_per_step']:.4g} facts {b['factorizations_per_step']:.4g}")
EOF
  rm -f "$json"
  note "   load $(load)"
  if [[ -n $ref ]]; then
    local solver=ldlt
    [[ $nx -gt 41 ]] && solver=cholmod  # fling's automatic backend takes CHOLMOD supernodal at 5100 nodes
    "$ref" "$nx" "$ny" "$nz" "$solver" "$n" | grep '^rollout' |
      sed -E "s/^rollout cpu=([^ ]*) wall=([^ ]*) its=[^ ]* its_per_step=([^ ]*).*/reference $solver $label round $round cpu \1 wall \2 its \3/" |
      tee -a "$log"
    note "   load $(load)"
  fi
  if [[ -n $diffpd ]]; then
    "$diffpd" "$nx" "$ny" "$nz" --reps "$n" --threads "${DIFFPD_THREADS:-1}" --tol "${DIFFPD_TOL:-1e-5}" |
      sed -E "/^rep /!d; s/^rep [0-9]+: forward ([^ ]*) CPU s \(([^ ]*) wall\), backward ([^ ]*) CPU s \(([^ ]*) wall\)/diffpd newton_cholesky $label round $round fcpu \1 fwall \2 bcpu \3 bwall \4/" |
      tee -a "$log"
    note "   load $(load)"
  fi
}

for ((r = 1; r <= rounds_small; ++r)); do
  one_round 17 2 2 "$reps" "$r"
  one_round 41 5 5 "$reps" "$r"
done
for ((r = 1; r <= rounds_5k; ++r)); do
  one_round 51 10 10 1 "$r"
done
note "# done $(date -Iseconds) load $(load)"
