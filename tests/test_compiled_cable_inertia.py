"""The compiled cable-inertia hook against :meth:`cablesim.cable_inertia.CableInertia.apply`.

Every call the Python hook makes along a run is repeated by the kernel on a copy of the same MjData,
and every array ``apply`` writes (carrier masses, applied forces, the hook's length/mass/force) is
compared; then a robot whose hook is the kernel is run beside one with the Python hook.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
import pytest
from conftest import scenario_path

from cablesim.cable_inertia import CableInertia
from cablesim.compiled.buffers import CompiledHook
from cablesim.compiled.cable_inertia import compile_cable_inertia
from cablesim.robot import Robot
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

LSPB = scenario_path("kntu_lspb_qp")
FREEFALL = scenario_path("kntu_freefall")

# Per-call agreement, relative to the largest entry of the array compared. The kernel does the
# operations of apply in the same order except the 3×3 products (numpy hands them to BLAS, whose
# summation order and fused multiply-adds may differ): each entry is ~20 roundings away from the
# inputs, each ≤ 2⁻⁵³ ≈ 1.1e-16 relative, and the forces lose up to two digits to the cancellation
# in L̇ v_B − ½|v_B|² ŝ. 1e-13 covers that with a margin; an error of the model (a wrong sign, a
# term left out, the start-of-step state instead of the mid-step one) is ≥ 1e-6 relative.
CALL_RTOL = 1e-13
# The masses are ρ L / 3, L the norm of B_i − A_i, whose entries differ from apply's by the BLAS
# product above: a few roundings of |B_i − A_i| (measured ≤ 1.3 × 2.2e-16).
MASS_RTOL = 1e-15
# Whole runs: the kernel's forces and masses differ from apply's by a few roundings (≲ 1e-15
# relative, measured) and the 500 RK4 steps carry such differences on, at worst adding a few
# roundings of the largest state entry (|v| ≤ 5 m/s) per step: 500 × 4 × 2.2e-16 × 5 ≈ 2e-12, so
# 1e-12 [m, rad, m/s, rad/s, m/s² × dt] bounds a linear growth (measured: ≤ 2e-16). A kernel force
# off by 1e-6 relative (~1e-9 N) moves the state by ~1e-10.
RUN_STATE_TOL = 1e-12
# Closed loop, the PD and the positive-tension QP turn the state's round-off into tensions; the
# QP's active set is the same, so they move by its conditioning (≲ 1e3 for this frame) times the
# state's relative round-off (≲ 1e-15), relative to the largest tension (measured: 5e-16).
RUN_TENSION_RTOL = 1e-12
# states compared per scenario (the task asks for at least 300)
MIN_STATES = 300
# whole-run length [physics steps]
RUN_STEPS = 500
# A tumbling fall (as tests/test_kntu_cdrpm.py): v [m/s] and ω (body frame) [rad/s], so that
# every term of the velocity forces is exercised, not only those of a translation.
TUMBLE_V = np.array([0.2, 0.1, -0.3])
TUMBLE_W = np.array([0.3, -0.5, 0.8])


def _robot(path: str, tumble: bool = False) -> tuple[Robot, Any, Any, Any]:
    robot, state, trajectory, controller = prepare_run(load_scenario(path))
    if tumble:
        hook = robot.hooks[0]
        assert isinstance(hook, CableInertia)
        robot.data.qvel[hook._dadr : hook._dadr + 6] = np.r_[TUMBLE_V, TUMBLE_W]
        robot.forward()
        state = robot.state()
    return robot, state, trajectory, controller


def _run(
    robot: Robot,
    state: Any,
    trajectory: Any,
    controller: Any,
    periods: int,
    each: Callable[[int], None] | None = None,
) -> None:
    """The closed loop of cablesim.runner.run_scenario (state → reference → controller → step)."""
    nsub = 1  # both scenarios: control period = physics step
    controller.reset(state)
    for k in range(periods):
        t = k * robot.timestep
        out = controller.compute(t, state, trajectory.evaluate(t))
        robot.step(np.asarray(out.command, dtype=float), nsub)
        state = robot.state()
        if each is not None:
            each(k)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    """max |a − b| over max |b| (0 for two zero arrays)."""
    scale = float(np.abs(b).max())
    diff = float(np.abs(a - b).max())
    return diff / scale if scale > 0.0 else diff


class _Checked:
    """A step hook that calls the Python hook and, first, the kernels on copies of the data."""

    def __init__(self, hook: CableInertia, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.hook = hook
        self.model = model
        self.cases = []
        for weight in (hook.include_weight, not hook.include_weight):
            python = CableInertia(model, density=hook.density, include_weight=weight)
            mirror = CableInertia(model, density=hook.density, include_weight=weight)
            d_py, d_k = mujoco.MjData(model), mujoco.MjData(model)
            compiled = compile_cable_inertia(mirror, model, d_k)
            assert compiled is not None
            self.cases.append((python, mirror, d_py, d_k, compiled))
        self.rows = hook._carriers
        self.calls = 0
        self.worst = {"mass": 0.0, "xfrc": 0.0, "force": 0.0, "length": 0.0}

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        assert model is self.model
        for python, mirror, d_py, d_k, compiled in self.cases:
            self._compare(python, mirror, data, d_py, d_k, compiled)
        self.hook.apply(model, data)  # the run's own call, last: it leaves body_mass as the run's
        self.calls += 1

    def _compare(
        self,
        python: CableInertia,
        mirror: CableInertia,
        data: mujoco.MjData,
        d_py: mujoco.MjData,
        d_k: mujoco.MjData,
        compiled: CompiledHook,
    ) -> None:
        model, rows = self.model, self.rows
        mujoco.mj_copyData(d_py, model, data)
        mujoco.mj_copyData(d_k, model, data)
        # rows the kernel fails to write stay NaN; rows it must not write are compared in full
        model.body_mass[rows] = np.nan
        d_k.xfrc_applied[rows] = np.nan
        mirror.length[:], mirror.mass[:], mirror.force[:] = np.nan, np.nan, np.nan
        compiled.kernel(compiled.params)
        mass_k = model.body_mass.copy()
        python.apply(model, d_py)
        mass_py = model.body_mass.copy()
        np.testing.assert_array_equal(np.delete(mass_k, rows), np.delete(mass_py, rows))
        for name in ("qpos", "qvel", "qacc", "qfrc_applied", "ctrl"):
            np.testing.assert_array_equal(getattr(d_k, name), getattr(data, name), name)
        others = np.setdiff1d(np.arange(model.nbody), rows)
        np.testing.assert_array_equal(d_k.xfrc_applied[others], d_py.xfrc_applied[others])
        worst = self.worst
        worst["mass"] = max(worst["mass"], _rel(mass_k[rows], mass_py[rows]))
        worst["length"] = max(worst["length"], _rel(mirror.length, python.length))
        worst["xfrc"] = max(worst["xfrc"], _rel(d_k.xfrc_applied, d_py.xfrc_applied))
        worst["force"] = max(worst["force"], _rel(mirror.force, python.force))
        np.testing.assert_array_equal(mirror.mass, mass_k[rows])  # the hook's array, as apply
        assert np.isfinite(mass_k).all() and np.isfinite(d_k.xfrc_applied).all()
        assert np.isfinite(mirror.force).all() and np.isfinite(mirror.mass).all()


@pytest.mark.parametrize(
    ("path", "tumble", "periods"),
    [(LSPB, False, 3500), (FREEFALL, False, 500), (FREEFALL, True, 500)],
    ids=["lspb_qp", "freefall", "freefall_tumbling"],
)
def test_kernel_matches_apply_along_a_run(path: str, tumble: bool, periods: int) -> None:
    """At every hook call of a run (≥ 300 states), with and without the rods' weight."""
    robot, state, trajectory, controller = _robot(path, tumble)
    hook = robot.hooks[0]
    assert isinstance(hook, CableInertia)
    checked = _Checked(hook, robot.model, robot.data)
    robot.hooks = [checked]
    _run(robot, state, trajectory, controller, periods)
    assert checked.calls >= MIN_STATES
    worst = checked.worst
    assert worst["mass"] <= MASS_RTOL and worst["length"] <= MASS_RTOL, worst
    assert worst["xfrc"] <= CALL_RTOL and worst["force"] <= CALL_RTOL, worst
    # the run moved: the velocity forces were not all zero
    assert np.abs(hook.force).max() > 0.0


class _KernelHook:
    """A step hook that runs the compiled kernel in place of ``CableInertia.apply``."""

    def __init__(self, compiled: CompiledHook, model: mujoco.MjModel, data: mujoco.MjData):
        self.compiled = compiled
        self.model, self.data = model, data

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        assert model is self.model and data is self.data  # params are views of these
        self.compiled.kernel(self.compiled.params)


@pytest.mark.parametrize(
    ("path", "tumble"),
    [(LSPB, False), (FREEFALL, False), (FREEFALL, True)],
    ids=["lspb_qp", "freefall", "freefall_tumbling"],
)
def test_whole_run_with_the_kernel(path: str, tumble: bool) -> None:
    """500 steps with the Python hook and 500 with the kernel in its place: same trajectory."""
    runs = []
    for use_kernel in (False, True):
        robot, state, trajectory, controller = _robot(path, tumble)
        if use_kernel:
            hook = robot.hooks[0]
            assert isinstance(hook, CableInertia)
            compiled = compile_cable_inertia(hook, robot.model, robot.data)
            assert compiled is not None
            robot.hooks = [_KernelHook(compiled, robot.model, robot.data)]
        # a forward pass through the hook under test (the first step holds what it writes), in
        # both runs alike: a second pass reads the qacc of the first and writes other forces
        robot.forward()
        state = robot.state()
        log: list[np.ndarray] = []
        tensions: list[np.ndarray] = []

        def record(
            _k: int,
            robot: Robot = robot,
            log: list[np.ndarray] = log,
            tensions: list[np.ndarray] = tensions,
        ) -> None:
            d = robot.data
            log.append(np.r_[d.qpos, d.qvel, d.qacc * robot.timestep])
            tensions.append(robot.applied_tensions.copy())

        _run(robot, state, trajectory, controller, RUN_STEPS, record)
        runs.append((np.array(log), np.array(tensions)))
    (python, t_python), (kernel, t_kernel) = runs
    assert python.shape == kernel.shape == (RUN_STEPS, python.shape[1])
    deviation = float(np.abs(kernel - python).max())
    t_deviation = _rel(t_kernel, t_python)
    assert deviation <= RUN_STATE_TOL, f"{deviation:.3e}"
    assert t_deviation <= RUN_TENSION_RTOL, f"{t_deviation:.3e}"
    # the platform moved (the comparison is not between two resting states)
    assert np.abs(python[-1] - python[0]).max() > 1e-3


def test_kernel_reads_the_current_timestep_and_gravity() -> None:
    """``model.opt`` changed after the build: the kernel follows, as apply reads it per call."""
    robot, _, _, _ = _robot(FREEFALL, tumble=True)
    model, data = robot.model, robot.data
    hook = robot.hooks[0]
    assert isinstance(hook, CableInertia)
    python = CableInertia(model, density=hook.density, include_weight=True)
    mirror = CableInertia(model, density=hook.density, include_weight=True)
    d_k = mujoco.MjData(model)
    compiled = compile_cable_inertia(mirror, model, d_k)
    assert compiled is not None
    model.opt.timestep = 0.0125
    model.opt.gravity[:] = [1.0, -2.0, -3.0]
    data.qacc[:] = np.linspace(-3.0, 3.0, model.nv)  # the mid-step velocity uses qacc·dt/2
    mujoco.mj_copyData(d_k, model, data)
    compiled.kernel(compiled.params)
    python.apply(model, data)
    assert _rel(mirror.force, python.force) <= CALL_RTOL
    assert _rel(d_k.xfrc_applied, data.xfrc_applied) <= CALL_RTOL
    # and the changed timestep did enter: the same state at the old timestep gives other forces
    model.opt.timestep = 0.001
    compiled.kernel(compiled.params)
    assert _rel(mirror.force, python.force) > 1e-6
