"""Where a control period of the compiled loop spends its time: each stage's kernel in a numba
loop, timed by the thread's CPU time (less disturbed than the wall clock on a shared machine).

    python tools/profile_compiled.py [SCENARIO ...] [--repeats R] [--allocations] [--no-compare]

For each scenario (default: kntu_lspb_qp; a name from ``scenarios/`` or a path to a ``.toml``
file) the run is built as ``cablesim run`` builds it (the
kernels come from the cache, or are compiled once) and run for 300 periods; at that state each
stage runs in a loop of its own and the best of ``R`` repeats is printed in µs per call:

* ``mj_step``: MuJoCo's ``mj_step`` called from numba (the floor, with no Python around it);
* ``step_period``: the loop's physics step without the step hook (command, acceleration stage,
  tensions, ``mj_RungeKutta``, ``mj_step1``), and ``hook`` the step hook alone;
* ``read_state``, ``update_tensions``, ``controller`` (with its tension distribution) and
  ``trajectory``;
* with ``[compare]``: the analytic plant's derivative, one period of its DOP853 and its state
  (``--no-compare`` builds the loop without it, as a run with the comparison off steps it:
  with the comparison on, the loop writes a record row every period);
* ``whole period``: one block of the loop's own kernel, per period (the stages above and the
  record rows, statistics and warning checks between them).

Each stage's arguments are :func:`~cablesim.compiled.borrow.borrowed` as the block kernel
borrows them (no reference counting). Each stage's loop is called through its machine code's
entry point, as the runner calls the block kernel: numba's dispatch of a call from Python (the
type resolution of every argument, milliseconds for a kernel with ``literally`` arguments)
costs as much as thousands of the timed calls, and its time varies with the state of the
processor's caches after the loop, too much to subtract.

The physics stages restart from the same ``MjData`` for every repeat. Under
``NUMBA_NRT_STATS=1`` a last column gives each stage's heap allocations per call (numba's
runtime count).

``--allocations`` (which sets ``NUMBA_NRT_STATS=1`` itself, before numba is imported) prints
instead one line per scenario, ``NAME loop A plant B``: heap allocations per period of the loop's
block kernel and of the analytic comparison's plant block (``-`` without ``[compare]``). After
one block (the warm-up) it counts a block of one period and the whole block after it: the
difference over the periods between, so that what a block costs once (unboxing its arguments,
a runtime record per array; its reference buffers) is not in it.
"""

from __future__ import annotations

import argparse
import copy
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

if __name__ == "__main__" and "--allocations" in sys.argv:
    os.environ["NUMBA_NRT_STATS"] = "1"  # read when numba is imported, below

import mujoco
import numpy as np
from numba import literally, njit, typeof, types
from numba.core.config import NRT_STATS
from numba.core.runtime import rtsys

from cablesim.compiled.borrow import borrowed
from cablesim.compiled.dispatch import call_hook
from cablesim.compiled.plant_dop853 import call_derivative, work_arrays
from cablesim.compiled.plants import call_plant_advance, call_plant_state
from cablesim.compiled.robot_kernels import read_state, step_period, update_tensions
from cablesim.compiled.trajectories import trajectory_kernel
from cablesim.control.registry import build_controller
from cablesim.runner import prepare_run
from cablesim.runner.compare import _make_plant
from cablesim.runner.compiled_loop import compile_loop
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
WARM_PERIODS = 300
#: heap allocations per call of each stage timed, in order (under NUMBA_NRT_STATS=1)
ALLOCATIONS: list[float] = []
_mj_step = types.ExternalFunction("mj_step", types.void(types.uint64, types.uint64))


@njit
def _floor(n, m, d):
    for _ in range(n):
        _mj_step(m, d)


@njit
def _step(n, rp, cmd, applied, no_hook_params, drive):
    literally(drive)
    rp, cmd, applied, no_hook_params = borrowed((rp, cmd, applied, no_hook_params))
    for _ in range(n):
        step_period(rp, 0, no_hook_params, cmd, 1, applied, drive)


@njit
def _hook(n, hook, params):
    literally(hook)
    params = borrowed(params)
    for _ in range(n):
        call_hook(hook, params)


@njit
def _state(n, rp, st, drive):
    literally(drive)
    rp, st = borrowed((rp, st))
    for _ in range(n):
        read_state(rp, st, False, 0.0, drive)


@njit
def _tensions(n, rp, drive):
    literally(drive)
    rp = borrowed(rp)
    total = 0.0  # read back, so the calls are kept
    for _ in range(n):
        update_tensions(rp, drive)
        total += rp.tension_now[0]
    return total


@njit
def _trajectory(n, t, params, ref):
    params, ref = borrowed((params, ref))
    for i in range(n):
        trajectory_kernel(t + 1e-9 * i, params, ref)


def _controller_loop(kernel: Any) -> Any:
    @njit
    def loop(n, t, st, ref, params, out):
        st, ref, params, out = borrowed((st, ref, params, out))
        for _ in range(n):
            kernel(t, st, ref, params, out)

    return loop


@njit
def _derivative(n, kind, t, y, u, params, dy):
    literally(kind)
    y, u, params, dy = borrowed((y, u, params, dy))
    for _ in range(n):
        call_derivative(kind, t, y, u, params, dy)


@njit
def _advance(n, kind, params, y0, u, t, period, rtol, atol):
    literally(kind)
    params, y0, u = borrowed((params, y0, u))
    y = y0.copy()
    work = work_arrays(y0.shape[0])
    for _ in range(n):
        y[:] = y0
        call_plant_advance(kind, params, y, u, t, period, rtol, atol, work)


@njit
def _plant_state(n, kind, params, y, u, t, st):
    literally(kind)
    params, y, u, st = borrowed((params, y, u, st))
    for _ in range(n):
        call_plant_state(kind, params, y, u, t, st)


def _entry_point(loop: Any, *args: Any) -> Callable[..., Any]:
    """The machine code of the numba function ``loop`` for a call ``loop(calls, *args)``
    (compiled here), to call without numba's dispatch (see the module docstring)."""
    loop(2, *args)
    values = (2, *args)
    wanted = [typeof(v) for v in values]
    for signature, compiled in loop.overloads.items():
        if len(signature) == len(values) and all(
            t == w or (isinstance(t, types.Literal) and t.literal_value == v)
            for t, w, v in zip(signature, wanted, values, strict=True)
        ):
            return compiled.entry_point
    raise LookupError(f"no machine code of {loop} for {wanted}")


def _best_us(
    loop: Callable[..., Any], calls: int, repeats: int, *args: Any, reset: Any = None
) -> float:
    loop = _entry_point(loop, *args)
    # what remains of a call from Python, the unboxing of its arguments (microseconds): timed
    # with no calls and subtracted
    call = np.inf
    for _ in range(repeats):
        t0 = time.thread_time()
        loop(0, *args)
        call = min(call, time.thread_time() - t0)
    best = np.inf
    allocations = _allocations()
    for _ in range(repeats):
        if reset is not None:
            reset()
        t0 = time.thread_time()
        loop(calls, *args)
        best = min(best, time.thread_time() - t0)
    ALLOCATIONS.append((_allocations() - allocations) / (repeats * calls))
    if reset is not None:
        reset()
    return 1e6 * max(best - call, 0.0) / calls


def _block_us(program: Any, k: int, repeats: int, reset: Callable[[], None]) -> float:
    """Thread CPU µs per period of the loop's own block kernel from period ``k`` (one block,
    the program's state as it is, restored for each repeat; its records are not written)."""
    fields = zip(program.state._fields, program.state, strict=True)
    state = [(name, np.copy(a)) for name, a in fields]
    best = np.inf
    allocations, periods = 0, 0
    for _ in range(repeats):
        reset()
        for name, saved in state:
            getattr(program.state, name)[...] = saved
        a0 = _allocations()
        t0 = time.thread_time()
        _, k1, _, _ = program.run_block(k)
        if k1 > k:
            best = min(best, (time.thread_time() - t0) / (k1 - k))
        allocations += _allocations() - a0
        periods += k1 - k
    ALLOCATIONS.append(allocations / max(periods, 1))
    return 1e6 * best


def _allocations() -> int:
    """numba's count of heap allocations so far (0 without NUMBA_NRT_STATS=1)."""
    return int(rtsys.get_allocation_stats().alloc) if NRT_STATS else 0


def scenario_path(name: str) -> Path:
    """The scenario file of ``name``: a path to a ``.toml`` file, or the name of one in
    ``scenarios/``."""
    path = Path(name)
    if path.suffix == ".toml" or path.parent != Path("."):
        return path
    return REPO / "scenarios" / f"{name}.toml"


def _build(name: str, compare: bool = True) -> tuple[Any, Any, Any]:
    """(robot, compiled loop, compiled comparison or None) of scenario ``name`` (see
    :func:`scenario_path`), as ``cablesim run`` builds them; ``compare=False``: without the
    file's analytic comparison, as ``cablesim run`` builds it with the comparison off."""
    scenario = load_scenario(scenario_path(name))
    robot, state, trajectory, controller = prepare_run(scenario)
    plant = plant_controller = None
    if compare and scenario.file.compare.enabled:
        plant, plant_controller, _ = _make_plant(build_controller, scenario, robot)
    program, comparison, why = compile_loop(
        scenario, robot, state, trajectory, controller, plant, plant_controller
    )
    if program is None:
        raise SystemExit(f"{name}: no compiled loop: {why}")
    return robot, program, comparison


def _count(run: Callable[[int, int], Any], k0: int, k1: int) -> int:
    """Heap allocations of ``run(k0, k1)``."""
    before = _allocations()
    run(k0, k1)
    return _allocations() - before


def _per_period(run: Callable[[int, int], Any], k: int, block_end: int) -> float:
    """Allocations per period of the block kernel ``run(k0, k1)`` over periods k … block_end,
    less what a block costs once (a block of the one period k gives that)."""
    once = _count(run, k, k + 1)
    whole = _count(run, k + 1, block_end)
    return (whole - once) / max(block_end - k - 2, 1)


def allocations_per_period(name: str, compare: bool = True) -> tuple[float, float | None]:
    """(loop, plant) heap allocations per period of scenario ``name`` (plant ``None`` without
    an analytic comparison); see the module docstring."""
    _, program, comparison = _build(name, compare)

    loop = program.run_periods
    k = program.run_block(0)[1]  # warm-up (compiles or loads the kernels)
    per_loop = _per_period(loop, k, program.block_end(k + 1))
    if comparison is None:
        return per_loop, None
    k = comparison.run_block(0, program.block_end(0))[1]
    per_plant = _per_period(comparison.run_block, k, program.block_end(k + 1))
    return per_loop, per_plant


def profile(name: str, repeats: int, compare: bool = True) -> list[tuple[str, float]]:
    """(stage, µs per call) of scenario ``name`` at its state after WARM_PERIODS periods
    (``compare=False``: the loop built without the file's analytic comparison)."""
    robot, program, comparison = _build(name, compare)
    k = 0
    while k < min(WARM_PERIODS, program.n_periods):
        if comparison is not None:
            comparison.run_block(k, program.block_end(k))
        code, k, _, _ = program.run_block(k)
        if code != 0:
            break
    rp, model = program.rp, robot.model
    start = copy.copy(robot.data)

    def reset() -> None:
        mujoco.mj_copyData(robot.data, model, start)

    t = k * program.period
    command = program.output.command.copy()
    applied = np.zeros_like(program.applied)
    _, hook_kind, drive_kind = program.kinds
    no_hook_params = (np.zeros(1),)
    rows = [
        ("mj_step", _best_us(_floor, 2000, repeats, rp.model, rp.data, reset=reset)),
        (
            "step_period (no hook)",
            _best_us(
                _step, 2000, repeats, rp, command, applied, no_hook_params, drive_kind, reset=reset
            ),
        ),
        ("hook", _best_us(_hook, 20000, repeats, hook_kind, program.hook.params, reset=reset)),
        ("read_state", _best_us(_state, 20000, repeats, rp, program.state, drive_kind)),
        ("update_tensions", _best_us(_tensions, 20000, repeats, rp, drive_kind)),
        (
            "controller",
            _best_us(
                _controller_loop(program.controller.kernel),
                5000,
                repeats,
                t,
                program.state,
                program.reference,
                program.controller.params,
                program.output,
            ),
        ),
        (
            "trajectory",
            _best_us(_trajectory, 20000, repeats, t, program.trajectory.params, program.reference),
        ),
        ("whole period (run_block)", _block_us(program, k, repeats, reset)),
    ]
    reset()
    if comparison is not None:
        kind = comparison.kinds[1]
        y, u, pp = comparison.y.copy(), comparison.u.copy(), comparison.plant_params
        dy = np.empty_like(y)
        period, rtol, atol = program.period, comparison.rtol, comparison.atol
        rows += [
            ("plant derivative", _best_us(_derivative, 20000, repeats, kind, t, y, u, pp, dy)),
            (
                "plant advance (one period)",
                _best_us(_advance, 2000, repeats, kind, pp, y, u, t, period, rtol, atol),
            ),
            (
                "plant state",
                _best_us(_plant_state, 20000, repeats, kind, pp, y, u, t, comparison.state),
            ),
        ]
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="*", default=["kntu_lspb_qp"])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument(
        "--allocations", action="store_true", help="heap allocations per period instead"
    )
    parser.add_argument(
        "--no-compare",
        dest="compare",
        action="store_false",
        help="build the loop without the file's analytic comparison (as a run with it off)",
    )
    args = parser.parse_args(argv)
    if args.allocations:
        if not NRT_STATS:
            print("--allocations: NUMBA_NRT_STATS=1 must be set before numba is imported")
            return 2
        for name in args.scenarios:
            per_loop, per_plant = allocations_per_period(name, args.compare)
            plant = "-" if per_plant is None else f"{per_plant:.2f}"
            print(f"{name} loop {per_loop:.2f} plant {plant}", flush=True)
        return 0
    for name in args.scenarios:
        load = os.getloadavg()[0]
        ALLOCATIONS.clear()
        rows = profile(name, args.repeats, args.compare)
        built = "" if args.compare else ", comparison off"
        print(f"{name} (thread CPU µs per call, best of {args.repeats}{built}; load {load:.1f})")
        for i, (stage, us) in enumerate(rows):
            allocations = f" {ALLOCATIONS[i]:8.2f} allocations" if NRT_STATS else ""
            print(f"  {stage:28s} {us:8.3f}{allocations}")
    return 0


if __name__ == "__main__":
    from cablesim.stage_timers import stage_timers_off

    with stage_timers_off():  # as cablesim runs it
        sys.exit(main())
