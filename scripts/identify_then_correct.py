#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 20's whip_1 on the mismatched plant by identification first (docs/robustness.md): trial 0 runs the
nominal plan on the plant and captures its markers; the material is identified from that capture with the
joints as executed; whip_1 is re-planned at the plant's step on the identified material; then corrected trial by
trial on the same plant.

    /usr/bin/python3 scripts/identify_then_correct.py [--fling build/fling] [--out out/identify_then_correct]
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd, quiet=True):
    print("$", " ".join(str(c) for c in cmd), file=sys.stderr)
    return subprocess.run([str(c) for c in cmd], check=True, capture_output=quiet, text=True).stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fling", default=str(ROOT / "build" / "fling"))
    ap.add_argument("--out", default=str(ROOT / "out" / "identify_then_correct"))
    ap.add_argument("--trials", type=int, default=5)
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = json.loads((ROOT / "scenes" / "whip_1.json").read_text())
    scene["robot"]["urdf"] = str(ROOT / "robots" / "yumi" / "yumi.urdf")
    # The plant as absolute values (overrides scale the scene they are applied to: the plant must not change
    # when the model does): the foam 30 % stiffer, 15 % lighter, 0.5/s of drag, joints 15 ms late, 0.1 mm noise,
    # at whip_1's h/4.
    m = scene["object"]["material"]
    plant = {"name": "mismatch_absolute",
             "overrides": {"shear_modulus": 1.3 * m["shear_modulus"], "bulk_modulus": 1.3 * m["bulk_modulus"],
                           "density": 0.85 * scene["object"]["density"], "damping": 0.5},
             "tracking": {"delay": 0.015}, "noise": {"position": 1e-4, "seed": 1}, "refine": 4}
    (out / "plant.json").write_text(json.dumps(plant, indent=1))
    (out / "whip_1.json").write_text(json.dumps(scene, indent=1))
    markers = ROOT / "scenes" / "whip_1_markers.csv"
    run([a.fling, "solve", out / "whip_1.json", "--quiet", "--refine", "1", "--out", out / "nominal"])
    run([a.fling, "execute", out / "whip_1.json", "--plan", out / "nominal", "--plant", out / "plant.json",
         "--markers", markers, "--capture-rate", 200, "--out", out / "trial_0"])
    h = scene["integrator"]["time_step"] / 4
    run([a.fling, "identify", out / "whip_1.json", "--data", out / "trial_0" / "motion.csv", "--controls",
         out / "trial_0" / "controls.csv", "--markers", markers, "--params", "shear_modulus,bulk_modulus,damping",
         "--init", "damping=0.1", "--time-step", h, "--quiet", "--out", out / "identified"])
    fine = dict(scene)
    fine["name"] = "whip_1_identified"
    fine["integrator"] = dict(scene["integrator"], time_step=h, steps=4 * scene["integrator"]["steps"])
    fine["material_override"] = str(out / "identified" / "identified.json")
    (out / "whip_1_identified.json").write_text(json.dumps(fine, indent=1))
    # The same plant, relative to the identified model's file: absolute values, at its step.
    (out / "plant_fine.json").write_text(json.dumps(dict(plant, refine=1), indent=1))
    run([a.fling, "solve", out / "whip_1_identified.json", "--quiet", "--refine", "1", "--out", out / "replanned"])
    log = subprocess.run([a.fling, "correct", out / "whip_1_identified.json", "--plan", out / "replanned", "--plant",
                          out / "plant_fine.json", "--trials", str(a.trials), "--out", out / "corrected"],
                         check=True, capture_output=True, text=True)
    identified = json.loads((out / "identified" / "identified.json").read_text())["parameters"]
    t0 = json.loads((out / "trial_0" / "summary.json").read_text())
    c = json.loads((out / "corrected" / "summary.json").read_text())
    print("identified:", {k: round(v, 4) for k, v in identified.items()},
          "truth:", {"shear_modulus": 1.3 * m["shear_modulus"] / 0.85, "bulk_modulus": 1.3 * m["bulk_modulus"] / 0.85,
                     "damping": 0.5}, "(moduli per the model's density)")
    print("| throw | plan | hit miss, mm |")
    print("|---|---|---|")
    print(f"| 0 | nominal (h = 25 ms) | {1e3 * t0['task'][0]['distance']:.2f} |")
    for t in c["trials"]:
        what = "re-planned on the identified material (h/4)" if t["trial"] == 0 else f"correction {t['trial']}"
        flag = "" if t["accepted"] else " (rejected)"
        print(f"| {t['trial'] + 1} | {what}{flag} | {1e3 * t['true'][0]['miss']:.2f} |")


if __name__ == "__main__":
    main()
