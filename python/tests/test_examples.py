# SPDX-License-Identifier: MIT
"""The examples in examples/ run as written."""
import subprocess
import sys

from conftest import SOURCE


def run_example(name, *args, cwd):
    return subprocess.run([sys.executable, str(SOURCE / "examples" / name), *args], cwd=cwd, check=True,
                          capture_output=True, text=True).stdout


def test_whip_tip_speed(tmp_path):
    out = run_example("whip_tip_speed.py", "--out", str(tmp_path / "whip"), cwd=tmp_path)
    assert "tip speed at t = 1 s" in out
    assert (tmp_path / "whip" / "tip_speed.png").stat().st_size > 1000
    assert (tmp_path / "whip" / "result" / "summary.json").exists()


def test_target_sweep(tmp_path):
    out = run_example("target_sweep.py", "--offsets", "0.18,0.20", "--max-iterations", "30", cwd=tmp_path)
    assert len([line for line in out.splitlines() if line.strip().startswith("0.")]) == 2
