# SPDX-License-Identifier: MIT
"""fling: plans dynamic robot manipulation of deformable objects with implicit FEM and trajectory optimization.

The same library the ``fling`` command line runs on::

    import fling
    scene = fling.load_scene("scenes/whip_1.json")
    plan = fling.solve(scene, solver="newton", callback=lambda it: print(it.iteration, it.objective))
    plan.controls          # the joint trajectory, steps × joints (numpy)
    plan.states            # the rod, (steps + 1) × nodes × 3
    plan.summary()["task"] # what summary.json holds
    plan.write("out/whip") # the usual result folder (index.html, controls.csv, ParaView series, ...)

Errors in scenes and arguments raise :class:`InputError`, carrying ``file``, ``field`` and ``value``.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

# libgomp reads its wait policy when it loads: idle OpenMP workers would otherwise spin and steal the core the
# sparse factorization needs (docs/benchmarks.md). A user's own setting wins.
os.environ.setdefault("OMP_WAIT_POLICY", "passive")

import numpy as np  # noqa: E402

from ._fling import InputError, IterationLog, Scene, has_ipopt  # noqa: E402
from . import _fling  # noqa: E402

__all__ = ["InputError", "IterationLog", "Scene", "Plan", "Simulation", "Evaluation", "load_scene", "simulate", "correct_trial", "ingest",
           "evaluate", "solve", "identify", "execute", "correct", "control", "refined_check", "has_ipopt"]


def load_scene(source: str | os.PathLike | Mapping[str, Any], *, folder: str | os.PathLike | None = None,
               steps: int | None = None, material: str | os.PathLike | None = None) -> Scene:
    """A scene from a JSON file (docs/scenes.md) or from a dict of the same content.

    For a dict, relative paths inside it (meshes, the robot's URDF, a controls CSV) resolve against ``folder``
    (default: the current directory). ``steps`` overrides the scene's number of steps. ``material``: a parameter
    file over the scene's material (``fling identify``'s identified.json), as ``fling solve --material``.
    """
    if isinstance(source, Mapping):
        text = json.dumps(source)
        name = str(source.get("name", "<dict>"))
        return _fling._scene_from_json(text, name, os.fspath(folder) if folder is not None else ".", steps,
                                       os.fspath(material) if material is not None else "")
    return _fling._load_scene(os.fspath(source), steps, os.fspath(material) if material is not None else "")


def _controls(scene: Scene, controls: np.ndarray | str | os.PathLike | None) -> np.ndarray:
    """A joint trajectory as steps × joints: given, read from a CSV, or the scene's own (else held)."""
    if controls is None:
        return _fling._scene_controls(scene, "")
    if isinstance(controls, (str, os.PathLike)):
        return _fling._scene_controls(scene, os.fspath(controls))
    return np.ascontiguousarray(controls, dtype=np.float64)


class Simulation:
    """A forward simulation of a scene: ``states`` ((steps + 1) × nodes × 3), ``controls``, ``status``."""

    def __init__(self, scene: Scene, native: Any):
        self.scene = scene
        self._native = native
        self.states: np.ndarray = native._states(scene.num_nodes)
        self.controls: np.ndarray = native.controls
        self.status: str = native.status
        self.ok: bool = native.ok
        self.failure: str = native.failure
        self.seconds: float = native.seconds

    def summary(self) -> dict:
        """What summary.json holds for this simulation (without its "files")."""
        return json.loads(_fling._simulation_summary(self.scene, self._native))

    def write(self, folder: str | os.PathLike, every: int = 1) -> dict:
        """The usual result folder (index.html, states.csv, ParaView series of every ``every``-th frame, ...);
        returns its summary.json."""
        return json.loads(_fling._write_simulation_folder(os.fspath(folder), self.scene, self._native, every))

    def __repr__(self) -> str:
        return f"<fling.Simulation {self.status}: {len(self.states) - 1} steps>"


class Plan:
    """A solved scene: the optimized joint trajectory, its rollout and every check of summary.json."""

    def __init__(self, native: Any):
        self._native = native
        self.scene: Scene = native.scene  # the scene it was solved on (with its spline, at the final h)
        self.solver: str = native.solver
        self.status: str = native.status
        self.converged: bool = native.converged
        self.objective: float = native.objective
        self.iterations: int = native.iterations
        self.controls: np.ndarray = native.controls
        self.knots: np.ndarray | None = native.knots  # spline controls: the free knots, else None
        self.states: np.ndarray = native._states(self.scene.num_nodes)
        self.log: list[IterationLog] = native.log
        self.feedback_gains: list[np.ndarray] = native.feedback_gains
        self.task: list[dict] = native.task
        self.cpu_seconds: float = native.cpu_seconds

    def summary(self) -> dict:
        """What summary.json holds for this solve (without its "files")."""
        return json.loads(_fling._solve_summary(self._native))

    def write(self, folder: str | os.PathLike, every: int = 1) -> dict:
        """The usual result folder (controls.csv, joint_trajectory.json, convergence.csv, index.html, ParaView
        series of every ``every``-th frame, feedback gains, summary.json last); returns its summary.json."""
        return json.loads(_fling._write_solve_folder(os.fspath(folder), self._native, every))

    def __repr__(self) -> str:
        return f"<fling.Plan {self.solver} {self.status} after {self.iterations} iterations: O = {self.objective:.6e}>"


class Evaluation:
    """The objective of a joint trajectory, each term, and (if asked) dO/dU, steps × joints."""

    def __init__(self, result: dict):
        self.ok: bool = result["ok"]
        self.failure: str = result["failure"]
        self.objective: float = result["objective"]
        self.terms: dict[str, float] = result["terms"]
        self.gradient: np.ndarray | None = result["gradient"]
        self.states: np.ndarray = result["states"]

    def __repr__(self) -> str:
        return f"<fling.Evaluation O = {self.objective:.6e}>" if self.ok else f"<fling.Evaluation failed: {self.failure}>"


def simulate(scene: Scene, controls: np.ndarray | str | os.PathLike | None = None, *,
             explicit: bool = False) -> Simulation:
    """Simulates the scene forward: robot scenes with ``controls`` (steps × joints, or a CSV; default the scene's
    joint trajectory, or hold), others with their prescribed handles. ``explicit``: explicit Euler instead (Eq. 2)."""
    given = None if controls is None or isinstance(controls, (str, os.PathLike)) else _controls(scene, controls)
    csv = os.fspath(controls) if isinstance(controls, (str, os.PathLike)) else ""
    return Simulation(scene, _fling._simulate(scene, given, csv, explicit))


def evaluate(scene: Scene, controls: np.ndarray | str | os.PathLike | None = None, *,
             gradient: bool = False) -> Evaluation:
    """The scene's objective for a joint trajectory (default: the scene's, or hold), each term, and with
    ``gradient`` dO/dU by the adjoint method."""
    return Evaluation(_fling._evaluate(scene, _controls(scene, controls), gradient))


def solve(scene: Scene, solver: str = "newton", *, hessian: str | None = None, max_iterations: int | None = None,
          initial: np.ndarray | str | os.PathLike | None = None, refine: int = 2,
          ipopt_options: Sequence[str] | Mapping[str, Any] = (), ipopt_gradient_scaling: bool = False,
          ipopt_proximal: float | None = None, knot_spacing: float | None = None, accuracy: float | None = None,
          accuracy_levels: int | None = None, export_rate: float | None = None, callback: Callable[[IterationLog], None] | None = None) -> Plan:
    """Optimizes the robot's joint trajectory for the scene's objective, as ``fling solve``.

    ``solver``: newton, ilqr, ddp or ipopt. ``hessian``: Newton's gauss_newton, full, hybrid or adaptive (default),
    Ipopt's gauss_newton or full. ``initial``: the initial guess (steps × joints, or a CSV; default the scene's
    controls, or hold). ``refine``: also roll the plan out at h/refine (1: not). ``knot_spacing``: spline controls
    (a cubic B-spline with knots every that many seconds); ``accuracy``: halve h until the plan's task metrics at h
    and h/2 agree within it (m; velocities 10× in m/s), at most ``accuracy_levels`` levels (default the scene's, else
    6); ``export_rate``: a spline plan's joint trajectory sampled
    at that rate (Hz) in ``write()``. ``callback`` is called after every
    iteration with its :class:`IterationLog`. The GIL is released while solving; Ctrl-C (KeyboardInterrupt) ends
    the solve after the current iteration with the best iterate and status "interrupted"; an exception raised by
    the callback stops the solve and propagates.
    """
    if isinstance(ipopt_options, Mapping):
        ipopt_options = [f"{k}={v}" for k, v in ipopt_options.items()]
    given = None if initial is None or isinstance(initial, (str, os.PathLike)) else _controls(scene, initial)
    csv = os.fspath(initial) if isinstance(initial, (str, os.PathLike)) else ""
    native = _fling._solve(scene, solver, hessian, max_iterations, given, csv, refine, list(ipopt_options),
                           ipopt_gradient_scaling, ipopt_proximal, knot_spacing, accuracy, accuracy_levels,
                           export_rate, callback)
    return Plan(native)


def _motion(item: str | os.PathLike | tuple) -> tuple[str, str]:
    if isinstance(item, tuple):
        return os.fspath(item[0]), os.fspath(item[1])
    return os.fspath(item), ""


def identify(scene: str | os.PathLike, data: Sequence[str | os.PathLike | tuple], markers: str | os.PathLike,
             params: Sequence[str], *, validate: Sequence[str | os.PathLike | tuple] = (),
             init: Mapping[str, float] | None = None, bounds: Mapping[str, tuple[float, float]] | None = None,
             time_step: float | None = None, max_iterations: int = 50, controls: str | os.PathLike | None = None,
             out: str | os.PathLike | None = None) -> dict:
    """Fits material parameters to motion-capture data, as ``fling identify`` (docs/identification.md).

    ``data``/``validate``: motion CSVs, each a path or ``(path, scene_path)`` for a motion of another scene;
    ``params``: density, shear_modulus, bulk_modulus, damping, viscosity, coupling, cable; ``init``: start values
    (default: the scene's); ``bounds``: ``{name: (lower, upper)}``; ``controls``: the robot's joint trajectory CSV
    that drove the motions (e.g. ``execute``'s controls.csv, the joints as executed; default: the scene's). Returns what identification.json holds
    (parameters with standard errors, correlations, per-marker RMS, validation, the iteration log); with ``out``
    the result folder is written too (identified.json for a scene's "material_override").
    """
    bound_list = [(name, float(lo), float(hi)) for name, (lo, hi) in (bounds or {}).items()]
    summary = _fling._identify(os.fspath(scene), list(params), os.fspath(markers), [_motion(d) for d in data],
                               [_motion(d) for d in validate], [(k, float(v)) for k, v in (init or {}).items()],
                               bound_list, float(time_step or 0.0), int(max_iterations),
                               os.fspath(controls) if controls else "", os.fspath(out) if out is not None else "")
    return json.loads(summary)


def _plan_source(scene: Scene, plan: Plan | np.ndarray | str | os.PathLike):
    if isinstance(plan, Plan):
        return _controls(scene, plan.controls), ""
    if isinstance(plan, (str, os.PathLike)):
        path = Path(plan)
        return None, os.fspath(path / "controls.csv" if path.is_dir() else path)
    return _controls(scene, plan), ""


def execute(scene: Scene, plan: Plan | np.ndarray | str | os.PathLike, plant: str | os.PathLike, *,
            markers: str | os.PathLike | None = None, capture_rate: float = 100.0, lead: float = 0.0,
            out: str | os.PathLike | None = None) -> dict:
    """Runs a plan (a Plan, steps × joints, a result folder or a joint trajectory CSV) on the plant file's
    "reality", as ``fling execute``; returns summary.json's content (and writes the folder when ``out`` is given;
    with ``markers``, a markers CSV, also the plant's motion capture, motion.csv, for ``identify``). ``lead``: the
    plan goes to the robot this many seconds early (a known tracking delay)."""
    controls, csv = _plan_source(scene, plan)
    return json.loads(_fling._execute(scene, controls, csv, os.fspath(plant), os.fspath(markers) if markers else "",
                                      float(capture_rate), float(lead), os.fspath(out) if out else ""))


def correct(scene: Scene, plan: Plan | np.ndarray | str | os.PathLike, plant: str | os.PathLike, *, trials: int = 3,
            tolerance: float = 0.0, lead: float = 0.0, out: str | os.PathLike | None = None) -> dict:
    """Trial-to-trial correction of a plan on the plant, as ``fling correct``; returns summary.json's content (every
    trial's misses), and writes the folder when ``out`` is given. ``lead`` as in ``execute``."""
    controls, csv = _plan_source(scene, plan)
    return json.loads(_fling._correct(scene, controls, csv, os.fspath(plant), trials, tolerance, float(lead),
                                      os.fspath(out) if out else ""))


def correct_trial(scene: Scene, state: str | os.PathLike, *, plan: Plan | np.ndarray | str | os.PathLike | None = None,
                  measured: str | os.PathLike | None = None, trials: int | None = None, tolerance: float | None = None,
                  lead: float | None = None, lambda_: float | None = None, rate: float | None = None) -> dict:
    """One call of a robot's correction kept in the folder ``state``, as ``fling correct --state``: the first call
    starts it from ``plan`` (the settings given, else the defaults; ``state/trial_0/`` is the first throw's plan);
    later calls record the throw ``measured`` (a trial folder with measured.json, as ``ingest`` writes it) and write
    the next plan to ``state/trial_<k>/`` (``rate``: what the robot is sent, sampled at its controller's rate, Hz).
    Settings given again after the start are refused. Returns state.json's content."""
    controls, csv = _plan_source(scene, plan) if plan is not None else (None, "")
    return json.loads(_fling._correct_trial(scene, os.fspath(state), controls, csv, trials, tolerance,
                                            None if lead is None else float(lead), lambda_,
                                            None if rate is None else float(rate),
                                            os.fspath(measured) if measured is not None else ""))


def ingest(scene: Scene, trial: str | os.PathLike, markers: str | os.PathLike, robot_markers: str | os.PathLike, *,
           max_clock_offset: float = 1.0, max_delay: float = 0.1, max_gap: float = 0.05, marker_noise: float = 2e-4) -> dict:
    """A lab's recording of a throw (``trial``/markers.csv or .c3d, encoders.csv, command.csv) to the measured task,
    as ``fling ingest``: writes measured.json, ingest.json, motion.csv and executed.csv into ``trial`` and returns
    ingest.json's content (the clocks' offset, the mocap frame and the tracking delay and lag, each with its σ)."""
    return json.loads(_fling._ingest(scene, os.fspath(trial), os.fspath(markers), os.fspath(robot_markers),
                                     float(max_clock_offset), float(max_delay), float(max_gap), float(marker_noise)))


def control(scene: Scene, plan: Plan | np.ndarray | str | os.PathLike, plant: str | os.PathLike, *,
            controller: str = "mpc", tick: float | None = None, iterations: int | None = None,
            time_budget: float | None = None,
            latency: str | float = "wall", gains: str = "ddp", gains_lambda: float = 1e-6,
            markers: str | os.PathLike | None = None, observer_energy: float = 1e-3,
            out: str | os.PathLike | None = None) -> dict:
    """Runs a plan on the plant in closed loop, as ``fling control``: ``controller`` "open_loop", "feedback" (DDP's
    gains at every step) or "mpc" (the remaining horizon re-solved every ``tick`` s within ``iterations`` and
    ``time_budget``; None: the scene's "control" section, else h, 1 and no time limit); ``latency`` "wall", "cpu" or a fixed time in seconds; ``markers`` (a markers CSV) makes the
    controller see only those. Returns summary.json's content (every update, the task, the real-time factor) and
    writes the folder when ``out`` is given."""
    controls, csv = _plan_source(scene, plan)
    return json.loads(_fling._control(scene, controls, csv, os.fspath(plant), controller,
                                      None if tick is None else float(tick),
                                      None if iterations is None else int(iterations),
                                      None if time_budget is None else float(time_budget), str(latency), gains,
                                      float(gains_lambda),
                                      os.fspath(markers) if markers else "", float(observer_energy),
                                      os.fspath(out) if out else ""))


def refined_check(scene: Scene, plan: Plan, factor: int = 2) -> dict:
    """The plan's joint trajectory rolled out at h/factor: how far the states move and the task metrics there."""
    return _fling._refined_check(plan._native, factor)
