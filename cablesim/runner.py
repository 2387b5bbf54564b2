"""Running a scenario: robot, initial state, trajectory, controller, control loop, MCAP log.

:func:`run_scenario` steps the robot one control period at a time: state → reference →
controller → ``robot.step(command, steps_per_period)`` (zero-order hold) → record. The record at
control instant t_k = k·T pairs the state at t_k with the command applied on [t_k, t_k + T) and the
tensions that command produced at t_k (``robot.applied_tensions``); the last record is the final
state at the end of the run, under the last command still held.

A run always leaves a finalised MCAP file: when the simulation diverges (non-finite state, a
MuJoCo bad-state warning), the controller fails, or SIGINT/SIGTERM arrives, the loop stops, the log
is closed with everything recorded so far, and :class:`RunResult` says why (exit code 1, or 130 /
143 for the signals).
"""

from __future__ import annotations

import copy
import math
import os
import signal
import subprocess
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from cablesim.exceptions import CablesimError, ModelError, SimulationDiverged
from cablesim.scenario import (
    COMPARE_FIELDS,
    Scenario,
    ScenarioError,
    ScenarioIssue,
    load_scenario,
)
from cablesim.signals import StopFlag, catch_signals

if TYPE_CHECKING:
    import numpy as np

    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__ = [
    "ENGINES",
    "EXIT_DONE",
    "EXIT_FAILED",
    "MCAP_MAGIC",
    "RUN_METADATA_NAME",
    "EngineUnavailable",
    "OutputNotWritable",
    "RunResult",
    "check_writable",
    "is_cablesim_log",
    "output_path",
    "run_scenario",
]

EXIT_DONE = 0
EXIT_FAILED = 1
#: the MCAP writer's mode: "thread" keeps the stepping loop free of compression and I/O (measured on
#: 2 cores: 3.5 µs per record in the loop against 9 µs in the foreground; a writer process cost
#: more there because both cores were busy). All modes write the same bytes.
_RECORDER_MODE: Literal["thread"] = "thread"
#: rate of the Foxglove 3-D scene channel [Hz]: smooth playback, ~7 µs per control period
_SCENE_RATE_HZ = 30.0
#: progress bar updates per run (each costs a little; the loop itself is ~10-50 µs per period)
_PROGRESS_UPDATES = 200
_VERSIONED_PACKAGES = ("cablesim", "mujoco", "numpy", "scipy", "qpsolvers", "daqp", "numba")
#: MuJoCo warnings after which the run is no longer the scenario's: MuJoCo resets the state
#: (bad qpos/qvel/qacc) or zeroes the command (bad ctrl: non-finite or above 1e10)
_BAD_STATE_WARNINGS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL")


#: name of the metadata record written at the end of the log with the run's counts
RUN_METADATA_NAME = "cablesim_run"
#: console width [columns] of the summary table when stdout is not a terminal
_PIPE_WIDTH = 400

#: loops :func:`run_scenario` can run (its ``engine`` argument)
ENGINES = ("auto", "compiled", "python")


class EngineUnavailable(CablesimError):
    """``engine="compiled"`` was asked for a run with a part that has no compiled kernel."""


class OutputNotWritable(CablesimError):
    """The output directory cannot be created or written (checked before the run starts)."""


@dataclass
class RunResult:
    """What a run did.

    ``status`` is ``"completed"``, ``"diverged"``, ``"failed"`` (the controller or the
    comparison failed), or ``"interrupted"``; ``exit_code`` is the command line's.
    """

    status: str
    exit_code: int
    path: Path
    """the MCAP file"""
    message: str = ""
    summary: dict[str, Any] = field(default_factory=dict)
    comparison: dict[str, float] | None = None
    """max deviation per field between MuJoCo and the analytic plant (orientation: angle [rad])"""


# ------------------------------------------------------------------------------------ helpers
#: the first bytes of every MCAP file (the format's magic)
MCAP_MAGIC = b"\x89MCAP0\r\n"
#: the MCAP header's library string of a log cablesim wrote starts with this
_LOG_LIBRARY_PREFIX = "cablesim"
#: bytes read to recognise a log (magic, header opcode and length, profile and library strings)
_LOG_PROBE_BYTES = 512


def output_path(scenario: Scenario, out_dir: str | os.PathLike[str]) -> Path:
    """The MCAP file of ``scenario``: ``[recording] path`` (relative to ``out_dir``) or
    ``out_dir/<scenario stem>.mcap``.

    Raises:
        OutputNotWritable: ``[recording] path`` leaves ``out_dir`` (absolute, ``~`` or ``..``;
            validation reports it at its line first, this guards scenarios built another way).
    """
    out = Path(out_dir)
    custom = scenario.file.recording.path
    if custom is None:
        return out / f"{scenario.name}.mcap"
    p = out / custom
    inside = os.path.normpath(p)
    base = os.path.normpath(out)
    if (
        Path(custom).is_absolute()
        or custom.startswith("~")
        or ".." in Path(custom).parts
        or os.path.commonpath([base, inside]) != base
    ):
        raise OutputNotWritable(
            f"recording.path {custom!r} is outside the output folder {out}; give a path inside it"
        )
    return p


def is_cablesim_log(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is an MCAP file written by cablesim (also one cut short by a killed run):
    the MCAP magic followed by a header whose library string names cablesim."""
    import struct

    try:
        with open(path, "rb") as f:
            head = f.read(_LOG_PROBE_BYTES)
    except OSError:
        return False
    n = len(MCAP_MAGIC)
    if not head.startswith(MCAP_MAGIC) or head[n : n + 1] != b"\x01":
        return False
    try:
        at = n + 1 + 8  # opcode, record length
        (profile_len,) = struct.unpack_from("<I", head, at)
        at += 4 + profile_len
        (library_len,) = struct.unpack_from("<I", head, at)
        library = head[at + 4 : at + 4 + library_len].decode("utf-8")
    except (struct.error, UnicodeDecodeError):
        return False
    return library.startswith(_LOG_LIBRARY_PREFIX)


def check_writable(path: Path) -> bool:
    """Create ``path``'s folder if needed and check that a file can be written there.

    An existing file at ``path`` is replaced only if it is a cablesim log
    (:func:`is_cablesim_log`): any other file is left alone.

    Returns:
        whether ``path`` holds the log of an earlier run, which the run will replace.

    Raises:
        OutputNotWritable: naming the folder or file and the reason.
    """
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputNotWritable(
            f"cannot create the output directory {folder}: {err.strerror or err}"
        ) from None
    if path.is_dir():
        raise OutputNotWritable(f"cannot write {path}: it is a directory")
    replaces = path.exists() or path.is_symlink()
    if replaces and (path.is_symlink() or not is_cablesim_log(path)):
        raise OutputNotWritable(
            f"refusing to overwrite {path}: it exists and is not a cablesim log; move it away "
            "or choose another recording.path or --out folder"
        )
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".cablesim-write-check-"):
            pass
    except OSError as err:
        raise OutputNotWritable(
            f"the output directory {folder} is not writable: {err.strerror or err}"
        ) from None
    return replaces


def _check_video(target: Path) -> None:
    """The live video's file may replace only an earlier video (before anything runs).

    Raises:
        OutputNotWritable: another file is there.
    """
    from cablesim.rendering.encoder import check_video_target

    try:
        check_video_target(target)
    except FileExistsError as err:
        raise OutputNotWritable(f"{target}: {err.strerror}") from None


def _versions() -> dict[str, str]:
    out = {}
    for name in _VERSIONED_PACKAGES:
        try:
            out[f"{name}_version"] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            out[f"{name}_version"] = "not installed"
    return out


def _git_revision() -> str | None:
    """The package's git revision (``+dirty`` with uncommitted changes), or None outside a repo."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _metadata(
    scenario: Scenario, robot: Robot, engine: str, controller: str | None = None
) -> dict[str, str]:
    meta = {
        "robot": robot.name,
        "robot_file": str(scenario.robot_path),
        "drive": robot.drive,
        "task": robot.task,
        "n_cables": str(robot.n_cables),
        "cable_names": ",".join(robot.cable_names),
        "timestep": repr(robot.timestep),
        "integrator": robot.integrator,
        "control_period": repr(scenario.period),
        "steps_per_period": str(scenario.steps_per_period),
        "record_period": repr(scenario.period * scenario.record_every),
        "duration": repr(scenario.duration),
        "scenario": scenario.name,
        "controller": controller or scenario.controller.type,
        "control_loop": engine,
        **_versions(),
    }
    rev = _git_revision()
    if rev is not None:
        meta["git_revision"] = rev
    return meta


# the signal flag the loops check (one home: cablesim.signals)
_Stop = StopFlag
_signals = catch_signals


def _quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle between unit quaternions a and b [rad] (sign-insensitive)."""
    import numpy as np

    # |a|·|b| as np.linalg.norm computes it (sqrt of the dot product), without its overhead
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    norms = math.sqrt(a.dot(a)) * math.sqrt(b.dot(b))
    dot = abs(float(np.dot(a, b))) / max(norms, 1e-300)
    return 2.0 * math.acos(min(1.0, dot))


def _reference(trajectory: Any, t: float, task: str, z: float) -> tuple[Any, np.ndarray]:
    """(trajectory point, reference point [m] shape (3,)); planar references sit at height z."""
    import numpy as np

    point = trajectory.evaluate(t)
    p = np.asarray(point.position, dtype=float)
    if p.shape[0] == 2:
        p = np.array([p[0], p[1], z])
    return point, p


def _hold_at(state: RobotState, task: str) -> Any:
    """A trajectory that holds the initial pose (the reference when the scenario has none)."""
    from cablesim.trajectories import Hold

    if task == "spatial":
        return Hold(state.position, [float(q) for q in state.orientation])
    if task == "planar":
        return Hold(state.position[:2], float(state.task_position[2]))
    return Hold(state.position[:2])


def _set_initial_state(robot: Robot, scenario: Scenario, resolve: bool = True) -> None:
    import numpy as np

    ini = scenario.file.initial
    robot.reset(ini.keyframe or "home")
    if ini.rest_length is not None:
        robot.set_rest_lengths(ini.rest_length)
    if ini.position is not None or ini.velocity is not None or ini.orientation is not None:
        state = robot.state()
        position = ini.position if ini.position is not None else state.task_position
        orientation = ini.orientation
        if orientation is None and robot.task == "spatial":
            orientation = list(state.orientation)
        try:
            robot.set_task_state(position, velocity=ini.velocity, orientation=orientation)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
            # an initial pose the robot cannot take (out of the passive arm's reach, absurd
            # numbers): bad input, reported at the field like every other scenario error
            where = ("initial", "position") if ini.position is not None else ("initial",)
            raise ScenarioError(
                [
                    ScenarioIssue(
                        str(scenario.path or "<scenario>"),
                        scenario.locator.line(where),
                        ".".join(where),
                        f"the robot cannot take this initial state: {err}",
                    )
                ]
            ) from None
    if resolve:
        _resolve_equilibrium(robot, scenario)


def _resolve_equilibrium(robot: Robot, scenario: Scenario) -> None:
    """Re-solve the initial state where overrides broke its equilibrium
    (:mod:`cablesim.checks.equilibrium`), or refuse at ``[robot.overrides]`` with the numbers."""
    from cablesim.checks.equilibrium import EquilibriumUnavailable, restore_equilibrium
    from cablesim.checks.preflight import tension_limits

    try:
        t_min, t_max = tension_limits(scenario, robot)
        table = scenario.controller_config.get("tension")
        t_ref = table.get("t_ref") if isinstance(table, Mapping) else None
        restore_equilibrium(
            robot,
            scenario,
            lambda base: _set_initial_state(base, scenario, resolve=False),
            t_min,
            t_max,
            t_ref,
        )
    except EquilibriumUnavailable as err:
        where = ("robot", "overrides")
        raise ScenarioError(
            [
                ScenarioIssue(
                    str(scenario.path or "<scenario>"),
                    scenario.locator.line(where),
                    ".".join(where),
                    f"{err}; set [initial] rest_length, or change the overrides",
                )
            ]
        ) from None


def _preflight(scenario: Scenario, robot: Robot, state: RobotState, trajectory: Any) -> Any:
    """The pre-flight check of the run's reference (:mod:`cablesim.checks.preflight`)."""
    import numpy as np

    from cablesim.checks.preflight import (
        PreflightIssue,
        PreflightReport,
        preflight_check,
        tension_limits,
    )

    t_min, t_max = tension_limits(scenario, robot)
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # absurd references: flagged anyway
            return preflight_check(
                robot,
                trajectory,
                state,
                period=scenario.period,
                n_periods=scenario.n_periods,
                t_min=t_min,
                t_max=t_max,
            )
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
        # numbers the check cannot work with (a reference 1e300 m away): said, not fatal
        message = f"the pre-flight check could not run: {type(err).__name__}: {err}"
        return PreflightReport(issues=[PreflightIssue("unchecked", 0.0, None, [], message)])


def _input_kind(robot: Robot) -> str:
    return "cable_tension" if robot.drive == "force" else "motor_torque"


# ------------------------------------------------------------------------------------- running
@dataclass
class _Stats:
    """Running extrema over every control period (not only the recorded ones)."""

    position_error: float = 0.0
    orientation_error: float = 0.0
    tension_min: float = math.inf
    tension_max: float = -math.inf
    torque_max: float = 0.0
    infeasible: int = 0
    periods: int = 0


def _tension_bounds(scenario: Scenario, robot: Robot) -> tuple[float, float] | None:
    """(t_min, t_max) [N] for colour maps: the scenario's tension bounds, else the force
    actuators' control range, else ``None``."""
    config = scenario.controller_config
    # the built-ins' [controller.tension] table, else bounds a plug-in keeps at the top
    tension = config.get("tension")
    tension = dict(tension) if isinstance(tension, Mapping) else config
    lo, hi = tension.get("t_min"), tension.get("t_max")
    numbers = all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in (lo, hi))
    if numbers and math.isfinite(hi):
        return float(lo), float(hi)
    if robot.drive == "force":
        ranges = robot.model.actuator_ctrlrange[robot._actuator_ids]
        if robot.model.actuator_ctrllimited[robot._actuator_ids].all():
            return float(ranges[:, 0].min()), float(ranges[:, 1].max())
    return None


def prepare_run(
    scenario: Scenario, controller: Any = None, trajectory: Any = None
) -> tuple[Robot, RobotState, Any, Any]:
    """The scenario's robot in its initial state, that state, the reference trajectory and the
    controller — built the way :func:`run_scenario` builds them (benchmarks use it too).

    ``controller`` and ``trajectory`` replace the scenario's, as in :func:`run_scenario`.

    Raises:
        ScenarioError: the initial state or a controller value does not suit the robot.
        RobotNotFound, ModelError, ControllerUnavailable: as :func:`run_scenario`.
    """
    from cablesim.control.registry import build_controller
    from cablesim.plugins import ControllerUnavailable, PluginError
    from cablesim.robot import Robot
    from cablesim.trajectories import trajectory_from_dict

    if controller is not None or trajectory is not None:
        scenario = _with_plugins(scenario, controller, trajectory)
    try:
        robot = Robot.load(
            scenario.robot_name if scenario.path is not None else str(scenario.robot_path),
            scenario.overrides,
        )
    except ModelError as err:
        where = ("robot", "name")
        text = str(err)
        if str(scenario.robot_path) not in text:
            text = f"{scenario.robot_path}: {text}"
        raise ScenarioError(
            [
                ScenarioIssue(
                    str(scenario.path or "<scenario>"),
                    scenario.locator.line(where),
                    "robot.name",
                    text,
                )
            ]
        ) from None
    _set_initial_state(robot, scenario)
    state = robot.state()
    if trajectory is None or isinstance(trajectory, (str, Mapping)):
        trajectory = (
            trajectory_from_dict(scenario.file.trajectory)
            if scenario.file.trajectory is not None
            else _hold_at(state, robot.task)
        )
    try:
        if controller is None or isinstance(controller, str):
            controller = _make_controller(build_controller, scenario, robot)
        else:
            controller = _check_controller(controller, scenario, robot)
    except (ScenarioError, ControllerUnavailable, PluginError):
        raise
    except (CablesimError, KeyError, IndexError, ArithmeticError) as err:
        # the robot breaks what the controller assumes: a name, a drive, a shape
        raise _does_not_fit(scenario, robot, err) from None
    return robot, state, trajectory, controller


def _run_counts(status: str, stats: _Stats, program: Any, out: Any) -> dict[str, str]:
    """The ``cablesim_run`` metadata written at the end of the log: the counts of the summary,
    so that the log says what the summary said."""
    return {
        "status": status,
        "control_steps": str(stats.periods),
        "infeasible_tension_steps": str(stats.infeasible),
        "infeasible_final_record": str(_final_record_flagged(status, program, out)).lower(),
    }


def _final_record_flagged(status: str, program: Any, out: Any) -> bool:
    """Whether the log's final record (the final state under the last command, written when the
    run completes) carries an infeasible tension status: the log then flags one record more
    than the control periods the summary counts."""
    if status != "completed":
        return False
    if program is not None:
        return not bool(program.output.feasible[0])
    return out is not None and not getattr(out, "feasible", True)


def _does_not_fit(scenario: Scenario, robot: Robot, err: Exception) -> ScenarioError:
    """A controller that cannot work with this robot (a name its model needs is missing, the
    robot breaks the controller's assumptions), reported at ``controller.type``."""
    text = str(err.args[0]) if isinstance(err, KeyError) and err.args else str(err)
    where = ("controller", "type")
    return ScenarioError(
        [
            ScenarioIssue(
                str(scenario.path or "<scenario>"),
                scenario.locator.line(where),
                "controller.type",
                f"{scenario.controller.type} does not fit the robot {robot.name} "
                f"({scenario.robot_path}): {text}",
            )
        ]
    )


def _with_plugins(scenario: Scenario, controller: Any, trajectory: Any) -> Scenario:
    """``scenario`` with the ``[controller]`` / ``[trajectory]`` a registered name (or a
    trajectory table) names instead of the file's; objects leave it as it is.

    Raises:
        ScenarioError: the name's config model rejects its defaults (it needs fields).
        ControllerUnavailable: no controller of that name is registered.
    """
    from dataclasses import replace

    from cablesim.plugins import controllers
    from cablesim.scenario import _Collector, _validate_controller

    if isinstance(controller, str) and controller != scenario.controller.type:
        controllers.get(controller)  # ControllerUnavailable for an unknown name
        issues = _Collector(str(scenario.path or "<scenario>"), scenario.locator)
        config = _validate_controller({"type": controller}, issues, set())
        if config is None:
            raise ScenarioError(issues.issues)
        scenario = replace(scenario, controller=config)
    if isinstance(trajectory, (str, Mapping)):
        spec = {"type": trajectory} if isinstance(trajectory, str) else dict(trajectory)
        scenario = replace(scenario, file=scenario.file.model_copy(update={"trajectory": spec}))
    return scenario


def compile_program(
    scenario: Scenario,
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    *,
    cached_only: bool = False,
    every_period: bool = False,
    controller_kernel: Any = None,
) -> tuple[Any, str]:
    """The compiled loop of this run as :func:`run_scenario` builds it (after
    ``controller.reset(state)``), or ``(None, reason)`` where a part has no kernel.
    ``cached_only``: :class:`~cablesim.compiled._cache.KernelsNotCached` instead of compiling
    (:mod:`cablesim.warmup` uses this too); ``every_period``: a record row every control period
    (the analytic comparison compares each; the runner logs the file's rate);
    ``controller_kernel``: the registry entry's kernel builder of a controller it built."""
    import mujoco

    from cablesim.compiled.program import compile_run

    return compile_run(
        robot,
        state,
        trajectory,
        controller,
        n_periods=scenario.n_periods,
        steps_per_period=scenario.steps_per_period,
        record_every=1 if every_period else scenario.record_every,
        period=scenario.period,
        z0=float(state.position[2]),
        bad_warnings=[int(getattr(mujoco.mjtWarning, w)) for w in _BAD_STATE_WARNINGS],
        cached_only=cached_only,
        controller_kernel=controller_kernel,
    )


def compile_loop(
    scenario: Scenario,
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    plant: Any = None,
    plant_controller: Any = None,
    *,
    cached_only: bool = False,
    controller_kernel: Any = None,
) -> tuple[Any, Any, str]:
    """(compiled loop, compiled analytic comparison or ``None``, reason): :func:`compile_program`
    and, with an analytic ``plant`` and its controller, the comparison beside it
    (:mod:`cablesim.compiled.compare`); ``(None, None, reason)`` where a part has no kernel."""
    if plant is not None:
        from cablesim.compiled.compare import comparison_unsupported

        why = comparison_unsupported(robot, plant)
        if why:  # before anything is compiled for nothing
            return None, None, f"the analytic comparison runs beside the loop: {why}"
    controller.reset(state)
    program, why = compile_program(
        scenario,
        robot,
        state,
        trajectory,
        controller,
        cached_only=cached_only,
        every_period=plant is not None,
        controller_kernel=controller_kernel,
    )
    if program is None or plant is None:
        return program, None, why
    from cablesim.compiled.compare import compile_comparison

    plant_controller.reset(plant.state())
    comparison, why = compile_comparison(program, plant, plant_controller, cached_only=cached_only)
    if comparison is None:
        return None, None, f"the analytic comparison runs beside the loop: {why}"
    return program, comparison, ""


def run_scenario(
    scenario: Scenario | str | os.PathLike[str],
    out_dir: str | os.PathLike[str] = "out",
    quiet: bool = False,
    duration: float | None = None,
    compare: bool = False,
    progress: Callable[[int, int], None] | None = None,
    video: str | os.PathLike[str] | bool | None = None,
    engine: str = "auto",
    live: Any = None,
    strict: bool = False,
    controller: Any = None,
    trajectory: Any = None,
    quick_start: bool = False,
) -> RunResult:
    """Run ``scenario`` and log it to ``out_dir/<scenario stem>.mcap``.

    Args:
        scenario: a validated :class:`~cablesim.scenario.Scenario` or a scenario file.
        out_dir: output folder (created if missing).
        quiet: no progress bar and no summary on the terminal.
        duration: run this long [s] instead (a positive multiple of the control period).
        compare: also run the analytic plant under the same controller (as ``[compare] enabled``).
        progress: called as ``progress(periods_done, periods_total)`` during the run.
        video: render an H.264 video while running: a path, or ``True`` for ``<log>.mp4``
            (as ``[render] enabled``; size, fps and camera from ``[render]``).
        engine: ``"auto"`` runs the compiled loop (:mod:`cablesim.compiled`) where every part of
            the run has a kernel and no analytic comparison or live video runs beside it, else
            the Python loop; ``"python"`` always the Python loop; ``"compiled"`` the compiled
            loop or :class:`EngineUnavailable` with the reason.
        live: a :class:`cablesim.live.LivePublisher`: publishes the records as they are logged
            and paces the loop to its rate (its ``attach`` and ``paced``); ``None`` costs nothing.
        strict: the pre-flight check's warnings (:mod:`cablesim.checks.preflight`) are errors:
            :class:`~cablesim.checks.PreflightFailed` before anything is written.
        controller: instead of the scenario's ``[controller]``: a controller object (a
            :class:`~cablesim.control.Controller`; its command kind is checked against the
            robot's drive) or the name of a registered controller (built from the file's table
            when the file names it too, else from its config model's defaults).
        trajectory: instead of the scenario's ``[trajectory]``: a trajectory object (anything
            with ``evaluate(t)``), a ``[trajectory]`` table as a dict, or a registered name.
        quick_start: with ``engine="auto"``, where the compiled loop's machine code is not in
            numba's cache yet and the Python loop is quicker than compiling it
            (:func:`cablesim.warmup.python_loop_is_quicker`), run the Python loop and start a
            detached process that compiles the kernels for the next run
            (:func:`cablesim.warmup.start_background_compile`). The command line does this.

    Returns:
        the outcome; divergence and signals are outcomes, not exceptions.

    Raises:
        ScenarioError: invalid scenario or duration (nothing has run).
        OutputNotWritable: the output folder cannot be written (nothing has run).
        RobotNotFound, ModelError: the robot cannot be built as the scenario asks.
        ControllerUnavailable: the controller's module is missing.
        EngineUnavailable: ``engine="compiled"`` and the run has a part without a kernel.
        PreflightFailed: ``strict`` and the pre-flight check found problems.
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if duration is not None:
        scenario = scenario.with_duration(duration)
    path = output_path(scenario, out_dir)
    replaces_log = check_writable(path)
    if video or (video is None and scenario.file.render.enabled):
        _check_video(path.with_suffix(".mp4") if video is None or video is True else Path(video))

    import mujoco
    import numpy as np

    from cablesim.control.registry import build_controller
    from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC, Recorder
    from cablesim.recording.schema import state_record

    given_controller = None if controller is None or isinstance(controller, str) else controller
    if controller is not None or trajectory is not None:
        scenario = _with_plugins(scenario, controller, trajectory)
    robot, state, trajectory, controller = prepare_run(scenario, given_controller, trajectory)
    preflight = _preflight(scenario, robot, state, trajectory)
    if strict and preflight.issues:
        from cablesim.checks.preflight import PreflightFailed

        raise PreflightFailed(
            "pre-flight check failed (--strict):\n" + "\n".join(preflight.warnings)
        )
    from cablesim.checks.equilibrium import outcome_of
    from cablesim.diagnostics import RunDiagnostics

    initial_outcome = outcome_of(robot)
    diagnostics = RunDiagnostics(robot, scenario.period * scenario.record_every)

    compare = compare or scenario.file.compare.enabled
    plant, plant_controller, compare_note = None, None, ""
    if compare:
        plant, plant_controller, compare_note = _make_plant(build_controller, scenario, robot)
        if given_controller is not None and plant is not None:
            # the plant's controller of its own: controllers may keep state between periods
            plant_controller = _check_controller(copy.deepcopy(given_controller), scenario, robot)
    log_analytic = plant is not None and scenario.file.recording.analytic

    channels = [STATE_TOPIC] + ([ANALYTIC_TOPIC] if log_analytic else [])
    bounds = _tension_bounds(scenario, robot)
    scene = None
    extra_channels = {}
    if scenario.file.recording.scene:
        from cablesim.recording.foxglove import (
            SCENE_SCHEMA_NAME,
            SCENE_TOPIC,
            SceneTopic,
            scene_geometry_from_robot,
        )

        top = (
            max(1.0, 2.0 * float(np.max(state.tension)))
            if np.isfinite(state.tension).all()
            else 1.0
        )
        scene = SceneTopic(
            scene_geometry_from_robot(robot),
            tension_range=bounds or (0.0, top),
            rate_hz=_SCENE_RATE_HZ,
        )
        extra_channels[SCENE_TOPIC] = (SCENE_SCHEMA_NAME, scene.schema_bytes)
    render = scenario.file.render
    live_video = bool(video or (video is None and render.enabled))
    bad_state = [getattr(mujoco.mjtWarning, w) for w in _BAD_STATE_WARNINGS]
    bad_index = [int(w) for w in bad_state]
    # The compiled loop is built (or its machine code loaded) before the log is created: once
    # the file exists, the simulation is running.
    program, why_python = None, "asked for" if engine == "python" else ""
    background_pid = None  # the process compiling the kernels for the next run
    comparison = None  # the analytic comparison in compiled code
    if engine != "python":
        if live_video:
            why_python = "the analytic comparison or live video runs beside the loop"
        else:
            from cablesim.compiled._cache import KernelsNotCached
            from cablesim.plugins import controllers
            from cablesim.warmup import (
                python_loop_is_quicker,
                python_loop_seconds,
                start_background_compile,
            )

            # a controller the registry built: its entry's kernel; an object: the entry of its
            # class (looked up by compile_run)
            controller_kernel = (
                controllers.get(scenario.controller.type).kernel_builder
                if given_controller is None
                else None
            )

            loop = (scenario, robot, state, trajectory, controller, plant, plant_controller)
            try:
                try:
                    # what the cache holds first: a warm run never compiles
                    program, comparison, why_python = compile_loop(
                        *loop, cached_only=True, controller_kernel=controller_kernel
                    )
                except KernelsNotCached:
                    if (
                        engine == "auto"
                        and quick_start
                        and python_loop_is_quicker(scenario.n_periods, plant is not None)
                    ):
                        why_python = (
                            "the compiled loop is not compiled yet, and this run is quicker "
                            "in the Python loop than compiling it"
                        )
                        compiler = start_background_compile(
                            scenario,
                            plant is not None,
                            defer=python_loop_seconds(scenario.n_periods, plant is not None) + 2.0,
                        )
                        if compiler is not None:
                            background_pid = compiler.pid
                            why_python += "; compiling it in the background for the next run"
                    else:
                        with _Status(
                            "compiling the compiled control loop (once per controller and "
                            "robot, then loaded from the cache; `cablesim warmup` does it "
                            "ahead)",
                            quiet,
                        ):
                            program, comparison, why_python = compile_loop(
                                *loop, controller_kernel=controller_kernel
                            )
            except Exception as err:
                # whatever the compiler stumbles on, the Python loop runs the scenario
                why_python = f"compiling the loop failed: {type(err).__name__}: {err}"
        if program is None and engine == "compiled":
            raise EngineUnavailable(f"no compiled loop for this run: {why_python}")
    engine_used = "compiled" if program is not None else f"python ({why_python})"

    recorder = Recorder(
        path,
        metadata={
            **_metadata(scenario, robot, engine_used, _controller_name(given_controller)),
            **preflight.metadata(),
            "initial_state": initial_outcome.message if initial_outcome else "as given",
        },
        attachments={
            "scenario.toml": ("application/toml", scenario.text.encode("utf-8")),
            "model.xml": ("application/xml", robot.to_xml().encode("utf-8")),
        },
        channels=channels,
        n_cables=robot.n_cables,
        background=_RECORDER_MODE,
        extra_channels=extra_channels,
    )

    recorder_video = None
    if live_video:
        from cablesim.rendering import VideoRecorder

        video_path = (
            path.with_suffix(".mp4") if video is None or isinstance(video, bool) else Path(video)
        )
        recorder_video = VideoRecorder(
            robot,
            video_path,
            camera=render.camera or "iso",
            width=render.width,
            height=render.height,
            fps=render.fps,
            duration=scenario.n_periods * scenario.period,
            tension_range=bounds,
        )

    task = robot.task
    z0 = float(state.position[2])
    winch = robot.drive != "force"
    period, nsub, n = scenario.period, scenario.steps_per_period, scenario.n_periods
    stride = scenario.record_every
    stats = _Stats()
    deviation = dict.fromkeys(COMPARE_FIELDS, 0.0) if plant is not None else None
    warnings0 = [int(robot.data.warning[w].number) for w in bad_index]

    def record(
        topic: str, t: float, s: RobotState, out: Any, ref: Any, ref_pos: np.ndarray
    ) -> None:
        fields = state_record(
            s,
            reference_position=ref_pos,
            reference_orientation=np.asarray(ref.orientation, dtype=float),
            tension_command=np.asarray(out.tension_command, dtype=float),
            solver_status=str(out.solver_status),
            motor_torque=np.asarray(out.command, dtype=float) if winch else None,
            task_reference=np.asarray(ref.task_position(task), dtype=float),
        )
        if s.passive_joint_angle.size:
            fields["passive_joint_velocity"] = s.passive_joint_velocity
        recorder.record(topic, t, fields)
        if topic == STATE_TOPIC:
            applied = out.command if winch else out.tension_command
            diagnostics.add_record(t, s.position, s.orientation, s.tension, applied)
        if scene is not None and topic == STATE_TOPIC:
            update = scene.poll(t, s.position, s.orientation, s.tension)
            if update is not None:
                recorder.record_raw(SCENE_TOPIC, *update)

    need_tension = deviation is not None or recorder_video is not None
    stop = _Stop()
    if live is not None:  # the same records on a Foxglove server, the loop paced to its rate
        recorder = live.attach(
            recorder, channels=channels, extra_channels=extra_channels, n_cables=robot.n_cables
        )
        progress = live.paced(progress, period, stop)
    status, message = "completed", ""
    wall0 = time.perf_counter()
    bar = None if quiet else _ProgressBar(n, scenario.name)
    out = None
    out_a = None
    k = 0
    try:
        with _signals(stop):
            controller.reset(state)
            state_a = plant.state() if plant is not None else None
            if plant_controller is not None and state_a is not None:
                plant_controller.reset(state_a)
            for k in range(n + 1) if program is None else ():
                if stop.signum is not None:
                    status = "interrupted"
                    name = signal.Signals(stop.signum).name
                    message = f"{name} at t = {k * period:.6g} s (step {k} of {n})"
                    break
                t = k * period
                ref, ref_pos = _reference(trajectory, t, task, z0)
                if recorder_video is not None:
                    recorder_video.capture(t, tensions=state.tension, reference_position=ref_pos)
                if deviation is not None and state_a is not None:
                    _accumulate(deviation, state, state_a)
                if k == n:  # the final state, under the last command still held
                    if out is not None:
                        record(STATE_TOPIC, t, state, out, ref, ref_pos)
                        if log_analytic and state_a is not None and out_a is not None:
                            record(ANALYTIC_TOPIC, t, state_a, out_a, ref, ref_pos)
                    break
                out = controller.compute(t, state, ref)
                command = np.asarray(out.command, dtype=float)
                if not np.all(np.isfinite(command)):
                    status = "diverged"
                    message = f"the controller returned a non-finite command at step {k}"
                    message += f" (t = {t:.6g} s): {command.tolist()}"
                    break
                try:
                    robot.step(command, nsub)
                except SimulationDiverged:
                    if k % stride == 0:  # the state at t is still sound: keep it in the log
                        if np.isnan(state.tension).all():
                            # pulley tensions left out of the snapshot (see below): those the
                            # command produced at t, as every other record logs
                            state = copy.copy(state)
                            state.tension = robot.applied_tensions.copy()
                        record(STATE_TOPIC, t, state, out, ref, ref_pos)
                    raise
                # a shallow copy with the applied tensions (what dataclasses.replace gives, at a
                # fraction of its cost); the state the controller saw stays untouched
                logged = copy.copy(state)
                logged.tension = robot.applied_tensions.copy()
                if k % stride == 0:
                    record(STATE_TOPIC, t, logged, out, ref, ref_pos)
                _update(stats, logged, ref, ref_pos, command if winch else None, out)
                warning_stats = robot.data.warning
                warnings = [int(warning_stats[w].number) for w in bad_index]
                if warnings != warnings0:
                    kinds = [
                        w.name[7:].lower()
                        for w, a, b in zip(bad_state, warnings, warnings0, strict=True)
                        if a != b
                    ]
                    status = "diverged"
                    message = (
                        f"MuJoCo warning {', '.join(kinds)} during step {k} "
                        f"(t = {t:.6g} s .. {t + period:.6g} s): the simulation is unstable"
                    )
                    break
                if plant is not None and plant_controller is not None and state_a is not None:
                    out_a = plant_controller.compute(t, state_a, ref)
                    if log_analytic and k % stride == 0:
                        record(ANALYTIC_TOPIC, t, state_a, out_a, ref, ref_pos)
                    plant.advance(np.asarray(out_a.command, dtype=float), period)
                    state_a = plant.state()
                # the loop logs robot.applied_tensions; the state's own tensions (for pulleys an
                # extra acceleration stage) are read only by the final record, the analytic
                # comparison and the video
                state = robot.state(tension=need_tension or k + 1 == n)
                if bar is not None and (k % max(1, n // _PROGRESS_UPDATES) == 0):
                    bar.update(k + 1)
                if progress is not None:
                    progress(k + 1, n)
            if program is not None:
                status, message, k = _run_compiled(
                    program,
                    stop,
                    recorder,
                    scene,
                    stats,
                    bar,
                    progress,
                    comparison,
                    deviation,
                    log_analytic,
                    stride,
                    diagnostics,
                )
    except CablesimError as err:
        status = "diverged" if isinstance(err, SimulationDiverged) else "failed"
        message = f"step {k} (t = {k * period:.6g} s): {type(err).__name__}: {err}"
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
        # numbers the controller cannot work with (a reference 1e300 m away makes its wrench
        # non-finite): a clean stop naming the step, with the log finalised up to it
        status = "failed"
        message = (
            f"step {k} (t = {k * period:.6g} s): the controller failed: {type(err).__name__}: {err}"
        )
    finally:
        try:
            recorder.add_metadata(RUN_METADATA_NAME, _run_counts(status, stats, program, out))
            recorder.add_metadata("cablesim.diagnostics", diagnostics.metadata())
        finally:
            recorder.close()
        video_file = recorder_video.close().path if recorder_video is not None else None
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0

    periods = stats.periods
    simulated = periods * period
    summary: dict[str, Any] = {
        "status": status,
        "scenario_file": str(scenario.path) if scenario.path is not None else None,
        "task": robot.task,
        "simulated_time_s": simulated,
        "control_steps": periods,
        "physics_steps": periods * nsub,
        "wall_time_s": wall,
        "real_time_factor": simulated / wall if wall > 0 else math.inf,
        "max_position_error_m": stats.position_error,
        "max_orientation_error_rad": stats.orientation_error,
        "min_tension_n": stats.tension_min if periods else math.nan,
        "max_tension_n": stats.tension_max if periods else math.nan,
        "max_motor_torque_nm": stats.torque_max if winch else None,
        "infeasible_tension_steps": stats.infeasible,
        "infeasible_final_record": _final_record_flagged(status, program, out),
        "mujoco_warnings": robot.warning_counts(),
        "records": recorder.message_count,
        "path": str(path),
        "replaced_log": replaces_log,
        "engine": engine_used,
        "preflight": preflight.summary(),
        "diagnostics": diagnostics.summary(),
        "diagnostic_warnings": diagnostics.warnings(),
        "initial_state": initial_outcome.message if initial_outcome else "as given",
    }
    if video_file is not None:
        summary["video"] = str(video_file)
    if live is not None:
        summary["live"] = live.address
    if background_pid is not None:
        summary["background_compile_pid"] = background_pid
    exit_code = EXIT_DONE
    if status == "interrupted" and stop.signum is not None:
        exit_code = 128 + stop.signum
    elif status != "completed":
        exit_code = EXIT_FAILED
    if compare_note:
        summary["comparison"] = compare_note
    if deviation is not None:
        summary["comparison"] = {k: v for k, v in deviation.items() if not math.isnan(v)}
        failed = {
            key: (deviation.get(key, math.nan), tol)
            for key, tol in scenario.file.compare.tolerances.items()
            if not deviation.get(key, math.nan) <= tol
        }
        if failed and status == "completed":
            status, exit_code = "failed", EXIT_FAILED
            summary["status"] = status
            message = "the analytic plant deviates beyond tolerance: " + ", ".join(
                f"{key} {dev:.3g} > {tol:.3g}" for key, (dev, tol) in failed.items()
            )
    if message:
        summary["message"] = message
    result = RunResult(status, exit_code, path, message, summary, deviation)
    if not quiet:
        _print_summary(result)
    return result


class _BlockWriter:
    """Turns the compiled loop's record blocks into log messages on a thread of its own, while
    the loop (which runs without the interpreter lock) steps the next block.

    Blocks are written in the order given; a full queue makes :meth:`put` wait, so a writer
    that cannot keep up slows the loop instead of filling the memory. An error while writing
    stops the thread and is raised by the next :meth:`put` or by :meth:`close`.
    """

    _QUEUED_BLOCKS = 16

    def __init__(self, program: Any, recorder: Any, scene: Any, diagnostics: Any = None) -> None:
        import queue

        from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC

        self._program, self._recorder, self._scene = program, recorder, scene
        self._diagnostics = diagnostics
        self._topic = STATE_TOPIC
        self._analytic_topic = ANALYTIC_TOPIC
        self._queue: queue.Queue[Any] = queue.Queue(self._QUEUED_BLOCKS)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="cablesim-blocks", daemon=True)
        self._thread.start()

    def put(self, block: Any, analytic: Any = None) -> None:
        """Queue the record rows ``block``; ``analytic``: the analytic plant's rows of the same
        periods (logged after each MuJoCo record, as the Python loop logs them)."""
        self._raise()
        if block.shape[0]:
            self._queue.put(block if analytic is None else (block, analytic))

    def close(self) -> None:
        """Write every block queued, then stop the thread."""
        self._queue.put(None)
        self._thread.join()
        self._raise()

    def _raise(self) -> None:
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def _run(self) -> None:
        program, recorder, scene, topic = self._program, self._recorder, self._scene, self._topic
        while True:
            block = self._queue.get()
            if block is None:
                return
            if self._error is not None:
                continue  # drain after a failure: the loop must not wait on a full queue
            try:
                analytic: list[tuple[float, bytes]] = []
                if isinstance(block, tuple):
                    block, rows = block
                    analytic = program.payloads(rows)
                for i, (row, (t, payload)) in enumerate(
                    zip(block, program.payloads(block), strict=True)
                ):
                    recorder.record_json(topic, t, payload)
                    if scene is not None and scene.due(t):
                        a = program.row_arrays(row)
                        update = scene.poll(t, a["position"], a["orientation"], a["tension"])
                        if update is not None:
                            recorder.record_raw(scene.topic, *update)
                    if i < len(analytic):
                        recorder.record_json(self._analytic_topic, *analytic[i])
                if self._diagnostics is not None:
                    self._diagnostics.add_compiled_rows(program, block)
            except BaseException as err:  # re-raised in the loop's thread
                self._error = err


def _run_compiled(
    program: Any,
    stop: _Stop,
    recorder: Any,
    scene: Any,
    stats: _Stats,
    bar: _ProgressBar | None,
    progress: Callable[[int, int], None] | None,
    comparison: Any = None,
    deviation: dict[str, float] | None = None,
    log_analytic: bool = False,
    stride: int = 1,
    diagnostics: Any = None,
) -> tuple[str, str, int]:
    """The control loop in compiled blocks (:mod:`cablesim.compiled`): the records (on a writer
    thread), signals and progress between blocks; (status, message, the period it ended at).

    ``comparison``: the analytic plant in compiled code (:mod:`cablesim.compiled.compare`), run
    over each block's periods after it; the loop then writes a row every period, and the
    records of every ``stride``-th one (and the final state's) are logged. Its deviations go to
    ``deviation``; where the run stops early, the periods before the stop are compared."""
    import mujoco

    from cablesim.compiled.loop import (
        LOOP_COMPLETED,
        LOOP_CONTROLLER_ERROR,
        LOOP_DIVERGED,
        LOOP_NONFINITE_COMMAND,
        LOOP_RUNNING,
        LOOP_WARNING,
    )

    n, period = program.n_periods, program.period
    robot = program.robot
    status, message, k = "completed", "", 0
    writer = _BlockWriter(program, recorder, scene, diagnostics)
    tracker = None
    if comparison is not None:
        from cablesim.compiled.compare import Deviation

        tracker = Deviation(program, tuple(deviation or ()), comparison.program.state.tension)
    try:
        while True:
            if stop.signum is not None:
                signame = signal.Signals(stop.signum).name
                status = "interrupted"
                message = f"{signame} at t = {k * period:.6g} s (step {k} of {n})"
                break
            code, k_end, rows, detail = program.run_block(k)
            if comparison is None:
                writer.put(program.take(rows))
            else:
                block = program.take(rows)
                plant_end = n + 1 if code == LOOP_COMPLETED else k_end
                p_code, p_k, p_rows, p_detail = comparison.run_block(k, plant_end)
                analytic = comparison.take(p_rows)
                if tracker is not None:
                    tracker.update(block, analytic, final=p_code == 1)
                if p_code not in (0, 1):  # the plant stopped: MuJoCo's records up to there
                    block = block[: p_k - k + 1]
                kept = [i for i in range(block.shape[0]) if (k + i) % stride == 0 or k + i == n]
                writer.put(
                    block[kept], analytic[[i for i in kept if i < p_rows]] if log_analytic else None
                )
                if p_code not in (0, 1):
                    k = p_k
                    if p_code == 2:
                        status = "failed"
                        errors = comparison.controller.errors
                        message = (
                            f"step {k} (t = {k * period:.6g} s): analytic plant's controller: "
                        )
                        message += errors.get(p_detail, f"controller error code {p_detail}")
                    else:
                        status = "diverged"
                        message = (
                            f"step {k} (t = {k * period:.6g} s): SimulationDiverged: analytic "
                            "model integration failed: the step size fell below the spacing "
                            "of floating-point numbers"
                        )
                    break
            done = min(k_end, n)
            if bar is not None:
                bar.update(done)
            if progress is not None and done > k:
                progress(done, n)
            t = k_end * period
            k = k_end
            if code == LOOP_RUNNING:
                continue
            if code == LOOP_COMPLETED:
                break
            status = "diverged"
            if code == LOOP_CONTROLLER_ERROR:
                status = "failed"
                reason = program.controller.errors.get(detail, f"controller error code {detail}")
                message = f"step {k} (t = {t:.6g} s): {reason}"
            elif code == LOOP_NONFINITE_COMMAND:
                message = f"the controller returned a non-finite command at step {k}"
                message += f" (t = {t:.6g} s): {program.output.command.tolist()}"
            elif code == LOOP_DIVERGED:
                message = (
                    f"step {k} (t = {t:.6g} s): SimulationDiverged: {robot.name}: non-finite "
                    f"state at t = {robot.data.time:.6f} s"
                )
            elif code == LOOP_WARNING:
                kind = mujoco.mjtWarning(int(program.bad_warnings[detail])).name[7:].lower()
                message = (
                    f"MuJoCo warning {kind} during step {k} "
                    f"(t = {t:.6g} s .. {t + period:.6g} s): the simulation is unstable"
                )
            break
    finally:
        writer.close()
    if comparison is not None and tracker is not None and deviation is not None:
        deviation.update(tracker.values)
        comparison.sync()
    s = program.stats
    stats.position_error, stats.orientation_error = float(s[0]), float(s[1])
    stats.tension_min, stats.tension_max, stats.torque_max = float(s[2]), float(s[3]), float(s[4])
    stats.infeasible, stats.periods = int(s[5]), int(s[6])
    # the Python robot's view of what the loop did
    robot.applied_tensions = program.applied.copy()
    robot._fresh, robot._acc_fresh = True, False
    return status, message, k


def _make_controller(build: Callable[..., Any], scenario: Scenario, robot: Robot) -> Any:
    try:
        controller = build(scenario.controller.type, scenario.controller_config, robot)
    except (ValueError, TypeError) as err:
        # the controller rejected a value the schema let through: report it at [controller]
        where = ("controller",)
        raise ScenarioError(
            [
                ScenarioIssue(
                    str(scenario.path or "<scenario>"),
                    scenario.locator.line(where),
                    "controller",
                    str(err),
                )
            ]
        ) from None
    return _check_controller(controller, scenario, robot)


def _controller_name(controller: Any) -> str | None:
    """The registered name of a controller object's class, else its class name (None: none)."""
    if controller is None:
        return None
    from cablesim.plugins import controllers

    entry = controllers.entry_for(controller)
    return entry.name if entry is not None else type(controller).__name__


def _check_controller(controller: Any, scenario: Scenario, robot: Robot) -> Any:
    """``controller``, told the control period, once its command kind suits the robot's drive.

    Raises:
        CablesimError: it commands torques to force-controlled cables, or tensions to winches.
    """
    if not callable(getattr(controller, "compute", None)):
        raise CablesimError(
            f"a controller needs compute(t, state, reference); got {type(controller).__name__}"
        )
    if hasattr(controller, "period"):
        # controllers that predict over the hold interval need the control period, not the
        # physics timestep they assume by default
        controller.period = scenario.period
    want = _input_kind(robot)
    if getattr(controller, "input_kind", want) != want:
        name = getattr(scenario.controller, "type", type(controller).__name__)
        raise CablesimError(
            f"controller {name} commands {controller.input_kind}, but "
            f"{robot.name}'s {robot.drive} drive takes {want}"
        )
    return controller


def _make_plant(
    build: Callable[..., Any], scenario: Scenario, robot: Robot
) -> tuple[Any, Any, str]:
    """(analytic plant, its own controller, note); the note says why the comparison is skipped."""
    try:
        from cablesim.plants import analytic_plant
    except ImportError as err:
        return None, None, f"skipped: no analytic plants (cablesim.plants: {err})"
    try:
        plant = analytic_plant(robot)
    except (CablesimError, KeyError) as err:
        return None, None, f"skipped: {err}"
    # a controller of its own: controllers may keep state (filters, previous commands)
    return plant, _make_controller(build, scenario, robot), ""


def _accumulate(deviation: dict[str, float], a: RobotState, b: RobotState) -> None:
    import numpy as np

    for key in COMPARE_FIELDS:
        x, y = getattr(a, key), getattr(b, key)
        if key == "orientation":
            d = _quat_angle(x, y)
        elif np.shape(x) != np.shape(y) or np.size(x) == 0:
            deviation[key] = math.nan
            continue
        else:
            d = float(np.max(np.abs(np.asarray(x) - np.asarray(y))))
        if not math.isnan(deviation[key]):
            deviation[key] = max(deviation[key], d) if math.isfinite(d) else math.inf


def _update(
    stats: _Stats, s: RobotState, ref: Any, ref_pos: np.ndarray, torque: Any, out: Any
) -> None:
    import numpy as np

    stats.periods += 1
    d = s.position - ref_pos
    stats.position_error = max(stats.position_error, math.sqrt(d.dot(d)))  # = np.linalg.norm(d)
    stats.orientation_error = max(
        stats.orientation_error, _quat_angle(s.orientation, np.asarray(ref.orientation))
    )
    tension = s.tension
    if tension.size:
        stats.tension_min = min(stats.tension_min, float(tension.min()))
        stats.tension_max = max(stats.tension_max, float(tension.max()))
    if torque is not None and np.size(torque):
        stats.torque_max = max(stats.torque_max, float(np.max(np.abs(torque))))
    if not getattr(out, "feasible", True):
        stats.infeasible += 1


# --------------------------------------------------------------------------------- terminal
class _Status:
    """A rich spinner with a message on stderr while a block runs (nothing when ``quiet``)."""

    def __init__(self, message: str, quiet: bool) -> None:
        self._message, self._quiet = message, quiet
        self._status: Any = None

    def __enter__(self) -> _Status:
        if not self._quiet:
            from rich.console import Console

            self._status = Console(stderr=True).status(self._message)
            self._status.start()
        return self

    def __exit__(self, *exc: object) -> None:
        if self._status is not None:
            self._status.stop()


class _ProgressBar:
    """A rich progress bar on stderr."""

    def __init__(self, total: int, name: str) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        self._progress = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total} periods"),
            TimeRemainingColumn(),
            console=Console(stderr=True),
            transient=True,
        )
        self._progress.start()
        self._task = self._progress.add_task(name, total=total)

    def update(self, done: int) -> None:
        self._progress.update(self._task, completed=done)

    def close(self) -> None:
        self._progress.stop()


#: tensions within this of zero [N] are shown as 0 in the summary table: the tension solvers'
#: accepted bound violation (``cablesim.control.tension_solution.BOUND_TOL``); rigid pulleys at
#: t_min = 0 report -1.8e-13 N from the rounding of T = tau/r + a L'' + b L'
TENSION_ZERO_TOL = 1e-6
#: tasks whose platform rotates: only their summary shows the orientation error
_ROTATING_TASKS = ("planar", "spatial")


def _tension_text(value: Any) -> Any:
    if isinstance(value, float) and math.isfinite(value) and abs(value) <= TENSION_ZERO_TOL:
        return 0.0
    return value


def _print_summary(result: RunResult) -> None:
    import sys

    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    s = result.summary
    table = Table(title=f"{Path(result.path).name}: {result.status}", show_header=False)
    table.add_column("quantity", no_wrap=True)
    # long values (the log's path) wrap onto more lines instead of being cut with an ellipsis
    table.add_column("value", justify="right", overflow="fold")

    def row(name: str, value: Any, fmt: str = ".6g") -> None:
        if value is None:
            return
        text = format(value, fmt) if isinstance(value, float) else str(value)
        table.add_row(escape(name), escape(text))

    row("simulated time [s]", s["simulated_time_s"])
    row("control steps", s["control_steps"])
    row("physics steps", s["physics_steps"])
    row("wall time [s]", s["wall_time_s"], ".3f")
    row("real-time factor", s["real_time_factor"], ".3g")
    row("control loop", s.get("engine"))
    row("max position error [m]", s["max_position_error_m"], ".3e")
    if s.get("task", "spatial") in _ROTATING_TASKS:
        row("max orientation error [rad]", s["max_orientation_error_rad"], ".3e")
    row("min tension [N]", _tension_text(s["min_tension_n"]))
    row("max tension [N]", _tension_text(s["max_tension_n"]))
    row("max |motor torque| [N·m]", s["max_motor_torque_nm"])
    infeasible = s["infeasible_tension_steps"]
    if s.get("infeasible_final_record"):
        # the log's last record is the final state under the last command: flagged with it
        infeasible = f"{infeasible} (the log flags {infeasible + 1}: also the final record)"
    row("infeasible-tension steps", infeasible)
    _diagnostic_rows(row, s)
    warnings = s["mujoco_warnings"]
    row("MuJoCo warnings", ", ".join(f"{k}: {v}" for k, v in warnings.items()) or "none")
    comparison = s.get("comparison")
    if isinstance(comparison, str):
        row("comparison", comparison)
    elif isinstance(comparison, dict):
        for key, value in comparison.items():
            row(f"analytic deviation: {key}", value, ".3e")
    row("log", s["path"])
    if s.get("replaced_log"):
        row("replaced", "the log of an earlier run at the same path")
    row("video", s.get("video"))
    row("live (Foxglove WebSocket)", s.get("live"))
    console = Console()
    if not console.is_terminal:
        # a pipe or a file has no width to fit: keep every row on one line, paths whole
        console = Console(width=_PIPE_WIDTH)
    console.print(table)
    _print_warnings(s)
    if result.message:
        # plain text: no markup, no wrapping inside the file name or the message
        where = s.get("scenario_file")
        prefix = f"{where}: " if where else ""
        print(f"{prefix}{result.status}: {result.message}", file=sys.stderr)


def _diagnostic_rows(row: Callable[..., None], s: dict[str, Any]) -> None:
    """Summary rows of the initial state, the pre-flight check and the run's diagnostics."""
    from cablesim.diagnostics import CONDITIONS

    if "initial_state" in s and s["initial_state"] != "as given":
        row("initial state", "re-solved (see the warning below)")
    pre = s.get("preflight")
    if pre is not None:
        row("pre-flight warnings", len(pre["warnings"]))
    diag = s.get("diagnostics")
    if diag is None:
        return
    for key, (label, _) in CONDITIONS.items():
        c = diag[key]
        if key == "slack" and not diag.get("slack_applies", True):
            row(f"{label} [records]", "– (rigid cables stay taut; 0 N is the lower bound)")
            continue
        if c["records"]:
            row(
                f"{label} [records]",
                f"{c['records']} of {diag['records']}, first at t = {c['first_t_s']:.6g} s",
            )
        else:
            row(f"{label} [records]", 0)


def _print_warnings(s: dict[str, Any]) -> None:
    from rich.console import Console
    from rich.markup import escape

    err = Console(stderr=True)
    if s.get("initial_state", "as given") != "as given":
        err.print(f"[bold]initial state[/bold]: {escape(s['initial_state'])}")
    for line in (s.get("preflight") or {}).get("warnings", []):
        err.print(f"[bold yellow]pre-flight warning[/bold yellow]: {escape(line)}")
    for line in s.get("diagnostic_warnings", []):
        err.print(f"[bold yellow]physics warning[/bold yellow]: {escape(line)}")
