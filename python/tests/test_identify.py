# SPDX-License-Identifier: MIT
"""fling.identify: noise-free data of a short rod swing are fitted back from a start off the truth."""
import json
import subprocess

import fling


def test_identify_recovers_the_shear_modulus(scenes, cli, tmp_path):
    ident = scenes / "identification"
    scene = json.loads((ident / "rod_swing_truth.json").read_text())
    scene["integrator"].update({"time_step": 0.01, "steps": 30})
    truth = tmp_path / "truth.json"
    truth.write_text(json.dumps(scene))
    subprocess.run([cli, "simulate", str(truth), "--quiet", "--out", str(tmp_path / "sim"), "--markers",
                    str(ident / "rod_markers.csv"), "--capture-rate", "50"], check=True)
    result = fling.identify(truth, [tmp_path / "sim" / "motion.csv"], ident / "rod_markers.csv", ["mu"],
                            init={"mu": 30000.0}, out=tmp_path / "fit")
    assert result["status"] == "converged"
    assert abs(result["parameters"]["shear_modulus"]["value"] / 21149 - 1) < 1e-6
    assert json.loads((tmp_path / "fit" / "identified.json").read_text())["parameters"]["shear_modulus"] > 0
