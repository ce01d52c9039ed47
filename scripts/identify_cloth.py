#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 22's synthetic truth on the cloth_toss_1arm sheet (docs/identification.md): both dampings separated
by fitting two motions jointly.

The truth is the sheet with η = 0.3 Pa·s (Kelvin–Voigt) and ζ = 0.5 1/s (mass-proportional), BDF2 at
h = 2.5 ms, captured by 10 markers at 100 Hz with 1 mm noise. Motion A is the sheet's Table I plan; motion B
the same plan with a wrist shake (it makes the sheet deform fast while it moves slowly, which is what tells
the strain-rate damping from the drag); motion C, held out, a different shake; motion D a flick of the wrist
from the plan's start pose, then still (the sheet swings and flaps freely). Every parameter starts 2× off;
the fit runs at the truth's h.

    /usr/bin/python3 scripts/identify_cloth.py [--fling build/fling] [--out DIR] [--fits a,joint,abd] [--seed 1]
"""
import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TRUTH = {"density": 50.71, "shear_modulus": 35714.0, "bulk_modulus": 166667.0, "damping": 0.5, "viscosity": 0.3}
START = {"density": 2 * 50.71, "shear_modulus": 2 * 35714.0, "bulk_modulus": 166667.0 / 2, "damping": 1.0,
         "viscosity": 0.15}
H = 0.0025
STEPS = 320


def strip_comments(text):
    """The scene files allow // line comments (JSON with comments)."""
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("//"))


def run(cmd):
    print("$", " ".join(str(c) for c in cmd), file=sys.stderr)
    subprocess.run([str(c) for c in cmd], check=True, capture_output=True, text=True)


def read_controls(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def interpolate(times, values, t):
    for k in range(1, len(times)):
        if t <= times[k] + 1e-12:
            s = (t - times[k - 1]) / (times[k] - times[k - 1])
            return [a + s * (b - a) for a, b in zip(values[k - 1], values[k])]
    return values[-1]


def shaken(header, rows, shakes):
    """The plan sampled at the truth's step, plus a·sin(2π f t) on the named joints under a sin² window on
    [0.1, 0.7] s (zero velocity where it starts and ends)."""
    times = [r[0] for r in rows]
    values = [r[1:] for r in rows]
    out = []
    for k in range(STEPS + 1):
        t = k * H
        u = interpolate(times, values, t)
        w = math.sin(math.pi * (t - 0.1) / 0.6) ** 2 if 0.1 <= t <= 0.7 else 0.0
        for joint, amplitude, frequency in shakes:
            u[header.index(joint) - 1] += w * amplitude * math.sin(2 * math.pi * frequency * (t - 0.1))
        out.append([t] + u)
    return out


def flicked(header, rows, joint, amplitude):
    """The start of the plan's pose held, plus a quick flick (a smooth bump, 0.1 → 0.25 s) of one joint, then
    still: the hanging sheet swings and flaps freely for the rest of the horizon, two modes decaying at the
    rates the two dampings set differently (ζ for both alike, η much more for the faster bending)."""
    initial = rows[0][1:]
    out = []
    for k in range(STEPS + 1):
        t = k * H
        u = list(initial)
        if 0.1 <= t <= 0.25:
            u[header.index(joint) - 1] += amplitude * math.sin(math.pi * (t - 0.1) / 0.15) ** 2
        out.append([t] + u)
    return out


def write_controls(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows([f"{v:.17g}" for v in r] for r in rows)


def scene_for(base, name, controls, truth):
    s = json.loads(json.dumps(base))
    s["name"] = name
    s["robot"]["urdf"] = str(ROOT / "robots" / "yumi" / "yumi.urdf")
    s["integrator"] = {"scheme": "bdf2", "time_step": H, "steps": STEPS}
    s["controls"] = {"csv": str(controls)}
    if truth:
        s["object"]["density"] = TRUTH["density"]
        s["object"]["material"] = {"shear_modulus": TRUTH["shear_modulus"], "bulk_modulus": TRUTH["bulk_modulus"],
                                   "viscosity": TRUTH["viscosity"]}
        s["integrator"]["damping"] = TRUTH["damping"]
    return s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fling", default=str(ROOT / "build" / "fling"))
    ap.add_argument("--out", default=str(ROOT / "out" / "identify_cloth"))
    ap.add_argument("--fits", default="a,joint,abd",
                    help="which fits: a, b, d alone, joint (A and B), ad, abd (A, B and D); C is held out")
    ap.add_argument("--seed", type=int, default=1, help="the noise seed of motion A (B and C: the next two)")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    base = json.loads(strip_comments((ROOT / "scenes" / "cloth_toss_1arm.json").read_text()))
    markers = ROOT / "scenes" / "cloth_toss_1arm_markers.csv"

    run([a.fling, "solve", ROOT / "scenes" / "cloth_toss_1arm.json", "--quiet", "--refine", "1", "--out", out / "plan"])
    header, plan = read_controls(out / "plan" / "controls.csv")
    motions = {"a": shaken(header, plan, []),
               "b": shaken(header, plan, [("yumi_joint_6_l", 0.12, 4.0), ("yumi_joint_5_l", 0.08, 4.0)]),
               "c": shaken(header, plan, [("yumi_joint_6_l", -0.10, 2.5), ("yumi_joint_4_l", 0.06, 3.0)]),
               "d": flicked(header, plan, "yumi_joint_6_l", 0.3)}
    data = {}
    for seed, (m, rows) in enumerate(motions.items(), start=a.seed):
        controls = out / f"controls_{m}.csv"
        write_controls(controls, header, rows)
        truth = out / f"truth_{m}.json"
        truth.write_text(json.dumps(scene_for(base, f"cloth_truth_{m}", controls, True), indent=1))
        model = out / f"model_{m}.json"
        model.write_text(json.dumps(scene_for(base, f"cloth_model_{m}", controls, False), indent=1))
        run([a.fling, "simulate", truth, "--quiet", "--every", "40", "--out", out / f"truth_{m}", "--markers", markers,
             "--capture-rate", 100, "--noise", 0.001, "--seed", seed])
        data[m] = f"{out / f'truth_{m}' / 'motion.csv'}@{model}"

    params = ",".join(TRUTH)
    init = ",".join(f"{k}={v}" for k, v in START.items())
    fits = {"joint": ["a", "b"], "a": ["a"], "b": ["b"], "d": ["d"], "abd": ["a", "b", "d"], "ad": ["a", "d"]}
    rows = []
    for fit in a.fits.split(","):
        folder = out / f"fit_{fit}"
        cmd = [a.fling, "identify", out / "model_a.json", "--markers", markers, "--params", params, "--init", init,
               "--bounds", "viscosity=0.03:3", "--bounds", "damping=0.05:5", "--validate", data["c"], "--out", folder,
               "--quiet"]
        for m in fits[fit]:
            cmd += ["--data", data[m]]
        run(cmd)
        rows.append((fit, json.loads((folder / "identification.json").read_text())))
    print(table(rows))


def table(rows):
    """Markdown: per fit the iterations, each parameter's error against the truth (and its standard error),
    the ζ–η correlation and the held-out motion's RMS."""
    names = list(TRUTH)
    lines = ["| fit | iterations (evaluations) | " + " | ".join(names) + " | corr(ζ, η) | validation RMS per coordinate (3-D) |",
             "|---" * (len(names) + 4) + "|"]
    for fit, r in rows:
        cells = []
        for k in names:
            p = r["parameters"][k]
            cells.append(f"{100 * (p['value'] / TRUTH[k] - 1):+.2f} % (SE {100 * p['standard_error'] / p['value']:.2f} %)")
        corr = r["correlation"][names.index("damping")][names.index("viscosity")]
        v = r["validation"][0]
        lines.append(f"| {fit} | {r['iterations']} ({r['evaluations']}) | " + " | ".join(cells) +
                     f" | {corr:+.2f} | {1000 * v['rms']:.3f} mm ({1000 * v['rms_distance']:.3f} mm) |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
