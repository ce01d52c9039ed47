#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""A loop over target positions: swing the pendulum (Table I, pendulum_hit_1) onto targets further and further to
the side, each solve warm-started from the previous plan, and print how the miss and the effort grow.

    python3 examples/target_sweep.py [--offsets 0.16,0.20,0.24]
"""
import argparse
import json
from pathlib import Path

import numpy as np

import fling

SCENES = Path(__file__).resolve().parent.parent / "scenes"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--offsets", default="0.16,0.20,0.24", help="target y offsets from the start (m)")
    parser.add_argument("--max-iterations", type=int, default=50)
    args = parser.parse_args()

    base = json.loads((SCENES / "pendulum_hit_1.json").read_text())
    start_y = base["object"]["point_mass"]["position"][1]
    initial = None
    print(f"{'offset':>8} {'status':>20} {'its':>4} {'miss (mm)':>10} {'max |u_dot| / limit':>20}")
    for offset in (float(v) for v in args.offsets.split(",")):
        spec = json.loads(json.dumps(base))
        spec["objective"]["targets"][0]["position"][1] = start_y + offset
        scene = fling.load_scene(spec, folder=SCENES)
        plan = fling.solve(scene, "newton", initial=initial, max_iterations=args.max_iterations, refine=1)
        initial = plan.controls  # warm start the next, farther target
        miss = next(m["distance"] for m in plan.task if m["kind"] == "target")
        limits = plan.summary()["joint_limits"]
        print(f"{offset:8.2f} {plan.status:>20} {plan.iterations:4d} {1e3 * miss:10.3f} {limits['max_velocity_fraction']:20.2f}")
        assert np.isfinite(plan.objective)


if __name__ == "__main__":
    main()
