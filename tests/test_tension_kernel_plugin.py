"""A tension method of one's own with its own numba kernel, as docs/extending.md ("Adding a
tension method") describes it: ``examples/closed_form_tension.py`` (the improved closed form)
gives the tensions worked by hand, and ``cablesim run examples/closed_form_tension.toml --plugin
examples/closed_form_tension.py`` runs the built-in ``decentralized_pd`` in the compiled loop
with the method's kernel, logging what the Python loop logs."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO, assert_same_logs

from cablesim import plugins
from cablesim.control import TensionOptions
from cablesim.plugins import load_plugin, tension_methods
from cablesim.recording import read_mcap
from cablesim.tension import make_distribution

EXAMPLE = REPO / "examples" / "closed_form_tension.py"
EXAMPLE_SCENARIO = REPO / "examples" / "closed_form_tension.toml"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: a subprocess imports MuJoCo, numpy and numba and compiles the loop around the kernel [s]
CLI_TIMEOUT = 600.0
#: the hand-worked tensions below are sums of a few exact binary fractions and thirds: a few
#: units of round-off at 100 N
HAND_TOL = 1e-12  # [N]
#: positions, lengths, velocities [m, m/s, rad], compiled log against the Python loop's: both
#: call the same kernel for the tensions and the same law functions for the wrench, so they
#: differ by the kernels' round-off (~1e-15 relative per operation) carried through 200
#: periods of a stable closed loop; the built-in seeds stay below 1.1e-10 m
#: (tests/test_compiled_runner.py, KINEMATIC_TOL = 1e-8, whose two orders of margin this keeps)
LOOPS_TOL = 1e-8
#: tensions and commands [N]: where the closed form finds none, the tension QP solves, by DAQP
#: in Python and by the active-set kernel compiled, which agree to DAQP's primal tolerance
#: BOUND_TOL = 1e-6 N (tests/test_compiled_runner.py, FORCE_TOL)
FORCE_TOL = 1e-4
FIELD_TOLERANCES = {"tension": FORCE_TOL, "tension_command": FORCE_TOL}


@pytest.fixture(scope="module")
def example() -> Iterator[object]:
    """The example loaded as ``--plugin`` loads it; its method unregistered afterwards (other
    tests list the registered methods)."""
    yield load_plugin(EXAMPLE)
    tension_methods.remove("improved_closed_form")
    plugins._LOADED.pop(str(EXAMPLE.resolve()), None)  # a later load registers it again


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=CLI_TIMEOUT, cwd=cwd, env=env
    )


def test_the_kernel_gives_the_tensions_worked_by_hand(example: object) -> None:
    kernel = example.closed_form_kernel  # type: ignore[attr-defined]
    t = np.zeros(2)
    # two opposed cables on a line, bounds [0, 100] N: t = 50 + [1, −1]/2 · 10 = (55, 45) N
    assert kernel(np.array([[1.0, -1.0]]), np.array([10.0]), np.zeros(2), np.full(2, 100.0), t) == 0
    np.testing.assert_allclose(t, [55.0, 45.0], rtol=0, atol=HAND_TOL)
    # W = [1, 2, −1], bounds [0, 60] N, w = 180 N: around t_mid = 30 N the closed form is
    # 30 + [1, 2, −1]·120/6 = (50, 70, 10), cable 2 above 60 is held there, and the free cables
    # 1 and 3 meet the rest: 30 + [1, −1]·60/2 = (60, 0) — inside the bounds, W t = 180
    t = np.zeros(3)
    W = np.array([[1.0, 2.0, -1.0]])
    assert kernel(W, np.array([180.0]), np.zeros(3), np.full(3, 60.0), t) == 0
    np.testing.assert_allclose(t, [60.0, 60.0, 0.0], rtol=0, atol=HAND_TOL)
    # out of reach of the bounds [0, 60] N (w = 90 N on two opposed cables): it says so
    t = np.zeros(2)
    assert kernel(np.array([[1.0, -1.0]]), np.array([90.0]), np.zeros(2), np.full(2, 60.0), t) == 1


def test_the_method_is_the_kernel_and_the_qp_where_it_fails(example: object) -> None:
    W = np.array([[1.0, -1.0]])
    found = make_distribution(TensionOptions(method="improved_closed_form", t_max=100.0), 2, 1)
    sol = found.solve(W, np.array([10.0]), 0.0, 100.0)
    assert sol.status == "optimal" and sol.solver == "improved_closed_form"
    np.testing.assert_allclose(sol.tensions, [55.0, 45.0], rtol=0, atol=HAND_TOL)
    # out of reach: the tension QP's least-violation fallback, (60, 0) N, 30 N short
    sol = found.solve(W, np.array([90.0]), 0.0, 60.0)
    assert sol.solver == "daqp" and sol.fallback == "least_violation" and not sol.feasible
    np.testing.assert_allclose(sol.tensions, [60.0, 0.0], rtol=0, atol=1e-6)  # DAQP: BOUND_TOL


@pytest.mark.slow  # command-line processes and a loop compiled around the method's kernel
def test_the_method_runs_in_the_compiled_loop(tmp_path: Path) -> None:
    assert (
        "cablesim run examples/closed_form_tension.toml --plugin examples/closed_form_tension.py"
        in (REPO / "docs" / "extending.md").read_text()
    )
    logs = {}
    for engine in ("auto", "python"):
        out = tmp_path / engine
        proc = _cli(
            "run", str(EXAMPLE_SCENARIO), "--plugin", str(EXAMPLE), "--engine", engine,
            "--duration", "0.2", "--out", str(out), cwd=tmp_path,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        loop = re.search(r"control loop\W+(\w+)", proc.stdout)  # the summary's row
        assert loop is not None, proc.stdout
        logs[engine] = (loop.group(1), read_mcap(next(out.glob("*.mcap"))))
    assert logs["auto"][0] == "compiled" and logs["python"][0] == "python"
    compiled, python = logs["auto"][1], logs["python"][1]
    assert_same_logs(compiled, python, FIELD_TOLERANCES, LOOPS_TOL)
    assert set(python.fields["solver_status"]) == {"optimal"}
    command = python.fields["tension_command"]
    assert np.all(command >= 10.0 - 1e-6) and np.all(command <= 500.0 + 1e-6)


def test_only_a_qp_method_on_daqp_gets_the_compiled_distribution(example: object) -> None:
    """The kernel goes in place of the compiled QP: a ``"qp"`` method with the DAQP backend
    (``KernelTensions`` falls back on DAQP's QP); another backend or family takes the Python
    loop."""
    from cablesim.plugins import register_tension_method

    entry = tension_methods.get("improved_closed_form")
    assert entry.own_kernel() is example.closed_form_kernel  # type: ignore[attr-defined]
    assert entry.kernel_code(TensionOptions(method="improved_closed_form")) == 0  # METHOD_QP
    other = TensionOptions(method="improved_closed_form", solver="quadprog")
    assert entry.kernel_code(other) is None
    kernel = example.closed_form_kernel  # type: ignore[attr-defined]
    register_tension_method("unbounded_kernel", factory=object, family="pinv", kernel=kernel)
    try:
        options = TensionOptions(method="unbounded_kernel")
        assert tension_methods.get("unbounded_kernel").kernel_code(options) is None
    finally:
        tension_methods.remove("unbounded_kernel")


def test_the_controller_kernel_around_the_method_is_an_in_memory_copy(example: object) -> None:
    """The built-in ``decentralized_pd`` compiled with the method: its kernel is a copy compiled
    in memory (never cached: the method is this process's) whose distribution is the method's;
    with the built-in ``qp`` it is the cached kernel itself."""
    from numba.core.caching import NullCache

    from cablesim.compiled.decentralized_pd import (
        compile_decentralized_pd,
        decentralized_pd_kernel,
    )
    from cablesim.compiled.tension_plugins import distribution_with
    from cablesim.runner import prepare_run
    from cablesim.scenario import load_scenario, parse_scenario

    scenario = load_scenario(EXAMPLE_SCENARIO)
    controller = prepare_run(scenario)[3]
    compiled = compile_decentralized_pd(controller)
    assert compiled is not None
    assert compiled.kernel is not decentralized_pd_kernel
    assert isinstance(compiled.kernel._cache, NullCache)
    replacement = distribution_with(example.closed_form_kernel)  # type: ignore[attr-defined]

    def reaches(kernel: object, seen: set[int]) -> bool:  # the replacement, somewhere below
        if id(kernel) in seen:
            return False
        seen.add(id(kernel))
        scope = kernel.py_func.__globals__  # type: ignore[attr-defined]
        names = kernel.py_func.__code__.co_names  # type: ignore[attr-defined]
        found = [scope.get(n) for n in names]
        return any(f is replacement for f in found) or any(
            reaches(f, seen) for f in found if hasattr(f, "py_func") and f is not replacement
        )

    assert reaches(compiled.kernel, set())
    text = EXAMPLE_SCENARIO.read_text().replace('"improved_closed_form"', '"qp"')
    builtin = compile_decentralized_pd(prepare_run(parse_scenario(text))[3])
    assert builtin is not None and builtin.kernel is decentralized_pd_kernel
