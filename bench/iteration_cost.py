#!/usr/bin/env python3
"""What an optimizer iteration costs, in rollouts, on each scene (issue #25: "a Newton iteration ≤ 2
rollouts"; "DDP ≤ 5× Newton per iteration").

    bench/iteration_cost.py BUILD_DIR OUT_DIR [--scenes a,b] [--solvers newton,ddp] [--table FILE]

Runs `fling solve SCENE --solver S -q` for each scene and solver (outputs in OUT_DIR/<scene>_<solver>/) and
reads its convergence.csv and summary.json. One rollout is the line search's mean rollout time (its
candidates, plain, and the accepted one's step factors); an iteration costs its derivatives, its linear
solves and its line search, so

    iteration / rollout = (Σ derivatives + Σ solves + Σ line-search rollouts) / iterations / one rollout

The same iteration over a fixed unit, one plain simulation of the final plan (summary.json's
plain_rollout_seconds, the replay's rollout: the unit does not shrink when the line search gets cheaper), is the last column.

(wall seconds of the solver's own log, so a ratio on a loaded machine is fair where absolute times are not).
CPU s / iteration is the process CPU time over the iterations (summary.json's cpu_seconds), and with two
solvers the table gives the second's per-iteration CPU time over the first's. Not part of `make test`: the
two-arm cloths take minutes each."""
import argparse
import csv
import json
import os
import subprocess
import sys

SCENES = ["pendulum_hit_1", "pendulum_hit_2", "pendulum_hit_4", "whip_1", "whip_2",
          "cloth_toss_1arm", "cloth_toss_2arm", "cloth_flip_2arm"]


def iteration_cost(folder):
    with open(os.path.join(folder, "convergence.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    its = len(rows) - 1  # row 0 is the initial guess (its derivatives belong to iteration 1)
    rollouts = sum(int(r["rollouts"]) for r in rows[1:])
    rollout_s = sum(float(r["rollout_seconds"]) for r in rows[1:])
    derivative_s = sum(float(r["derivative_seconds"]) for r in rows[:-1])
    solve_s = sum(float(r["solve_seconds"]) + float(r["transition_seconds"]) for r in rows[1:])
    one = rollout_s / rollouts if rollouts else float("nan")
    plain = summary.get("plain_rollout_seconds", float("nan"))
    exact = sum(int(r["exact_hessian"]) for r in rows[1:])
    return {
        "iterations": its,
        "status": summary["status"],
        "objective": summary["objective"],
        "rollouts_per_line_search": rollouts / its if its else float("nan"),
        "derivatives_in_rollouts": derivative_s / its / one if its else float("nan"),
        "solve_in_rollouts": solve_s / its / one if its else float("nan"),
        "iteration_in_rollouts": (derivative_s + solve_s + rollout_s) / its / one if its else float("nan"),
        "exact_iterations": exact,
        "rollout_s": one,
        "plain_rollout_s": plain,
        "iteration_in_plain_rollouts": (derivative_s + solve_s + rollout_s) / its / plain if its else float("nan"),
        "cpu_s": summary["cpu_seconds"],
        "cpu_per_iteration": summary["cpu_seconds"] / its if its else float("nan"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--solvers", default="newton")
    ap.add_argument("--table", help="also write the Markdown table here")
    ap.add_argument("--report-only", action="store_true", help="read OUT_DIR's earlier solves, run nothing")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    fling = os.path.join(args.build, "fling")
    solvers = args.solvers.split(",")
    results = {}
    for scene in args.scenes.split(","):
        for solver in solvers:
            folder = os.path.join(args.out, f"{scene}_{solver}")
            if not args.report_only:
                print(f"{scene} / {solver} ...", file=sys.stderr, flush=True)
                cmd = [fling, "solve", os.path.join(root, "scenes", scene + ".json"), "--solver", solver,
                       "-o", folder, "-q"]
                if subprocess.run(cmd).returncode != 0:
                    print(f"  {' '.join(cmd)} failed", file=sys.stderr)
                    continue
            elif not os.path.exists(os.path.join(folder, "summary.json")):
                continue  # not solved with this solver
            results[(scene, solver)] = iteration_cost(folder)

    head = ("| scene | solver | status | iterations | one rollout (s) | rollouts per line search | derivatives "
            "(rollouts) | iteration (rollouts) | exact-Hessian iterations | CPU s | CPU s / iteration | plain "
            "rollout (s) | iteration (plain rollouts) |")
    if len(solvers) > 1:
        head += f" CPU / iteration against {solvers[0]} |"
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for (scene, solver), r in results.items():
        line = (f"| {scene} | {solver} | {r['status']} | {r['iterations']} | {r['rollout_s']:.3g} | "
                f"{r['rollouts_per_line_search']:.2f} | {r['derivatives_in_rollouts']:.2f} | "
                f"**{r['iteration_in_rollouts']:.2f}** | {r['exact_iterations']} | {r['cpu_s']:.1f} | "
                f"{r['cpu_per_iteration']:.3g} | {r['plain_rollout_s']:.3g} | {r['iteration_in_plain_rollouts']:.2f} |")
        if len(solvers) > 1:
            base = results.get((scene, solvers[0]))
            line += f" {r['cpu_per_iteration'] / base['cpu_per_iteration']:.1f} |" if base else " — |"
        lines.append(line)
    table = "\n".join(lines)
    print(table)
    if args.table:
        with open(args.table, "w") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    main()
