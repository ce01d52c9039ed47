#!/usr/bin/env python3
"""Solves the paper's Table I scenes with each solver and writes the measured table (Markdown) that
docs/experiments.md shows.  Usage: scripts/experiments.py BUILD_DIR OUT_DIR [--solvers newton,ddp]
[--scenes a,b] [--ipopt-scenes a,b] [--table FILE]. Each solve's outputs stay in OUT_DIR/<scene>_<solver>/,
its progress log in OUT_DIR/<scene>_<solver>.log."""
import argparse
import json
import os
import subprocess
import sys
import time

SCENES = ["pendulum_hit_1", "pendulum_hit_2", "pendulum_hit_4", "whip_1", "whip_2",
          "cloth_toss_1arm", "cloth_toss_2arm", "cloth_flip_2arm"]
# Direct collocation is run where it converges in minutes (docs/experiments.md, session 8): on the rod it
# takes ~1 CPU s per iteration and on the cloths more, for hundreds to thousands of iterations.
IPOPT_SCENES = ["pendulum_hit_1", "pendulum_hit_2", "pendulum_hit_4"]


def task_text(task):
    parts = []
    # Velocity terms over a window (at_rest, at_rest_34, ...): one entry, the largest speed.
    window = [m for m in task if m["kind"] == "velocity" and m["name"].startswith("at_rest")]
    if len(window) > 1:
        parts.append(f"at rest over {len(window)} steps: ≤ {max(m['speed'] for m in window):.3f} m/s")
    for m in task:
        if m["kind"] == "target":
            parts.append(f"{m['name']} {m['distance'] * 1000:.2f} mm")
        elif m["kind"] == "velocity":
            if len(window) > 1 and m in window:
                continue
            parts.append(f"{m['name']} {m['speed']:.2f} m/s")
        elif m["kind"] == "placement":
            parts.append(f"{m['name']} mean {m['mean_distance'] * 1000:.2f} mm / max {m['max_distance'] * 1000:.2f} mm")
    return "; ".join(parts)


def refined_text(refined):
    """The plan rolled out again at h/f: how far its states move, and its position metrics there."""
    if not refined:
        return "—"
    if not refined.get("ok", False):
        return f"h/{refined['factor']}: rollout fails at step {refined.get('failed_step')}"
    parts = [f"h/{refined['factor']}: Δx ≤ {refined['max_state_difference'] * 1000:.2g} mm"]
    for m in refined["task"]:
        if m["kind"] == "target":
            parts.append(f"{m['name']} {m['distance'] * 1000:.2f} mm")
        elif m["kind"] == "placement":
            parts.append(f"{m['name']} {m['mean_distance'] * 1000:.2f} / {m['max_distance'] * 1000:.2f} mm")
    return "; ".join(parts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("out")
    ap.add_argument("--solvers", default="newton,ddp")
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--ipopt-scenes", default=",".join(IPOPT_SCENES),
                    help="the scenes the solver ipopt runs on (of --scenes)")
    ap.add_argument("--table", default=None, help="write the Markdown table here (default: OUT/experiments.md)")
    ap.add_argument("--collect", action="store_true",
                    help="do not solve: tabulate the summaries already in OUT (missing ones: 'not run')")
    args = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    fling = os.path.join(args.build, "fling")
    rows = []
    for scene in args.scenes.split(","):
        for solver in args.solvers.split(","):
            if solver == "ipopt" and scene not in args.ipopt_scenes.split(","):
                continue
            out = os.path.join(args.out, f"{scene}_{solver}")
            cmd = [fling, "solve", os.path.join(root, "scenes", scene + ".json"), "--solver", solver, "--out", out]
            log_path = out + ".log"  # the solve's progress (iteration, objective, elapsed, estimate): tail -f it
            summary_path = os.path.join(out, "summary.json")
            if args.collect:
                if not os.path.exists(summary_path):
                    rows.append((scene, solver, "not run", "", "", "", "", "", "", ""))
                    continue
                run, wall = subprocess.CompletedProcess(cmd, 0, "", ""), float("nan")
            else:
                print(f"[experiments] {scene} / {solver} ... (progress: {log_path})", file=sys.stderr, flush=True)
                os.makedirs(args.out, exist_ok=True)
                if os.path.exists(summary_path):
                    os.remove(summary_path)  # never tabulate a previous run's result
                start = time.time()
                with open(log_path, "w") as log:
                    run = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, text=True)
                wall = time.time() - start
                if run.returncode != 0 and os.path.exists(summary_path):
                    run = subprocess.CompletedProcess(cmd, 0, "", "")  # not converged: still a result
            if run.returncode != 0 or not os.path.exists(summary_path):
                if not args.collect:
                    print(open(log_path).read(), file=sys.stderr)
                rows.append((scene, solver, "failed", "", "", "", "", "", "", ""))
                continue
            s = json.load(open(summary_path))
            per = s["seconds_per_iteration"]
            lim = s.get("joint_limits", {})
            replay = s.get("replay", {})
            status = s["status"]
            if replay and not replay.get("reproduced", True):  # a fold: a fresh rollout does not reproduce it
                status += (f" (replay fails at step {replay['failed_step']})" if "failed_step" in replay
                           else f" (replay off by {replay['max_state_difference']:.1e} m)")
            rows.append((scene, solver, status, str(s["iterations"]), f"{s['seconds']:.1f}",
                         f"{per['total']:.3f}; {s.get('cpu_seconds', float('nan')) / max(1, s['iterations']):.3f}", f"{s['initial_objective']:.4g} → {s['objective']:.6g}",
                         task_text(s["task"]),
                         f"{lim.get('min_position_margin', float('nan')):.2f} rad / {100 * lim.get('max_velocity_fraction', float('nan')):.0f} %",
                         refined_text(s.get("refined"))))
            print(f"[experiments]   {s['status']} after {s['iterations']} iterations, {wall:.1f} s", file=sys.stderr)
    header = ("| scene | solver | status | iterations | seconds | s/iteration (wall; CPU) | objective (initial → final) | task | "
              "joint margin / peak velocity | same plan at h/2 |\n|---|---|---|---|---|---|---|---|---|---|\n")
    table = header + "".join("| " + " | ".join(r) + " |\n" for r in rows)
    path = args.table or os.path.join(args.out, "experiments.md")
    with open(path, "w") as f:
        f.write(table)
    print(table)


if __name__ == "__main__":
    main()
