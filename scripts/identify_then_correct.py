#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 20's scenes on the mismatched plant by identification first (docs/robustness.md): trial 0 runs the
nominal plan on the plant and captures its markers; the material is identified from that capture with the
joints as executed; the scene is re-planned at the plant's step on the identified material; then corrected trial
by trial on the same plant.

    /usr/bin/python3 scripts/identify_then_correct.py [--scene whip_1] [--fling build/fling] [--out DIR]
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def strip_comments(text):
    """The scene files allow // line comments (JSON with comments)."""
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("//"))


def run(cmd, quiet=True):
    print("$", " ".join(str(c) for c in cmd), file=sys.stderr)
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=quiet, text=True).stdout


def read_trajectory(path):
    """A joint trajectory CSV: times and rows of joint values (the header's order)."""
    with open(path) as f:
        rows = [line.strip().split(",") for line in f if line.strip() and not line.startswith("#")]
    return [float(r[0]) for r in rows[1:]], [[float(v) for v in r[1:]] for r in rows[1:]]


def at(times, values, t):
    """Linear interpolation; before the first sample the first value (the robot at rest)."""
    if t <= times[0]:
        return values[0]
    for k in range(1, len(times)):
        if t <= times[k]:
            s = (t - times[k - 1]) / (times[k] - times[k - 1])
            return [a + s * (b - a) for a, b in zip(values[k - 1], values[k])]
    return values[-1]


def tracking_delay(commanded, executed):
    """The delay d that best explains the encoders: min over d of Σ_t ‖q_executed(t) − q_commanded(t − d)‖²
    (a grid of 0.25 ms up to 100 ms, then a parabola through the best three)."""
    ct, cv = read_trajectory(commanded)
    et, ev = read_trajectory(executed)
    grid = [0.00025 * k for k in range(401)]
    cost = [sum(sum((a - b) ** 2 for a, b in zip(q, at(ct, cv, t - d))) for t, q in zip(et, ev)) for d in grid]
    k = min(range(1, len(grid) - 1), key=lambda i: cost[i])
    a, b, c = cost[k - 1], cost[k], cost[k + 1]
    shift = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c > 0 else 0.0
    return grid[k] + shift * 0.00025


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fling", default=str(ROOT / "build" / "fling"))
    ap.add_argument("--scene", default="whip_1", help="a scene of scenes/ with a <scene>_markers.csv beside it")
    ap.add_argument("--out", default=None, help="default: out/identify_then_correct/<scene>")
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--replan-step", choices=["plant", "scene"], default="plant",
                    help="re-plan at the plant's step (h/4: no discretization mismatch) or at the scene's h (faster)")
    ap.add_argument("--params", default="density,shear_modulus,bulk_modulus,damping",
                    help="what to identify (density matters through contact and the attachments' coupling)")
    ap.add_argument("--lambda", dest="lam", type=float, default=1e-8, help="the corrector's initial λ")
    ap.add_argument("--lead", default="auto",
                    help="send the re-planned throws this early, s: 'auto' estimates the robot's tracking delay from "
                         "throw 0's encoders against its command; 'none' sends them on time")
    ap.add_argument("--report-only", action="store_true", help="run nothing: the table and plot of an earlier run's --out")
    a = ap.parse_args()
    global run
    if a.report_only:
        run = lambda cmd: None  # noqa: E731  (every file is already there)
    out = Path(a.out) if a.out else ROOT / "out" / "identify_then_correct" / a.scene
    out.mkdir(parents=True, exist_ok=True)
    scene = json.loads(strip_comments((ROOT / "scenes" / f"{a.scene}.json").read_text()))
    scene["robot"]["urdf"] = str(ROOT / "robots" / "yumi" / "yumi.urdf")
    # The plant as absolute values (overrides scale the scene they are applied to: the plant must not change
    # when the model does): the foam 30 % stiffer, 15 % lighter, 0.5/s of drag, joints 15 ms late, 0.1 mm noise,
    # at the scene's h/4.
    m = scene["object"]["material"]
    plant = {"name": "mismatch_absolute",
             "overrides": {"shear_modulus": 1.3 * m["shear_modulus"], "bulk_modulus": 1.3 * m["bulk_modulus"],
                           "density": 0.85 * scene["object"]["density"], "damping": 0.5},
             "tracking": {"delay": 0.015}, "noise": {"position": 1e-4, "seed": 1}, "refine": 4}
    (out / "plant.json").write_text(json.dumps(plant, indent=1))
    model = out / f"{a.scene}.json"
    model.write_text(json.dumps(scene, indent=1))
    markers = ROOT / "scenes" / f"{a.scene}_markers.csv"
    run([a.fling, "solve", model, "--quiet", "--refine", "1", "--out", out / "nominal"])
    run([a.fling, "execute", model, "--plan", out / "nominal", "--plant", out / "plant.json",
         "--markers", markers, "--capture-rate", 200, "--out", out / "trial_0"])
    h = scene["integrator"]["time_step"] / 4
    run([a.fling, "identify", model, "--data", out / "trial_0" / "motion.csv", "--controls",
         out / "trial_0" / "controls.csv", "--markers", markers, "--params", a.params,
         "--init", "damping=0.1", "--time-step", h, "--quiet", "--out", out / "identified"])
    fine = dict(scene)
    fine["name"] = f"{a.scene}_identified"
    if a.replan_step == "plant":
        fine["integrator"] = dict(scene["integrator"], time_step=h, steps=4 * scene["integrator"]["steps"])
    fine["material_override"] = str(out / "identified" / "identified.json")
    identified_scene = out / f"{a.scene}_identified.json"
    identified_scene.write_text(json.dumps(fine, indent=1))
    # The same plant, relative to the identified model's file: absolute values, at its step.
    (out / "plant_fine.json").write_text(json.dumps(dict(plant, refine=1 if a.replan_step == "plant" else 4), indent=1))
    if a.replan_step == "plant":
        # At the scene's h first, then at the plant's step from that plan (the accuracy loop's way: from
        # scratch at 160 steps the one-arm cloth's Newton crawled, 48 iterations without converging).
        coarse = dict(fine, integrator=scene["integrator"], name=f"{a.scene}_identified_coarse")
        coarse_scene = out / f"{a.scene}_identified_coarse.json"
        coarse_scene.write_text(json.dumps(coarse, indent=1))
        run([a.fling, "solve", coarse_scene, "--quiet", "--refine", "1", "--out", out / "replanned_coarse"])
        run([a.fling, "solve", identified_scene, "--quiet", "--refine", "1", "--initial",
             out / "replanned_coarse" / "controls.csv", "--out", out / "replanned"])
    else:
        run([a.fling, "solve", identified_scene, "--quiet", "--refine", "1", "--out", out / "replanned"])
    lead = {"none": 0.0, "auto": None}.get(a.lead)
    if lead is None:
        lead = float(a.lead) if a.lead != "auto" else tracking_delay(out / "nominal" / "controls.csv",
                                                                   out / "trial_0" / "controls.csv")
    print(f"lead: {lead * 1e3:.2f} ms (the plant's delay: {plant['tracking']['delay'] * 1e3:g} ms)")
    run([a.fling, "correct", identified_scene, "--plan", out / "replanned", "--plant", out / "plant_fine.json",
         "--trials", a.trials, "--lambda", a.lam, "--lead", lead, "--out", out / "corrected"])
    identified = json.loads((out / "identified" / "identified.json").read_text())["parameters"]
    t0 = json.loads((out / "trial_0" / "summary.json").read_text())
    c = json.loads((out / "corrected" / "summary.json").read_text())
    print("identified:", {k: round(v, 4) for k, v in identified.items()},
          "plant:", {k: round(v, 4) for k, v in plant["overrides"].items()})
    names = [o["name"] for o in t0["measured"]]
    unit = {o["name"]: ("m/s" if o["kind"] == "velocity" else "mm") for o in t0["measured"]}
    scale = {n: (1 if unit[n] == "m/s" else 1e3) for n in names}
    print("| throw | plan | " + " | ".join(f"{n}, {unit[n]}" for n in names) + " |")
    print("|---|---|" + "---|" * len(names))
    # Throw 0's misses as the corrector's "true" ones: positions from the noise-free task metrics, velocities
    # from the measurement (their noise is ~ 1e-4 m / h).
    true0 = {o["name"]: o["miss"] for o in t0["measured"]}
    true0.update({m["name"]: m.get("distance", m.get("mean_distance")) for m in t0["task"] if m["kind"] != "velocity"})
    print(f"| 0 | nominal (h = {scene['integrator']['time_step'] * 1e3:g} ms) | " +
          " | ".join(f"{scale[n] * true0[n]:.2f}" for n in names) + " |")
    for t in c["trials"]:
        step = "h/4" if a.replan_step == "plant" else "h"
        what = f"re-planned on the identified material ({step})" if t["trial"] == 0 else f"correction {t['trial']}"
        flag = "" if t["accepted"] else " (rejected)"
        miss = {m["name"]: m["miss"] for m in t["true"]}
        print(f"| {t['trial'] + 1} | {what}{flag} | " + " | ".join(f"{scale[n] * miss[n]:.2f}" for n in names) + " |")
    plot(out, a.scene, names, unit, scale, true0, c["trials"])


def plot(out, scene, names, unit, scale, true0, trials):
    """miss_per_throw.png: every task term's true miss per throw (log scale), rejected throws hollow."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib (Debian's python3-matplotlib, for /usr/bin/python3): no plot", file=sys.stderr)
        return
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.2), squeeze=False)
    for ax, n in zip(axes[0], names):
        xs = [0] + [t["trial"] + 1 for t in trials]
        ys = [scale[n] * true0[n]] + [scale[n] * {m["name"]: m["miss"] for m in t["true"]}[n] for t in trials]
        accepted = [True] + [t["accepted"] for t in trials]
        ax.semilogy(xs, ys, "-", color="tab:blue", lw=1)
        ax.semilogy([x for x, k in zip(xs, accepted) if k], [y for y, k in zip(ys, accepted) if k], "o", color="tab:blue",
                    label="accepted")
        ax.semilogy([x for x, k in zip(xs, accepted) if not k], [y for y, k in zip(ys, accepted) if not k], "o",
                    mfc="none", color="tab:blue", label="rejected")
        ax.set_xticks(xs)
        ax.set_xlabel("throw (0 nominal, 1 re-planned on the identified material, then corrections)", fontsize=7)
        ax.set_ylabel(f"{n} miss, {unit[n]}")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{scene} on the mismatched plant: identify from throw 0, re-plan, correct", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "miss_per_throw.png", dpi=110)
    print(f"wrote {out / 'miss_per_throw.png'}", file=sys.stderr)


if __name__ == "__main__":
    main()
