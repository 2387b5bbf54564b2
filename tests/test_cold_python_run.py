"""A first run on an empty kernel cache that takes the Python loop compiles nothing on its way.

The runner takes the Python loop where the compiled loop is not in numba's cache and the run is
quicker than compiling it (:func:`cablesim.warmup.python_loop_seconds`); that run must then not
wait for numba either: every kernel it would call (the controllers' kernel builders, the Python
controllers' compiled helpers, the pre-flight check, run diagnostics and settling metrics) is
taken only where its machine code is cached, with its numpy twin otherwise
(:class:`cablesim.evaluation.KernelChoice`). Each run here is a fresh process (numba reads
``NUMBA_CACHE_DIR`` at import) on an empty cache folder of its own, with the background compile
off, and counts numba's compiles through its event API (``numba:compile``, sent only for a
compile, not for machine code loaded from the cache).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cablesim import warmup

ROOT = Path(__file__).resolve().parent.parent
#: the Quickstart's scenario (computed torque of a planar pulley robot, paper 001), paper
#: 000's cable-space PD (its Python controller calls compiled helpers where they are cached) and
#: computed torque of the spatial point robot (its point-mass model has a kernel, likewise)
SCENARIOS = ("trevisani2006_circle", "khosravi2011_pose_target", "skycam4_circle")
#: a few control periods: enough to reach the controller, the log writer and the diagnostics [s]
DURATION_S = 0.02
#: hang guard for one cold process on a loaded 2-core machine [s] (not a timing check)
GUARD_S = 600
#: compiles a cold Python-loop run may still do, with the reason; every other one fails the test
ALLOWED_COMPILES: dict[str, str] = {
    # none: the scene template, the log writer and the controllers take their uncompiled paths
    # where their machine code is not cached (cablesim.evaluation.KernelChoice)
}
#: the point-mass model's numpy twin against its kernel, per output relative to its largest
#: entry: sums of n ≤ 4 products of order-one factors taken in another order (and Ẋ·u_i from the
#: normalised rows), a few ulps (2.2e-16) each
POINT_TERMS_RTOL = 1e-14
#: pseudo-inverse against the compiled minimum-norm solve: two orderings of an n×n solve with
#: n = 3 on a well-conditioned W, a few ulps of the largest tension
MIN_NORM_RTOL = 1e-12

_RUN = """
import json, sys
from numba.core import event

compiles, depth = [], [0]

class Compiles(event.Listener):
    def on_start(self, ev):
        f = ev.data["dispatcher"].py_func
        if depth[0] == 0:  # a kernel's callees compile inside its compile: count the kernel
            compiles.append(f.__module__ + "." + f.__qualname__)
        depth[0] += 1

    def on_end(self, ev):
        depth[0] -= 1

event.register("numba:compile", Compiles())
from cablesim.runner import run_scenario

r = run_scenario(sys.argv[1], sys.argv[2], quiet=True, duration=float(sys.argv[3]),
                 quick_start=True)
print(json.dumps({"engine": r.summary["engine"], "status": r.status, "compiles": compiles}))
"""


def _cold_run(scenario: Path, tmp: Path) -> dict[str, object]:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(tmp / "numba")  # empty: nothing compiled yet
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env[warmup.BACKGROUND_ENV] = "0"
    done = subprocess.run(
        [sys.executable, "-c", _RUN, str(scenario), str(tmp / "out"), str(DURATION_S)],
        env=env,
        capture_output=True,
        text=True,
        timeout=GUARD_S,
    )
    assert done.returncode == 0, done.stderr
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


@pytest.mark.slow
@pytest.mark.parametrize("name", SCENARIOS)
def test_cold_python_loop_run_compiles_no_kernel(name: str, tmp_path: Path) -> None:
    result = _cold_run(ROOT / "scenarios" / f"{name}.toml", tmp_path)
    assert result["status"] == "completed", result
    engine = str(result["engine"])
    assert engine.startswith("python (the compiled loop is not compiled yet"), engine
    compiles = list(result["compiles"])  # type: ignore[call-overload]
    unexpected = [c for c in compiles if c not in ALLOWED_COMPILES]
    assert unexpected == [], f"numba compiled on the cold Python-loop path: {unexpected}"


def test_cable_space_pd_minimum_norm_twin_matches_the_kernel() -> None:
    """The numpy least squares that the Python cable-space PD takes where the compiled solve is
    not cached gives the compiled minimum-norm tensions (paper 000's robot at its start pose),
    and both meet W t = w with t in W's row space (the minimum-norm solution)."""
    from cablesim.analytic.khosravi2011 import KhosraviParams, cable_jacobian
    from cablesim.compiled.tension import minimum_norm
    from cablesim.control.tension_distribution import pseudo_inverse_tensions

    params = KhosraviParams()
    W = -cable_jacobian(np.array([0.43, -2.335, 0.02]), params).T
    w = -params.gravity_wrench
    compiled = np.empty(W.shape[1])
    minimum_norm(W, w, compiled)
    twin = pseudo_inverse_tensions(W, w)
    scale = float(np.max(np.abs(compiled)))
    np.testing.assert_allclose(twin, compiled, rtol=0, atol=MIN_NORM_RTOL * scale)
    # independent of either: W t = w, and t = Wᵀ y for the y of W Wᵀ y = w
    y = np.linalg.solve(W @ W.T, w)
    np.testing.assert_allclose(W @ twin, w, rtol=0, atol=MIN_NORM_RTOL * scale)
    np.testing.assert_allclose(twin, W.T @ y, rtol=0, atol=MIN_NORM_RTOL * scale)


def test_point_mass_model_twin_matches_the_kernel() -> None:
    """The numpy point-mass model that computed torque takes where the compiled one is not
    cached gives the kernel's M_X, N_X, U and L: on the spatial camera robot (d = 3) at moving
    states across its field, and on a planar point robot (d = 2) of three cables."""
    from cablesim.bridges.pulley_point import params_from_robot, point_dynamics_terms
    from cablesim.compiled.computed_torque import point_terms
    from cablesim.robot import Robot

    sky = params_from_robot(Robot.load("skycam4"))
    spatial = (sky.anchors, sky.J, sky.c, sky.r, sky.mass, sky.damping, sky.gravity_force)
    planar = (
        np.array([[0.0, 0.0], [2.0, 0.0], [1.0, 1.5]]),  # anchors [m]
        np.array([0.01, 0.02, 0.015]),  # J [kg·m²]
        np.array([0.002, 0.001, 0.003]),  # c [N·m·s]
        0.05,  # r [m]
        np.array([3.2, 3.1]),  # M_p [kg]
        np.array([0.4, 0.5]),  # D_p [N·s/m]
        np.array([0.0, -29.4]),  # m g [N]
    )
    rng = np.random.default_rng(11)
    states = []
    for _ in range(4):  # across the field and its heights [m], moving at metres per second
        states.append((spatial, rng.uniform([-8, -5, 5], [8, 5, 11]), rng.normal(0, 3, 3)))
        states.append((planar, rng.uniform([0.6, 0.3], [1.4, 0.9]), rng.normal(0, 0.5, 2)))
    for model, X, V in states:
        n, d = model[0].shape
        compiled = (np.empty((d, d)), np.empty(d), np.empty((n, d)), np.empty(n))
        point_terms(*model, X, V, *compiled)
        twin = point_dynamics_terms(*model, X, V)
        for got, want in zip(twin, compiled, strict=True):
            scale = float(np.max(np.abs(want)))
            np.testing.assert_allclose(got, want, rtol=0, atol=POINT_TERMS_RTOL * scale)


_CONTROLLER = """
import json, sys
from cablesim import warmup
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

found = []
for path in sys.argv[2:]:
    _, state, trajectory, controller = prepare_run(load_scenario(path))
    if sys.argv[1] == "warmup":
        found.append(warmup.compile_controller_kernels(controller, state, trajectory))
    else:  # as a later Python-loop run builds and calls it
        controller.reset(state)
        controller.compute(0.0, state, trajectory.evaluate(0.0))
        choices = warmup.controller_kernel_choices(controller)
        found.append([[c.method, c.fell_back] for c in choices])
print(json.dumps(found))
"""
#: the Python controllers with compiled helpers, and how many each holds: paper 000's cable-space
#: PD (the minimum-norm solve, the torque law) and computed torque on the spatial point robot (its
#: point-mass model)
CONTROLLER_SCENARIOS = {"khosravi2011_pose_target": 2, "skycam4_circle": 1}


def _controller_process(cache: Path, what: str) -> object:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(cache)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    scenarios = [str(ROOT / "scenarios" / f"{name}.toml") for name in CONTROLLER_SCENARIOS]
    done = subprocess.run(
        [sys.executable, "-c", _CONTROLLER, what, *scenarios],
        env=env,
        capture_output=True,
        text=True,
        timeout=GUARD_S,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_warmup_compiles_the_kernels_a_python_controller_takes_where_cached(
    tmp_path: Path,
) -> None:
    """`cablesim warmup` leaves the cable-space PD's compiled helpers and computed torque's
    point-mass model in the cache, so that a later Python-loop run (video, live) takes them
    rather than their numpy twins; on a cache without them the same process falls back (fresh
    processes, empty caches)."""
    counts = list(CONTROLLER_SCENARIOS.values())
    cold, warm = tmp_path / "cold", tmp_path / "warm"
    assert _controller_process(cold, "run") == [[["cached", True]] * n for n in counts]
    assert _controller_process(warm, "warmup") == counts
    assert _controller_process(warm, "run") == [[["cached", False]] * n for n in counts]
