"""Running a scenario: set the run up, pick the control loop, log it, report what it did.

:func:`run_scenario` builds the robot, reference and controller (:mod:`cablesim.runner.setup`),
runs the compiled loop (:mod:`cablesim.runner.compiled_loop`) where every part has a kernel, else
the Python loop (:mod:`cablesim.runner.python_loop`), and prints the summary
(:mod:`cablesim.runner.report`).
"""

from __future__ import annotations

import copy
import math
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal

from cablesim.exceptions import CablesimError, SimulationDiverged
from cablesim.runner.compare import _make_plant
from cablesim.runner.compiled_loop import _run_compiled, compile_loop
from cablesim.runner.metadata import (
    RUN_METADATA_NAME,
    _final_record_flagged,
    _metadata,
    _run_counts,
)
from cablesim.runner.output import _check_video, check_writable, output_path
from cablesim.runner.python_loop import PythonLoop
from cablesim.runner.report import _print_summary, _ProgressBar, _Status
from cablesim.runner.result import EXIT_DONE, EXIT_FAILED, RunResult
from cablesim.runner.setup import (
    _check_controller,
    _controller_name,
    _make_controller,
    _preflight,
    _tension_bounds,
    _with_plugins,
    prepare_run,
)
from cablesim.runner.tracking import _BAD_STATE_WARNINGS, _Stats
from cablesim.scenario import COMPARE_FIELDS, Scenario, load_scenario
from cablesim.signals import StopFlag, catch_signals
from cablesim.stage_timers import stage_timers_off

__all__ = ["ENGINES", "EngineUnavailable", "run_scenario"]

#: the MCAP writer's mode: "thread" keeps the stepping loop free of compression and I/O (measured on
#: 2 cores: 3.5 µs per record in the loop against 9 µs in the foreground; a writer process cost
#: more there because both cores were busy). All modes write the same bytes.
_RECORDER_MODE: Literal["thread"] = "thread"
#: rate of the Foxglove 3-D scene channel [Hz]: smooth playback, ~7 µs per control period
_SCENE_RATE_HZ = 30.0

#: loops :func:`run_scenario` can run (its ``engine`` argument)
ENGINES = ("auto", "compiled", "python")


class EngineUnavailable(CablesimError):
    """``engine="compiled"`` was asked for a run with a part that has no compiled kernel."""


# the signal flag the loops check (one home: cablesim.signals)
_Stop = StopFlag
_signals = catch_signals


@stage_timers_off()  # the steps' clock reads cost a third of a step; nothing here reads them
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

    MuJoCo's stage timers (``data.timer``) are off while it runs and set back after
    (:mod:`cablesim.stage_timers`).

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
            (:func:`cablesim.warmup.python_loop_seconds`), run the Python loop and start a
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

    given_controller = None if controller is None or isinstance(controller, str) else controller
    if controller is not None or trajectory is not None:
        scenario = _with_plugins(scenario, controller, trajectory)
    robot, state, trajectory, controller = prepare_run(scenario, given_controller, trajectory)
    compare = compare or scenario.file.compare.enabled
    plant, plant_controller, compare_note = None, None, ""
    if compare:
        plant, plant_controller, compare_note = _make_plant(build_controller, scenario, robot)
        if given_controller is not None and plant is not None:
            # the plant's controller of its own: controllers may keep state between periods
            plant_controller = _check_controller(copy.deepcopy(given_controller), scenario, robot)
    # a quick start never waits for the pre-flight check's kernel to compile: numba where its
    # machine code is cached, numpy otherwise (the same report; the background compile, or
    # `cablesim warmup`, compiles it)
    quick = engine == "auto" and quick_start
    live_video = bool(video or (video is None and scenario.file.render.enabled))
    method = "cached" if engine == "python" or live_video or quick else "auto"
    preflight = _preflight(scenario, robot, state, trajectory, method)
    if strict and preflight.issues:
        from cablesim.checks.preflight import PreflightFailed

        raise PreflightFailed(
            "pre-flight check failed (--strict):\n" + "\n".join(preflight.warnings)
        )
    from cablesim.checks.equilibrium import outcome_of
    from cablesim.diagnostics import RunDiagnostics

    initial_outcome = outcome_of(robot)
    log_analytic = plant is not None and scenario.file.recording.analytic

    channels = [STATE_TOPIC] + ([ANALYTIC_TOPIC] if log_analytic else [])
    bounds = _tension_bounds(scenario, robot)
    render = scenario.file.render
    bad_state = [getattr(mujoco.mjtWarning, w) for w in _BAD_STATE_WARNINGS]
    bad_index = [int(w) for w in bad_state]
    # The compiled loop is built (or its machine code loaded) before the log is created: once
    # the file exists, the simulation is running.
    program, why_python = None, "asked for" if engine == "python" else ""
    background_pid = None  # the process compiling the kernels for the next run
    compile_after_run = False  # start that process once the run is over
    comparison = None  # the analytic comparison in compiled code
    if engine != "python":
        if live_video:
            why_python = "the analytic comparison or live video runs beside the loop"
        else:
            from cablesim.compiled._cache import KernelsNotCached
            from cablesim.plugins import controllers
            from cablesim.warmup import (
                COMPILE_SECONDS,
                present_slowdown,
                python_loop_estimate,
                start_background_compile,
            )

            # a controller the registry built: its entry's kernel; an object: the entry of its
            # class (looked up by compile_run)
            controller_kernel = (
                controllers.get(scenario.controller_type).kernel_builder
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
                    # whether the Python loop is quicker than compiling: estimated only here,
                    # where it decides something (it times the controller and the plant)
                    python_seconds = (
                        python_loop_estimate(
                            scenario.n_periods,
                            scenario.period,
                            # of the run's kind: a copy of an object (if it copies), else one
                            # the registry builds
                            (lambda: copy.deepcopy(given_controller))
                            if given_controller is not None
                            else (lambda: _make_controller(build_controller, scenario, robot)),
                            state,
                            trajectory,
                            plant,
                        )
                        if quick
                        else math.inf
                    )
                    # (both slowed alike by a busy machine: the present one's time for the
                    # reason and the background compile's start)
                    at_present = python_seconds * present_slowdown()
                    if python_seconds < COMPILE_SECONDS:
                        why_python = (
                            "the compiled loop is not compiled yet, and this run is quicker "
                            f"in the Python loop (~{at_present:.1f} s estimated) than compiling "
                            "it"
                        )
                        # it waits for this process to exit, or for the Python loop's
                        # estimated time (and a margin) where the process outlives the run
                        compiler = start_background_compile(
                            scenario,
                            plant is not None,
                            defer=at_present + 2.0,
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
                        # the pre-flight kernel, wanted by a check beyond its numpy budget,
                        # did not compile on the quick start's way: compiled in the background
                        # once this run is over (started then)
                        compile_after_run = quick and preflight.interference_kernel_missing
            except Exception as err:
                # whatever the compiler stumbles on, the Python loop runs the scenario
                why_python = f"compiling the loop failed: {type(err).__name__}: {err}"
        if program is None and engine == "compiled":
            raise EngineUnavailable(f"no compiled loop for this run: {why_python}")
    engine_used = "compiled" if program is not None else f"python ({why_python})"
    # the Python loop does not wait for the diagnostics' kernels either: numpy where they are not
    # in the cache (they compile with the loop's: `cablesim warmup`, the background compile)
    diagnostics = RunDiagnostics(
        robot, scenario.period * scenario.record_every, "auto" if program is not None else "cached"
    )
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
            # nor does it wait for the scene template's kernels
            method="auto" if program is not None else "cached",
        )
        extra_channels[SCENE_TOPIC] = (SCENE_SCHEMA_NAME, scene.schema_bytes)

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
        encoding=scenario.file.recording.encoding,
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

    winch = robot.drive.input_kind == "motor_torque"  # commands are motor torques
    period, nsub, n = scenario.period, scenario.steps_per_period, scenario.n_periods
    stride = scenario.record_every
    stats = _Stats()
    deviation = dict.fromkeys(COMPARE_FIELDS, 0.0) if plant is not None else None
    warnings0 = [int(robot.data.warning[w].number) for w in bad_index]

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
    k = 0
    try:
        with _signals(stop):
            controller.reset(state)
            state_a = plant.state() if plant is not None else None
            if plant_controller is not None and state_a is not None:
                plant_controller.reset(state_a)
            if program is None:
                python_loop = PythonLoop(
                    scenario,
                    robot,
                    controller,
                    trajectory,
                    state,
                    recorder,
                    diagnostics,
                    stats,
                    bad_state,
                    warnings0,
                    scene=scene,
                    recorder_video=recorder_video,
                    plant=plant,
                    plant_controller=plant_controller,
                    state_a=state_a,
                    deviation=deviation,
                    log_analytic=log_analytic,
                )
                try:
                    status, message = python_loop.run(stop, bar, progress)
                finally:
                    k, out = python_loop.k, python_loop.out
            else:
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
    if compile_after_run:
        # started once the run is over, not deferred by an estimate of its length (the Python
        # loop's estimate says nothing of the compiled loop's): the compile takes no core from
        # the run, and a process that outlives the run (a notebook) does not hold it back
        from cablesim.warmup import start_background_compile

        compiler = start_background_compile(scenario, plant is not None)
        background_pid = None if compiler is None else compiler.pid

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
        # the error at the last record and the settling time (cablesim.settling)
        **diagnostics.settling(),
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
