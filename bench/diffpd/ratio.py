# SPDX-License-Identifier: MIT
"""bench/run.sh's ratio to DiffPD: diffpd_rollout's RESULT lines against RolloutFloor/plain/chord (median
over repetitions) from bench_step's Google Benchmark JSON. usage: python3 ratio.py DIFFPD.txt STEP.json..."""
import json
import statistics
import sys


def main():
    fling, medians = {}, {}  # single runs; the median aggregates of repeated ones (run.sh reports only those)
    for path in sys.argv[2:]:
        for b in json.load(open(path)).get("benchmarks", []):
            name = b.get("run_name", b["name"])
            if not name.startswith("RolloutFloor/plain/chord/") or "rollout_cpu_s" not in b:
                continue
            if b.get("run_type") == "iteration":
                fling.setdefault(int(b["nodes"]), []).append((b["rollout_cpu_s"], b["rollout_s"]))
            elif b.get("aggregate_name") == "median":
                medians[int(b["nodes"])] = [(b["rollout_cpu_s"], b["rollout_s"])]
    fling.update(medians)
    print(f"{'nodes':>6}  {'fling CPU s (wall)':>20}  {'DiffPD fwd + bwd CPU s (wall)':>32}  {'DiffPD / fling CPU':>18}")
    for line in open(sys.argv[1]):
        if not line.startswith("RESULT "):
            continue
        r = dict(kv.split("=", 1) for kv in line.split()[1:] if "=" in kv)
        n = int(r["nodes"])
        if r.get("status") != "ok":
            print(f"{n:>6}  DiffPD failed: {line.strip()}")
            continue
        dcpu = float(r["forward_cpu_s"]) + float(r["backward_cpu_s"])
        dwall = float(r["forward_s"]) + float(r["backward_s"])
        if n not in fling:
            print(f"{n:>6}  {'(no fling run)':>20}  {dcpu:>15.4g} ({dwall:.4g})")
            continue
        cpu = statistics.median(c for c, _ in fling[n])
        wall = statistics.median(w for _, w in fling[n])
        print(f"{n:>6}  {cpu:>11.4g} ({wall:.4g})  {dcpu:>21.4g} ({dwall:.4g})  {dcpu / cpu:>17.1f}x")


if __name__ == "__main__":
    main()
