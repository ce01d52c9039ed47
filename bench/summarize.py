# SPDX-License-Identifier: MIT
"""Google Benchmark JSON files -> one CSV (every row, every counter) and a short table on stdout.

usage: python3 bench/summarize.py OUT.csv RUN.json...
The table shows, per benchmark, the median when repetitions were run and the single run otherwise.
"""
import csv
import json
import sys

FIXED = ["binary", "name", "run_type", "aggregate", "repetitions", "iterations", "real_time", "cpu_time", "time_unit"]
SKIP = set(FIXED) | {"family_index", "per_family_instance_index", "run_name", "repetition_index", "threads",
                     "aggregate_name", "aggregate_unit", "error_occurred", "error_message"}
TABLE_COUNTERS = {"newton_its": "newton_its", "newton_its_per_step": "its/step",
                  "factorizations_per_step": "facts/step", "ms_per_step": "ms/step", "rollout_s": "rollout_s",
                  "rollout_cpu_s": "cpu_s", "elements/s": "elements/s"}


def load(paths):
    rows = []
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        binary = data.get("context", {}).get("executable", "").rsplit("/", 1)[-1]
        for b in data.get("benchmarks", []):
            row = {"binary": binary, "name": b.get("run_name", b["name"]), "run_type": b.get("run_type", ""),
                   "aggregate": b.get("aggregate_name", ""), "repetitions": b.get("repetitions", 1),
                   "iterations": b.get("iterations", ""), "real_time": b.get("real_time", ""),
                   "cpu_time": b.get("cpu_time", ""), "time_unit": b.get("time_unit", "")}
            if b.get("error_occurred"):
                row["error"] = b.get("error_message", "error")
            for k, v in b.items():
                if k not in SKIP and k not in row:
                    row[k] = v
            rows.append(row)
    return rows


def fmt(v):
    if isinstance(v, float):
        if v == 0 or 1e-2 <= abs(v) < 1e5:
            return f"{v:.3g}" if abs(v) < 100 else f"{v:.0f}"
        return f"{v:.3g}"
    return str(v)


def main():
    out, paths = sys.argv[1], sys.argv[2:]
    rows = load(paths)
    columns = FIXED + sorted({k for r in rows for k in r} - set(FIXED))
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(rows)

    shown = [r for r in rows if r["aggregate"] == "median" or (r["run_type"] == "iteration" and r["repetitions"] == 1)]
    for r in shown:
        r["name"] = r["name"].removesuffix("/real_time")
    width = max((len(r["name"]) for r in shown), default=10)
    print(f"{'benchmark':<{width}}  {'time':>12}  " + "  ".join(f"{h:>10}" for h in TABLE_COUNTERS.values()))
    for r in shown:
        time = f"{fmt(r['real_time'])} {r['time_unit']}" if "error" not in r else "ERROR"
        cells = "  ".join(f"{fmt(r[c]) if c in r else '':>10}" for c in TABLE_COUNTERS)
        print(f"{r['name']:<{width}}  {time:>12}  {cells}" + (f"  {r['error']}" if "error" in r else ""))


if __name__ == "__main__":
    main()
