#!/usr/bin/env bash
# Runs libFuzzer targets built in BUILD (make fuzz): each for SECONDS, starting from its committed seeds
# (fuzz/corpus/<name>/, read only) and a working corpus in BUILD/corpus/<name>/ that grows across runs.
# A crash, leak, timeout or out-of-memory stops with the reproducer in BUILD/artifacts/; fix it and copy the
# file into fuzz/corpus/<name>/ as a regression input (the replay test in `make test` runs it from then on).
# Usage: fuzz/run.sh BUILD SECONDS NAME...   (FUZZ_RUNS=N in the environment: also stop each after N inputs)
set -euo pipefail
build=$1
seconds=$2
shift 2
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$build/artifacts"
summary=()
for name in "$@"; do
  mkdir -p "$build/corpus/$name"
  dict=()
  if [ -f "$here/dict/$name.dict" ]; then dict=(-dict="$here/dict/$name.dict"); fi
  log="$build/fuzz_$name.log"
  echo "fuzz: $name for ${seconds}s (log: $log)"
  status=0
  runs_flag=()
  if [ -n "${FUZZ_RUNS:-}" ]; then runs_flag=(-runs="$FUZZ_RUNS"); fi
  "$build/fuzz/fuzz_$name" -max_total_time="$seconds" "${runs_flag[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" "${dict[@]}" \
    "$build/corpus/$name" "$here/corpus/$name" > "$log" 2>&1 || status=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  summary+=("$name: $runs executions, exit $status")
  if [ "$status" -ne 0 ]; then
    tail -40 "$log"
    echo "fuzz: $name FAILED; reproducer in $build/artifacts/" >&2
    printf '%s\n' "${summary[@]}"
    exit "$status"
  fi
done
printf 'fuzz: %s\n' "${summary[@]}"
