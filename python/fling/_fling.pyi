# SPDX-License-Identifier: MIT
# Type hints of the extension module fling._fling (python/fling_module.cpp); the public API is fling/__init__.py.
from typing import Any, Callable, Sequence

import numpy as np

class InputError(ValueError):
    """Bad input: a scene, mesh, robot file, controls or argument. Carries where it is."""
    file: str
    field: str
    value: str
    message: str

class Scene:
    name: str
    description: str
    file: str
    time_step: float
    num_steps: int
    num_nodes: int
    num_tets: int
    rest_positions: np.ndarray      # nodes × 3
    initial_positions: np.ndarray   # nodes × 3, x_0 (static equilibrium when the scene asks for it)
    tets: np.ndarray                # tets × 4 (int)
    surface: np.ndarray             # faces × 3 (int)
    has_robot: bool
    joint_names: list[str]
    initial_controls: np.ndarray    # u before t = 0
    has_objective: bool

class IterationLog:
    iteration: int
    objective: float
    gradient_norm: float
    lambda_: float
    alpha: float
    exact_hessian: bool
    rollouts: int
    constraint_violation: float
    constraint_violation_norm: float
    dual_infeasibility: float
    seconds: float
    rollout_seconds: float
    derivative_seconds: float
    solve_seconds: float
    transition_seconds: float

class _Plan:
    solver: str
    status: str
    converged: bool
    objective: float
    iterations: int
    controls: np.ndarray
    knots: np.ndarray | None
    scene: Scene
    log: list[IterationLog]
    feedback_gains: list[np.ndarray]
    task: list[dict[str, Any]]
    cpu_seconds: float
    def _states(self, nodes: int) -> np.ndarray: ...

class _Simulation:
    status: str
    ok: bool
    failure: str
    steps_done: int
    controls: np.ndarray
    seconds: float
    def _states(self, nodes: int) -> np.ndarray: ...

def has_ipopt() -> bool: ...
def _load_scene(path: str, steps: int | None = None) -> Scene: ...
def _scene_from_json(text: str, name: str, folder: str, steps: int | None = None) -> Scene: ...
def _scene_controls(scene: Scene, csv: str) -> np.ndarray: ...
def _solve(scene: Scene, solver: str, hessian: str | None, max_iterations: int | None, initial: np.ndarray | None,
           initial_csv: str, refine: int, ipopt_options: Sequence[str], ipopt_gradient_scaling: bool,
           ipopt_proximal: float | None, knot_spacing: float | None, accuracy: float | None,
           export_rate: float | None, callback: Callable[[IterationLog], None] | None) -> _Plan: ...
def _solve_summary(plan: _Plan) -> str: ...
def _write_solve_folder(dir: str, plan: _Plan, every: int = 1) -> str: ...
def _simulate(scene: Scene, controls: np.ndarray | None, controls_csv: str, explicit_euler: bool) -> _Simulation: ...
def _simulation_summary(scene: Scene, simulation: _Simulation) -> str: ...
def _write_simulation_folder(dir: str, scene: Scene, simulation: _Simulation, every: int = 1) -> str: ...
def _evaluate(scene: Scene, controls: np.ndarray, gradient: bool) -> dict[str, Any]: ...
def _refined_check(plan: _Plan, factor: int) -> dict[str, Any]: ...
def _execute(scene: Scene, controls: np.ndarray | None, csv: str, plant: str, markers: str, capture_rate: float,
             lead: float, out: str) -> str: ...
def _correct(scene: Scene, controls: np.ndarray | None, csv: str, plant: str, trials: int, tolerance: float,
             lead: float, out: str) -> str: ...
def _control(scene: Scene, controls: np.ndarray | None, csv: str, plant: str, kind: str, tick: float | None,
             iterations: int | None, time_budget: float | None, latency: str, gains: str, gains_lambda: float, markers: str, observer_energy: float,
             out: str) -> str: ...
def _identify(scene: str, params: list[str], markers: str, data: list[tuple[str, str]],
              validate: list[tuple[str, str]], initial: list[tuple[str, float]],
              bounds: list[tuple[str, float, float]], time_step: float, max_iterations: int, controls: str,
              out: str) -> str: ...
