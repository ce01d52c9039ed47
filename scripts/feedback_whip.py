#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 21's measurement (docs/feedback.md): whip_1's plan on the whip_push plant under open loop, DDP's
feedback law and MPC; a table of misses and real-time factors, and the plot of the tip paths.

    /usr/bin/python3 scripts/feedback_whip.py [--fling build/fling] [--out out/feedback] [--png docs/images/feedback_whip_1.png]
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd):
    print("$", " ".join(str(c) for c in cmd), file=sys.stderr)
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL)


def read_path(folder):
    rows = (folder / "path.csv").read_text().splitlines()[1:]
    return [tuple(float(v) for v in r.split(",")) for r in rows]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fling", default=str(ROOT / "build" / "fling"))
    ap.add_argument("--out", default=str(ROOT / "out" / "feedback"))
    ap.add_argument("--png", default=str(ROOT / "docs" / "images" / "feedback_whip_1.png"))
    a = ap.parse_args()
    out = Path(a.out)
    scene = ROOT / "scenes" / "whip_1.json"
    plant = ROOT / "scenes" / "plants" / "whip_push.json"
    noisy = ROOT / "scenes" / "plants" / "whip_push_noisy.json"
    run([a.fling, "solve", scene, "--quiet", "--refine", "1", "--out", out / "plan"])
    common = [a.fling, "control", scene, "--plan", out / "plan", "--quiet"]
    runs = {
        "open loop": ["--controller", "open_loop"],
        "DDP gains (λ = 1e-6)": ["--controller", "feedback"],
        "DDP gains (λ = 10)": ["--controller", "feedback", "--gains-lambda", "10"],
        "MPC, tick 25 ms, 1 it": ["--controller", "mpc", "--tick", "0.025", "--iterations", "1", "--latency", "cpu"],
        "MPC, tick 100 ms, 1 it": ["--controller", "mpc", "--tick", "0.1", "--iterations", "1", "--latency", "cpu"],
        "MPC, tick 125 ms, ≤ 4 its in 110 ms": ["--controller", "mpc", "--tick", "0.125", "--iterations", "4",
                                                "--time-budget", "0.11", "--latency", "cpu"],
        "MPC, tick 125 ms, ≤ 4 its in 110 ms, latency 110 ms fixed": ["--controller", "mpc", "--tick", "0.125",
                                                                      "--iterations", "4", "--time-budget", "0.11",
                                                                      "--latency", "0.11"],
        "MPC on 8 markers (σ = 0.1 mm), tick 125 ms": ["--controller", "mpc", "--tick", "0.125", "--iterations", "4",
                                                       "--time-budget", "0.11", "--latency", "cpu", "--markers",
                                                       ROOT / "scenes" / "whip_1_markers.csv"],
    }
    results = {}
    for i, (name, args) in enumerate(runs.items()):
        folder = out / f"run_{i}"
        plant_file = noisy if "markers" in name else plant
        run(common + ["--plant", plant_file] + args + ["--out", folder])
        results[name] = (folder, json.loads((folder / "summary.json").read_text()))
    print("| controller | hit miss, mm | tip speed, m/s | updates | real-time factor max / mean | CPU s |")
    print("|---|---|---|---|---|---|")
    for name, (folder, s) in results.items():
        task = {m["name"]: m for m in s["task"]}
        rtf = s["real_time_factor"]
        print(f"| {name} | {1e3 * task['hit']['distance']:.2f} | {task['tip_speed']['speed']:.2f} | {len(s['ticks'])} | "
              f"{rtf['max']:.2f} / {rtf['mean']:.2f} | {s['cpu_seconds']:.2f} |")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: no plot", file=sys.stderr)
        return
    target = json.loads(scene.read_text())["objective"]["targets"][0]["position"]
    fig, (side, top) = plt.subplots(1, 2, figsize=(11, 4.2))
    shown = ["open loop", "DDP gains (λ = 10)", "MPC, tick 125 ms, ≤ 4 its in 110 ms"]
    for name in shown:
        p = read_path(results[name][0])
        side.plot([r[1] for r in p], [r[3] for r in p], label=name)
        top.plot([r[1] for r in p], [r[2] for r in p], label=name)
    for ax, j, label in ((side, 2, "z, m"), (top, 1, "y, m")):
        ax.plot([target[0]], [target[j]], "kx", markersize=10, label="target")
        ax.set_xlabel("x, m")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    side.set_title("whip_1's tip on the plant: side view")
    top.set_title("top view (the push at t = 0.5 s is along +y)")
    side.legend(fontsize=8)
    fig.tight_layout()
    Path(a.png).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.png, dpi=110)
    print("wrote", a.png, file=sys.stderr)


if __name__ == "__main__":
    main()
