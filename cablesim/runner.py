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
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from importlib import metadata as importlib_metadata
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any, Literal

from cablesim.exceptions import CablesimError, SimulationDiverged
from cablesim.scenario import (
    COMPARE_FIELDS,
    Scenario,
    ScenarioError,
    ScenarioIssue,
    load_scenario,
)

if TYPE_CHECKING:
    import numpy as np

    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__ = [
    "ENGINES",
    "EXIT_DONE",
    "EXIT_FAILED",
    "EngineUnavailable",
    "OutputNotWritable",
    "RunResult",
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
def output_path(scenario: Scenario, out_dir: str | os.PathLike[str]) -> Path:
    """The MCAP file of ``scenario``: ``[recording] path`` (relative to ``out_dir``) or
    ``out_dir/<scenario stem>.mcap``."""
    out = Path(out_dir)
    custom = scenario.file.recording.path
    if custom is None:
        return out / f"{scenario.name}.mcap"
    p = Path(custom).expanduser()
    return p if p.is_absolute() else out / p


def check_writable(path: Path) -> None:
    """Create ``path``'s folder if needed and check that a file can be written there.

    Raises:
        OutputNotWritable: naming the folder and the reason.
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
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".cablesim-write-check-"):
            pass
    except OSError as err:
        raise OutputNotWritable(
            f"the output directory {folder} is not writable: {err.strerror or err}"
        ) from None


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


def _metadata(scenario: Scenario, robot: Robot, engine: str) -> dict[str, str]:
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
        "controller": scenario.controller.type,
        "control_loop": engine,
        **_versions(),
    }
    rev = _git_revision()
    if rev is not None:
        meta["git_revision"] = rev
    return meta


class _Stop:
    """Signal flag: the handler only records the signal; the loop checks it once per period."""

    def __init__(self) -> None:
        self.signum: int | None = None

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        self.signum = signum


@contextmanager
def _signals(stop: _Stop) -> Iterator[None]:
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)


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


def _set_initial_state(robot: Robot, scenario: Scenario) -> None:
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
    tension = dict(scenario.controller_config.get("tension") or {})
    lo, hi = tension.get("t_min"), tension.get("t_max")
    if lo is not None and hi is not None and math.isfinite(hi):
        return float(lo), float(hi)
    if robot.drive == "force":
        ranges = robot.model.actuator_ctrlrange[robot._actuator_ids]
        if robot.model.actuator_ctrllimited[robot._actuator_ids].all():
            return float(ranges[:, 0].min()), float(ranges[:, 1].max())
    return None


def prepare_run(scenario: Scenario) -> tuple[Robot, RobotState, Any, Any]:
    """The scenario's robot in its initial state, that state, the reference trajectory and the
    controller — built the way :func:`run_scenario` builds them (benchmarks use it too).

    Raises:
        ScenarioError: the initial state or a controller value does not suit the robot.
        RobotNotFound, ModelError, ControllerUnavailable: as :func:`run_scenario`.
    """
    from cablesim.control.registry import build_controller
    from cablesim.robot import Robot
    from cablesim.trajectories import trajectory_from_dict

    robot = Robot.load(
        scenario.robot_name if scenario.path is not None else str(scenario.robot_path),
        scenario.overrides,
    )
    _set_initial_state(robot, scenario)
    state = robot.state()
    trajectory = (
        trajectory_from_dict(scenario.file.trajectory)
        if scenario.file.trajectory is not None
        else _hold_at(state, robot.task)
    )
    controller = _make_controller(build_controller, scenario, robot)
    return robot, state, trajectory, controller


def compile_program(
    scenario: Scenario,
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    *,
    cached_only: bool = False,
    every_period: bool = False,
) -> tuple[Any, str]:
    """The compiled loop of this run as :func:`run_scenario` builds it (after
    ``controller.reset(state)``), or ``(None, reason)`` where a part has no kernel.
    ``cached_only``: :class:`~cablesim.compiled._cache.KernelsNotCached` instead of compiling
    (:mod:`cablesim.warmup` uses this too); ``every_period``: a record row every control period
    (the analytic comparison compares each; the runner logs the file's rate)."""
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
    """
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if duration is not None:
        scenario = scenario.with_duration(duration)
    path = output_path(scenario, out_dir)
    check_writable(path)

    import mujoco
    import numpy as np

    from cablesim.control.registry import build_controller
    from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC, Recorder
    from cablesim.recording.schema import state_record

    robot, state, trajectory, controller = prepare_run(scenario)

    compare = compare or scenario.file.compare.enabled
    plant, plant_controller, compare_note = None, None, ""
    if compare:
        plant, plant_controller, compare_note = _make_plant(build_controller, scenario, robot)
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
            from cablesim.warmup import (
                python_loop_is_quicker,
                python_loop_seconds,
                start_background_compile,
            )

            loop = (scenario, robot, state, trajectory, controller, plant, plant_controller)
            try:
                try:
                    # what the cache holds first: a warm run never compiles
                    program, comparison, why_python = compile_loop(*loop, cached_only=True)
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
                            program, comparison, why_python = compile_loop(*loop)
            except Exception as err:
                # whatever the compiler stumbles on, the Python loop runs the scenario
                why_python = f"compiling the loop failed: {type(err).__name__}: {err}"
        if program is None and engine == "compiled":
            raise EngineUnavailable(f"no compiled loop for this run: {why_python}")
    engine_used = "compiled" if program is not None else f"python ({why_python})"

    recorder = Recorder(
        path,
        metadata=_metadata(scenario, robot, engine_used),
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
        if scene is not None and topic == STATE_TOPIC:
            update = scene.poll(t, s.position, s.orientation, s.tension)
            if update is not None:
                recorder.record_raw(SCENE_TOPIC, *update)

    need_tension = deviation is not None or recorder_video is not None
    stop = _Stop()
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
        recorder.close()
        video_file = recorder_video.close().path if recorder_video is not None else None
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - wall0

    periods = stats.periods
    simulated = periods * period
    summary: dict[str, Any] = {
        "status": status,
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
        "mujoco_warnings": robot.warning_counts(),
        "records": recorder.message_count,
        "path": str(path),
        "engine": engine_used,
    }
    if video_file is not None:
        summary["video"] = str(video_file)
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

    def __init__(self, program: Any, recorder: Any, scene: Any) -> None:
        import queue

        from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC

        self._program, self._recorder, self._scene = program, recorder, scene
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
    writer = _BlockWriter(program, recorder, scene)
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
    if hasattr(controller, "period"):
        # controllers that predict over the hold interval need the control period, not the
        # physics timestep they assume by default
        controller.period = scenario.period
    want = _input_kind(robot)
    if getattr(controller, "input_kind", want) != want:
        raise CablesimError(
            f"controller {scenario.controller.type} commands {controller.input_kind}, but "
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
    except CablesimError as err:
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


def _print_summary(result: RunResult) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    s = result.summary
    table = Table(title=f"{Path(result.path).name}: {result.status}", show_header=False)
    table.add_column("quantity")
    table.add_column("value", justify="right")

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
    row("max orientation error [rad]", s["max_orientation_error_rad"], ".3e")
    row("min tension [N]", s["min_tension_n"])
    row("max tension [N]", s["max_tension_n"])
    row("max |motor torque| [N·m]", s["max_motor_torque_nm"])
    row("infeasible-tension steps", s["infeasible_tension_steps"])
    warnings = s["mujoco_warnings"]
    row("MuJoCo warnings", ", ".join(f"{k}: {v}" for k, v in warnings.items()) or "none")
    comparison = s.get("comparison")
    if isinstance(comparison, str):
        row("comparison", comparison)
    elif isinstance(comparison, dict):
        for key, value in comparison.items():
            row(f"analytic deviation: {key}", value, ".3e")
    row("log", s["path"])
    row("video", s.get("video"))
    console = Console()
    console.print(table)
    if result.message:
        Console(stderr=True).print(f"[bold]{result.status}[/bold]: {escape(result.message)}")
