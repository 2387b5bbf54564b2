"""The control loop in Python: one control period at a time, with the analytic plant and the
live video beside it.

Each period: state → reference → controller → ``robot.step(command, steps_per_period)``
(zero-order hold) → record (the order :mod:`cablesim.runner` describes). The loop stops at a
signal, a non-finite command, a MuJoCo bad-state warning, or the end of the run, where it records
the final state under the last command still held.
"""

from __future__ import annotations

import copy
import signal
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from cablesim.exceptions import SimulationDiverged
from cablesim.runner.compare import _accumulate
from cablesim.runner.report import _PROGRESS_UPDATES, _ProgressBar
from cablesim.runner.tracking import _reference, _Stats, _update
from cablesim.signals import StopFlag

if TYPE_CHECKING:
    import numpy as np

    from cablesim.robot import Robot
    from cablesim.scenario import Scenario
    from cablesim.state import RobotState

__all__ = ["PythonLoop"]


@dataclass
class PythonLoop:
    """The Python control loop of one prepared run.

    :meth:`run` leaves the period it stopped at in :attr:`k` and the controller's last output in
    :attr:`out`, also where it raises (the runner names the step in its message).
    """

    scenario: Scenario
    robot: Robot
    controller: Any
    trajectory: Any
    state: RobotState
    """the state at t = 0 (the controller has been reset with it)"""
    recorder: Any
    diagnostics: Any
    stats: _Stats
    bad_state: list[Any]
    """the MuJoCo warnings (``mujoco.mjtWarning``) that end the run"""
    warnings0: list[int]
    """their counts before the run"""
    scene: Any = None
    recorder_video: Any = None
    plant: Any = None
    """the analytic plant (:mod:`cablesim.plants`) run beside MuJoCo, or ``None``"""
    plant_controller: Any = None
    state_a: Any = None
    """the analytic plant's state at t = 0"""
    deviation: dict[str, float] | None = None
    """largest deviation per record field between MuJoCo and the plant, updated in place"""
    log_analytic: bool = False
    k: int = 0
    """the control period the loop is at (where it stopped)"""
    out: Any = None
    """the controller's last output"""

    def run(
        self,
        stop: StopFlag,
        bar: _ProgressBar | None,
        progress: Callable[[int, int], None] | None,
    ) -> tuple[str, str]:
        """Step the run to its end or to the first stop; (status, message)."""
        import numpy as np

        from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC
        from cablesim.recording.schema import state_record

        scenario, robot, controller, trajectory = (
            self.scenario,
            self.robot,
            self.controller,
            self.trajectory,
        )
        recorder, diagnostics, stats, scene = (
            self.recorder,
            self.diagnostics,
            self.stats,
            self.scene,
        )
        recorder_video, deviation, log_analytic = (
            self.recorder_video,
            self.deviation,
            self.log_analytic,
        )
        plant, plant_controller = self.plant, self.plant_controller
        state, state_a = self.state, self.state_a
        bad_state, warnings0 = self.bad_state, self.warnings0
        if scene is not None:
            from cablesim.recording.foxglove import SCENE_TOPIC

        task = robot.task
        z0 = float(state.position[2])
        winch = robot.drive.input_kind == "motor_torque"  # commands are motor torques
        period, nsub, n = scenario.period, scenario.steps_per_period, scenario.n_periods
        stride = scenario.record_every
        bad_index = [int(w) for w in bad_state]
        need_tension = deviation is not None or recorder_video is not None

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
                diagnostics.add_record(t, s.position, s.orientation, s.tension, applied, ref_pos)
            if scene is not None and topic == STATE_TOPIC:
                update = scene.poll(t, s.position, s.orientation, s.tension)
                if update is not None:
                    recorder.record_raw(SCENE_TOPIC, *update)

        status, message = "completed", ""
        out = None
        out_a = None
        k = 0
        try:
            for k in range(n + 1):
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
        finally:
            self.k, self.out = k, out
        return status, message
