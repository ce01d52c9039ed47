#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Solve the rod whip (Table I, whip_1) and plot the tip's speed over time, at the plan's time step and with the
same joint trajectory rolled out at h/2.

    python3 examples/whip_tip_speed.py [--out out/examples/whip]
"""
import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fling  # noqa: E402

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def tip_speed(states: np.ndarray, tip: list[int], h: float) -> np.ndarray:
    """‖v‖ of the tip nodes' mean by backward differences (the scheme's own velocity at BDF1), m/s."""
    mean = states[:, tip, :].mean(axis=1)
    return np.linalg.norm(np.diff(mean, axis=0), axis=1) / h


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/examples/whip")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    scene = fling.load_scene(SCENES / "whip_1.json")
    plan = fling.solve(scene, "newton", callback=lambda it: print(f"  iteration {it.iteration:3d}  O = {it.objective:.6e}"))
    print(plan)
    plan.write(out / "result")
    # The rod's tip: the nodes farthest down at rest.
    rest = scene.rest_positions
    tip = list(np.flatnonzero(rest[:, 2] <= rest[:, 2].min() + 1e-9))

    # The same joint trajectory at h/2: the scene as a dict with half the step and twice the steps, driven by
    # the plan's joints interpolated linearly between its samples (as fling's refined check does).
    h = scene.time_step
    spec = json.loads((SCENES / "whip_1.json").read_text())
    spec["integrator"]["time_step"] = h / 2
    spec["integrator"]["steps"] = 2 * scene.num_steps
    fine = fling.load_scene(spec, folder=SCENES)
    t_plan = np.arange(0, scene.num_steps + 1) * h
    u_plan = np.vstack([scene.initial_controls, plan.controls])
    t_fine = np.arange(1, fine.num_steps + 1) * h / 2
    u_fine = np.column_stack([np.interp(t_fine, t_plan, u_plan[:, j]) for j in range(u_plan.shape[1])])
    simulated = fling.simulate(fine, u_fine)

    speed = tip_speed(plan.states, tip, h)
    plt.figure(figsize=(7, 4))
    plt.plot(t_plan[1:], speed, "o-", label=f"plan, h = {1e3 * h:.1f} ms")
    plt.plot(t_fine, tip_speed(simulated.states, tip, h / 2), ".-", label="same joints at h/2")
    plt.axhline(3.0, color="gray", ls="--", lw=0.8, label="target 3 m/s")
    plt.xlabel("t (s)")
    plt.ylabel("tip speed (m/s)")
    plt.title(f"whip_1: {plan.status}, O = {plan.objective:.3e}")
    plt.legend()
    plt.tight_layout()
    plt.savefig(out / "tip_speed.png", dpi=120)
    fine_speed = tip_speed(simulated.states, tip, h / 2)
    print(f"tip speed at t = 1 s: {speed[-1]:.3f} m/s (at h/2: {fine_speed[-1]:.3f} m/s); plot in {out / 'tip_speed.png'}")


if __name__ == "__main__":
    main()
