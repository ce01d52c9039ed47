#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The real-robot loop on a family of random plants, from recorded files only (docs/real-robot.md): per plant,
the nominal plan's throw is recorded in the plant's own mocap frame and clock, ingested (frame, clock offset,
tracking), the material identified from it, the scene re-planned on it and sent early by the measured delay, then
corrected throw by throw (record → ingest → correct). The plant is used only as the robot: it writes the recording
and, apart, the true miss of every throw for the table.

    /usr/bin/python3 scripts/real_robot_chain.py [--scene whip_1] [--plants 10] [--corrections 3] [--out DIR]
"""
import argparse
import json
import math
import random
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(map(str, cmd))}\n{r.stdout}{r.stderr}")
    return r.stdout


def random_plant(rng, k, scene):
    """±30 % stiffness, ±20 % density, 10–30 ms delay, 0–10 ms lag, more drag; a random lab frame and clock."""
    axis = [rng.gauss(0, 1) for _ in range(3)]
    norm = math.sqrt(sum(a * a for a in axis))
    angle = rng.uniform(0, math.pi)
    tracking = {"delay": round(rng.uniform(0.010, 0.030), 4)}
    lag = rng.uniform(0, 0.010)
    if lag > 0.001:
        tracking["lag"] = round(lag, 4)
    stiffness = rng.uniform(0.7, 1.3)
    return {"name": f"lab_{k}",
            "overrides": {"shear_modulus": {"scale": stiffness}, "bulk_modulus": {"scale": stiffness},
                          "density": {"scale": rng.uniform(0.8, 1.2)}, "damping": round(rng.uniform(0.2, 0.6), 3)},
            "tracking": tracking, "noise": {"position": 1e-4, "seed": 100 + k}, "refine": 4,
            "recording": {"mocap": {"rate": rng.choice([100, 120, 180, 240]),
                                    "rotation": [angle * a / norm for a in axis],
                                    "translation": [rng.uniform(-2, 2) for _ in range(3)],
                                    "clock_offset": round(rng.uniform(-0.5, 0.5), 4), "noise": 2e-4, "dropout": 0.05},
                          "encoders": {"rate": rng.choice([250, 1000]), "noise": 1e-5, "dropout": 0.01}}}


def rotation_matrix(v):
    """exp([v]x) by Rodrigues' formula."""
    angle = math.sqrt(sum(a * a for a in v))
    if angle == 0:
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    x, y, z = (a / angle for a in v)
    c, s, C = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
            [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
            [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]


def frame_errors(ingest, mocap):
    """The registration's rotation error (the angle of R̂ᵀR, rad) and translation error (m) against the truth."""
    R = rotation_matrix(mocap["rotation"])
    Rh = ingest["registration"]["rotation"]
    trace = sum(Rh[i][j] * R[i][j] for i in range(3) for j in range(3))  # tr(R̂ᵀR)
    angle = math.acos(max(-1.0, min(1.0, (trace - 1) / 2)))
    t, th = mocap["translation"], ingest["registration"]["translation"]
    return angle, math.sqrt(sum((a - b) ** 2 for a, b in zip(t, th)))


def true_miss(execution_dir):
    """The plant's own (noise-free) miss of the throw: the largest target distance or placement mean distance, m."""
    s = json.loads((execution_dir / "summary.json").read_text())
    return max(m.get("distance", m.get("mean_distance", 0)) for m in s["task"] if m["kind"] != "velocity")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fling", default=str(ROOT / "build" / "fling"))
    ap.add_argument("--scene", default="whip_1", help="a scene of scenes/ with <scene>_markers.csv beside it")
    ap.add_argument("--plants", type=int, default=10)
    ap.add_argument("--corrections", type=int, default=3)
    ap.add_argument("--seed", type=int, default=35)
    ap.add_argument("--tolerance", type=float, default=0.0,
                    help="stop correcting once every measured position miss is at most this, m (0: every correction)")
    ap.add_argument("--params", default="density,shear_modulus,bulk_modulus,damping")
    ap.add_argument("--out", default=None, help="default: out/real_robot_chain/<scene>")
    a = ap.parse_args()
    fling = a.fling
    scene = ROOT / "scenes" / f"{a.scene}.json"
    markers = ROOT / "scenes" / f"{a.scene}_markers.csv"
    robot_markers = ROOT / "robots" / "yumi" / "gripper_markers.csv"
    out = Path(a.out) if a.out else ROOT / "out" / "real_robot_chain" / a.scene
    out.mkdir(parents=True, exist_ok=True)
    h = json.loads("\n".join(l for l in scene.read_text().splitlines() if not l.lstrip().startswith("//")))["integrator"]["time_step"]
    run([fling, "solve", scene, "--quiet", "--refine", "1", "--out", out / "nominal"])
    rng = random.Random(a.seed)
    rows = []
    for k in range(a.plants):
        lab = out / f"lab_{k}"
        lab.mkdir(exist_ok=True)
        plant = random_plant(rng, k, scene)
        (lab / "plant.json").write_text(json.dumps(plant, indent=1))

        def throw(plan_dir, trial, name, lead=0.0):
            rec = lab / "trials" / name
            # The plant file scales the scene it is applied to: always the nominal one.
            run([fling, "execute", scene, "--plan", plan_dir, "--plant", lab / "plant.json",
                 "--trial", trial, "--lead", lead, "--markers", markers, "--robot-markers", robot_markers, "--record", rec,
                 "--out", lab / "plant_side" / name])
            run([fling, "ingest", replanned_scene, rec, "--markers", markers, "--robot-markers", robot_markers, "--quiet"])
            return rec, true_miss(lab / "plant_side" / name)

        replanned_scene = scene
        rec0, miss0 = throw(out / "nominal", 0, "nominal")
        ingest = json.loads((rec0 / "ingest.json").read_text())
        run([fling, "identify", scene, "--data", rec0 / "motion.csv", "--controls", rec0 / "executed.csv", "--markers", markers,
             "--params", a.params, "--init", "damping=0.1", "--time-step", h / 4, "--quiet", "--out", lab / "identified"])
        material = lab / "identified" / "identified.json"
        # Re-planned at the scene's h on the identified material, then at h/4 from that plan (a plan made at h misses
        # by tens of mm at h/4: the discretization, not the material); the corrector works at h/4 too.
        run([fling, "solve", scene, "--material", material, "--quiet", "--refine", "1", "--out", lab / "replanned_coarse"])
        lead = ingest["tracking"]["delay"] + ingest["tracking"]["lag"]
        state = lab / "state"
        # The corrector's model (and the observer's in ingest) is the identified material.
        replanned_scene = lab / f"{a.scene}_identified.json"
        spec = json.loads("\n".join(l for l in scene.read_text().splitlines() if not l.lstrip().startswith("//")))
        spec["robot"]["urdf"] = str((scene.parent / spec["robot"]["urdf"]).resolve())
        spec["material_override"] = str(material)
        spec["name"] = a.scene
        for key in ("controls",):
            spec.pop(key, None)
        spec["integrator"] = dict(spec["integrator"], time_step=h / 4, steps=4 * spec["integrator"]["steps"])
        replanned_scene.write_text(json.dumps(spec, indent=1))
        run([fling, "solve", replanned_scene, "--quiet", "--refine", "1", "--initial", lab / "replanned_coarse" / "controls.csv",
             "--out", lab / "replanned"])
        run([fling, "correct", replanned_scene, "--plan", lab / "replanned", "--state", state, "--trials", a.corrections,
             "--lead", f"{lead:.6f}", "--tolerance", a.tolerance])
        misses = []
        for t in range(a.corrections + 1):
            st = json.loads((state / "state.json").read_text())
            if st["finished"]:
                break
            rec, miss = throw(state / f"trial_{t}", t + 1, f"throw_{t + 1}", lead)
            misses.append((miss, None))
            run([fling, "correct", replanned_scene, "--state", state, "--measured", rec])
            accepted = json.loads((state / "state.json").read_text())["trials"][t]["accepted"]
            misses[-1] = (miss, accepted)
        truth = plant["tracking"]
        ident = json.loads(material.read_text())["parameters"]
        rotation_error, translation_error = frame_errors(ingest, plant["recording"]["mocap"])
        kept = json.loads((state / "state.json").read_text())["best_trial"]
        rows.append({"plant": k, "nominal": miss0, "throws": misses, "kept": misses[kept][0],
                     "frame_error": (rotation_error, translation_error),
                     "offset": (ingest["clock"]["offset"], plant["recording"]["mocap"]["clock_offset"]),
                     "delay": (ingest["tracking"]["delay"], truth["delay"]), "lag": (ingest["tracking"]["lag"], truth.get("lag", 0)),
                     "identified": ident, "plant_overrides": plant["overrides"]})
        print(f"plant {k}: nominal {1e3 * miss0:.2f} mm → re-planned {1e3 * misses[0][0]:.2f} mm → kept {1e3 * misses[kept][0]:.3f} mm; "
              f"frame {1e3 * rotation_error:.2f} mrad / {1e3 * translation_error:.2f} mm; "
              f"offset {ingest['clock']['offset']:+.4f} (true {plant['recording']['mocap']['clock_offset']:+.4f}) s, "
              f"delay {1e3 * ingest['tracking']['delay']:.2f} (true {1e3 * truth['delay']:.2f}) ms, "
              f"lag {1e3 * ingest['tracking']['lag']:.2f} (true {1e3 * truth.get('lag', 0):.2f}) ms", flush=True)
    (out / "results.json").write_text(json.dumps(rows, indent=1))
    print(f"wrote {out / 'results.json'}")


if __name__ == "__main__":
    main()
