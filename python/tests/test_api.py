# SPDX-License-Identifier: MIT
"""The Python API against the command line on the same scenes (bit for bit), its shapes, callbacks, errors and
interruption."""
import csv
import json
import os
import signal
import subprocess

import numpy as np
import pytest

import fling


def run_cli(cli, *args):
    return subprocess.run([cli, *map(str, args)], check=True, capture_output=True, text=True)


def read_csv_values(path, skip_columns=1):
    with open(path) as f:
        rows = list(csv.reader(f))
    return np.array([[float(v) for v in row[skip_columns:]] for row in rows[1:]])


def test_scene_properties(scenes):
    scene = fling.load_scene(scenes / "whip_1.json")
    assert scene.name == "whip_1"
    assert scene.num_nodes == 68 and scene.num_steps == 40
    assert scene.rest_positions.shape == (68, 3) and scene.rest_positions.dtype == np.float64
    assert scene.initial_positions.shape == (68, 3)
    assert scene.tets.shape[1] == 4 and scene.surface.shape[1] == 3
    assert scene.has_robot and len(scene.joint_names) == 7
    assert scene.initial_controls.shape == (7,)


def test_simulate_matches_cli_bit_for_bit(scenes, cli, tmp_path):
    run_cli(cli, "simulate", scenes / "rod_swing.json", "--quiet", "--out", tmp_path / "cli")
    sim = fling.simulate(fling.load_scene(scenes / "rod_swing.json"))
    assert sim.ok and sim.status == "ok"
    assert sim.states.dtype == np.float64
    steps, nodes, three = sim.states.shape
    assert three == 3
    cli_states = read_csv_values(tmp_path / "cli" / "states.csv")  # time, then x y z per node
    assert cli_states.shape == (steps, 3 * nodes)
    assert np.array_equal(cli_states, sim.states.reshape(steps, -1))
    summary = sim.write(tmp_path / "py")
    assert summary["status"] == "ok" and (tmp_path / "py" / "index.html").exists()
    assert json.loads((tmp_path / "py" / "summary.json").read_text())["steps_done"] == steps - 1


def test_evaluate_matches_cli(scenes, cli):
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    out = run_cli(cli, "evaluate", scenes / "pendulum_hit_1.json", "--gradient").stdout.splitlines()
    e = fling.evaluate(scene, gradient=True)
    assert e.ok
    assert float(out[0].split(",")[1]) == e.objective
    terms = {line.split(",")[1]: float(line.split(",")[2]) for line in out if line.startswith("term,")}
    assert terms == e.terms
    rows = [line.split(",") for line in out[out.index("step,time,joint,dO_du") + 1:]]
    gradient = np.array([float(r[3]) for r in rows]).reshape(scene.num_steps, -1)
    assert e.gradient.shape == (scene.num_steps, len(scene.joint_names))
    assert np.array_equal(gradient, e.gradient)


def test_solve_matches_cli_and_sees_every_iteration(scenes, cli, tmp_path):
    run_cli(cli, "solve", scenes / "pendulum_hit_1.json", "--quiet", "--out", tmp_path / "cli")
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    seen = []
    plan = fling.solve(scene, "newton", callback=lambda log: seen.append(log.iteration))
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert plan.status == cli_summary["status"] and plan.converged
    assert plan.objective == cli_summary["objective"]
    assert plan.iterations == cli_summary["iterations"]
    assert np.array_equal(read_csv_values(tmp_path / "cli" / "controls.csv")[1:], plan.controls)
    assert seen == [log.iteration for log in plan.log] == list(range(plan.iterations + 1))
    assert plan.states.shape == (scene.num_steps + 1, 1, 3)
    summary = plan.summary()
    for key in ("status", "objective", "terms", "task", "joint_limits", "replay", "refined", "iterations"):
        assert summary[key] == cli_summary[key], key
    written = plan.write(tmp_path / "py")
    assert written["files"]["controls"].endswith("controls.csv")
    for name in ("summary.json", "controls.csv", "joint_trajectory.json", "convergence.csv", "index.html"):
        assert (tmp_path / "py" / name).exists(), name
    refined = fling.refined_check(scene, plan, 2)
    assert refined == cli_summary["refined"]


def test_ddp_returns_feedback_gains(scenes):
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    plan = fling.solve(scene, "ddp", max_iterations=2, refine=1)
    assert len(plan.feedback_gains) == scene.num_steps
    assert plan.feedback_gains[0].shape[0] == len(scene.joint_names)
    assert "refined" not in plan.summary()


def test_ddp_on_spline_knots_reaches_newtons_objective(scenes):
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    newton = fling.solve(scene, "newton", knot_spacing=0.025, refine=1)
    ddp = fling.solve(scene, "ddp", knot_spacing=0.025, refine=1)
    assert ddp.knots is not None and ddp.knots.shape == newton.knots.shape
    assert abs(ddp.objective - newton.objective) <= 1e-6 * newton.objective
    assert ddp.feedback_gains == []  # a law on the knots is not a per-step law


def test_scene_from_dict_equals_file(scenes):
    text = json.loads((scenes / "pendulum_hit_1.json").read_text())
    from_dict = fling.load_scene(text, folder=scenes)
    from_file = fling.load_scene(scenes / "pendulum_hit_1.json")
    assert fling.evaluate(from_dict).objective == fling.evaluate(from_file).objective
    assert fling.load_scene(text, folder=scenes, steps=10).num_steps == 10


def test_material_file_replans_like_the_cli(scenes, cli, tmp_path):
    material = tmp_path / "identified.json"
    material.write_text(json.dumps({"parameters": {"cable": 5000, "damping": 0.3}}))
    scene = fling.load_scene(scenes / "pendulum_hit_1.json", material=material)
    from_dict = fling.load_scene(json.loads((scenes / "pendulum_hit_1.json").read_text()), folder=scenes, material=material)
    plain = fling.load_scene(scenes / "pendulum_hit_1.json")
    assert fling.evaluate(scene).objective == fling.evaluate(from_dict).objective != fling.evaluate(plain).objective
    plan = fling.solve(scene, refine=1)
    run_cli(cli, "solve", scenes / "pendulum_hit_1.json", "--material", material, "--refine", "1", "--quiet", "--out", tmp_path / "cli")
    assert json.loads((tmp_path / "cli" / "summary.json").read_text())["objective"] == plan.objective
    with pytest.raises(fling.InputError, match="identified.json"):
        material.write_text(json.dumps({"parameters": {"stifness": 2}}))
        fling.load_scene(scenes / "pendulum_hit_1.json", material=material)


def test_bad_scene_raises_input_error_with_location(scenes):
    text = json.loads((scenes / "pendulum_hit_1.json").read_text())
    text["integrator"]["time_step"] = -1
    with pytest.raises(fling.InputError) as error:
        fling.load_scene(text, folder=scenes)
    assert error.value.file == "pendulum_hit_1"
    assert "time_step" in error.value.field and error.value.value == "-1"
    with pytest.raises(fling.InputError) as error:
        fling.load_scene(scenes / "no_such_scene.json")
    assert error.value.file.endswith("no_such_scene.json")
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    with pytest.raises(fling.InputError) as error:
        fling.solve(scene, "gradient_descent")
    assert error.value.field == "solver" and error.value.value == "gradient_descent"
    with pytest.raises(fling.InputError):
        fling.evaluate(scene, np.zeros((3, 7)))


def test_ctrl_c_stops_after_the_current_iteration(scenes):
    scene = fling.load_scene(scenes / "pendulum_hit_4.json")

    def interrupt(log):
        if log.iteration == 2:
            os.kill(os.getpid(), signal.SIGINT)

    plan = fling.solve(scene, "newton", callback=interrupt, refine=1)
    assert plan.status == "interrupted"
    assert plan.iterations == 2
    assert plan.objective == plan.log[-1].objective < plan.log[0].objective
    # The stop request does not outlive the solve.
    again = fling.solve(scene, "newton", max_iterations=1, refine=1)
    assert again.status == "max_iterations"


def test_callback_exception_propagates(scenes):
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")

    def fail(log):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        fling.solve(scene, callback=fail)


def test_execute_and_correct_on_a_plant(scenes, tmp_path):
    """Issue 20: a plan on a mismatched plant, then corrected from what is measured."""
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    plan = fling.solve(scene, "newton", refine=1)
    plant = tmp_path / "plant.json"
    plant.write_text('{"overrides": {"damping": 0.5}, "tracking": {"delay": 0.015}, "noise": {"position": 1e-4}}')
    e = fling.execute(scene, plan, plant, out=tmp_path / "execute")
    assert e["status"] == "ok" and (tmp_path / "execute" / "index.html").exists()
    assert e["measured"][0]["miss"] > 5e-3 > e["model"]["observed"][0]["miss"]
    c = fling.correct(scene, plan.controls, plant, trials=2)
    misses = [t["true"][0]["miss"] for t in c["trials"]]
    assert misses[-1] < misses[0]
    with pytest.raises(fling.InputError):
        bad = tmp_path / "bad.json"
        bad.write_text('{"tracking": {"lag": -1}}')
        fling.execute(scene, plan, bad)


def test_control_closes_the_loop_after_a_push(scenes, tmp_path):
    """Issue 21: MPC and DDP's feedback law against a push the plan did not expect."""
    scene = fling.load_scene(scenes / "pendulum_hit_1.json")
    plan = fling.solve(scene, "newton", refine=1)
    plant = tmp_path / "pushed.json"
    plant.write_text('{"refine": 2, "disturbances": [{"nodes": [0], "time": 0.3333333333333333, '
                     '"impulse": [0, -0.009, 0]}]}')
    open_loop = fling.control(scene, plan, plant, controller="open_loop")
    mpc = fling.control(scene, plan, plant, tick=2 * scene.time_step, latency=0.02, out=tmp_path / "mpc")
    feedback = fling.control(scene, plan.controls, plant, controller="feedback")
    miss = {name: s["task"][0]["distance"] for name, s in
            [("open", open_loop), ("mpc", mpc), ("feedback", feedback)]}
    assert miss["mpc"] < 0.3 * miss["open"] and miss["feedback"] < 0.5 * miss["open"]
    assert all(t["applied_at"] == pytest.approx(t["time"] + 0.02) for t in mpc["ticks"])
    assert (tmp_path / "mpc" / "predictions.csv").exists()
    with pytest.raises(fling.InputError, match="latency"):
        fling.control(scene, plan, plant, latency="soon")


def test_identify_from_a_plants_throw(scenes, tmp_path):
    """Issues 20 + 22: a throw on a stiffer plant, captured; its stiffness identified with the executed joints."""
    scene = fling.load_scene(scenes / "whip_1.json")
    plan = fling.solve(scene, "newton", max_iterations=4, refine=1)
    plant = tmp_path / "stiff.json"
    plant.write_text('{"overrides": {"stiffness": {"scale": 1.3}}, "tracking": {"delay": 0.015}, '
                     '"noise": {"position": 1e-4}, "refine": 1}')
    e = fling.execute(scene, plan, plant, markers=scenes / "whip_1_markers.csv", out=tmp_path / "throw")
    assert "motion" in e["files"]
    r = fling.identify(scenes / "whip_1.json", [tmp_path / "throw" / "motion.csv"], scenes / "whip_1_markers.csv",
                       ["shear_modulus", "bulk_modulus"], controls=tmp_path / "throw" / "controls.csv")
    assert r["parameters"]["shear_modulus"]["value"] == pytest.approx(1.3 * 21149, rel=0.02)



def test_real_robot_loop_matches_the_cli(scenes, cli, tmp_path):
    """ingest and correct_trial on a recorded throw give the command line's files, bit for bit."""
    plant = tmp_path / "lab.json"
    plant.write_text(json.dumps({
        "name": "lab", "overrides": {"density": {"scale": 1.15}}, "tracking": {"delay": 0.02},
        "noise": {"position": 1e-4, "seed": 2},
        "recording": {"mocap": {"rate": 150, "rotation": [0.4, -1.1, 0.7], "translation": [1.1, 0.3, -0.6],
                                "clock_offset": 0.21, "noise": 1e-4, "dropout": 0.05},
                      "encoders": {"rate": 500, "noise": 1e-5}}}))
    markers = tmp_path / "markers.csv"
    markers.write_text("name,node\nmass,0\n")
    robot_markers = scenes.parent / "robots" / "yumi" / "gripper_markers.csv"
    scene_file = scenes / "pendulum_hit_1.json"
    scene = fling.load_scene(scene_file)
    run_cli(cli, "solve", scene_file, "--quiet", "--out", tmp_path / "plan")
    state = fling.correct_trial(scene, tmp_path / "py_state", plan=tmp_path / "plan" / "controls.csv", trials=1)
    assert state["next"]["trial"] == 0 and not state["trials"]
    run_cli(cli, "correct", scene_file, "--plan", tmp_path / "plan", "--state", tmp_path / "cli_state", "--trials", 1)
    run_cli(cli, "execute", scene_file, "--plan", tmp_path / "py_state" / "trial_0", "--plant", plant, "--markers", markers,
            "--robot-markers", robot_markers, "--record", tmp_path / "lab_0", "--out", tmp_path / "plant_0")
    report = fling.ingest(scene, tmp_path / "lab_0", markers, robot_markers)
    assert abs(report["clock"]["offset"] - 0.21) < 1e-3 and abs(report["tracking"]["delay"] - 0.02) < 1e-3
    measured_py = (tmp_path / "lab_0" / "measured.json").read_text()
    run_cli(cli, "ingest", scene_file, tmp_path / "lab_0", "--markers", markers, "--robot-markers", robot_markers, "--quiet")
    assert (tmp_path / "lab_0" / "measured.json").read_text() == measured_py
    state = fling.correct_trial(scene, tmp_path / "py_state", measured=tmp_path / "lab_0")
    run_cli(cli, "correct", scene_file, "--state", tmp_path / "cli_state", "--measured", tmp_path / "lab_0")
    assert (tmp_path / "py_state" / "state.json").read_text() == (tmp_path / "cli_state" / "state.json").read_text()
    assert state["next"]["trial"] == 1
    with pytest.raises(fling.InputError, match="lambda"):
        fling.correct_trial(scene, tmp_path / "py_state", lambda_=1e-3)
