#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Kills `fling solve` with SIGKILL at random moments and resumes it: the resumed plan must be the uninterrupted
one, bit for bit (controls.csv, knots printed to 17 digits, and the objective of every accuracy level).

    python3 scripts/kill_resume.py BUILD_DIR SCENE [--seeds N] [--kills-per-run K] -- SOLVE_ARGS...

e.g. the accuracy-controlled whip (docs/reliability.md):

    python3 scripts/kill_resume.py build scenes/whip_1.json --seeds 10 -- --knot-spacing 0.025 --accuracy 0.001

Each seed kills one run at a uniformly random moment of the uninterrupted run's duration, resumes it, and (with
--kills-per-run K > 1) kills the resumed run again, K times in all, before letting it finish. Prints one line
per seed and exits 1 if any resumed plan differs.
"""
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time


def run(cmd, kill_after=None):
    """Runs cmd; with kill_after (s), SIGKILLs it then. Returns (exit code or None when killed, seconds)."""
    start = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        code = p.wait(timeout=kill_after)
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGKILL)
        p.wait()
        code = None
    return code, time.monotonic() - start


def plan_of(folder):
    with open(os.path.join(folder, "controls.csv"), "rb") as f:
        controls = f.read()
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    levels = [level["objective"] for level in summary.get("accuracy", {}).get("levels", [])]
    return controls, summary["objective"], levels


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build")
    parser.add_argument("scene")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--kills-per-run", type=int, default=1)
    argv = sys.argv[1:]
    split = argv.index("--") if "--" in argv else len(argv)
    a = parser.parse_args(argv[:split])
    extra = argv[split + 1:]
    fling = os.path.join(a.build, "fling")
    root = tempfile.mkdtemp(prefix="fling_kill_resume_")
    try:
        reference = os.path.join(root, "reference")
        code, seconds = run([fling, "solve", a.scene, "--out", reference, "--quiet"] + extra)
        if code not in (0, 1):
            sys.exit(f"kill_resume: the uninterrupted solve failed (exit {code})")
        want = plan_of(reference)
        print(f"uninterrupted: exit {code}, {seconds:.1f} s, objective {want[1]:.12e}, {len(want[2])} levels")
        failures = 0
        for seed in range(a.seeds):
            rng = random.Random(seed)
            out = os.path.join(root, f"seed{seed}")
            cmd = [fling, "solve", a.scene, "--out", out, "--quiet"] + extra
            kills = []
            for k in range(a.kills_per_run):
                moment = rng.uniform(0, seconds)
                got, _ = run(cmd, kill_after=moment)
                if got is not None:
                    break  # finished before the kill
                kills.append(moment)
                if os.path.exists(os.path.join(out, "checkpoint.json")):
                    cmd = [fling, "solve", "--resume", out, "--quiet"]
            else:
                got, _ = run(cmd)
            if not os.path.exists(os.path.join(out, "summary.json")):
                got, _ = run(cmd)  # killed before its first checkpoint: start again
            same = got == code and plan_of(out) == want
            failures += not same
            where = ", ".join(f"{m:.2f}" for m in kills) or "none (finished first)"
            print(f"seed {seed}: killed at {where} s; exit {got}; {'same plan, bit for bit' if same else 'DIFFERENT PLAN'}")
        print(f"{a.seeds - failures} of {a.seeds} resumed to the same plan")
        sys.exit(1 if failures else 0)
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
