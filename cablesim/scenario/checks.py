"""Checks of a scenario that need its robot: overrides that apply, rates that divide, the initial
state, the controller against the robot, fields that do not apply, the recording path."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from cablesim.scenario.controller import (
    CableSpacePDConfig,
    ComputedTorqueConfig,
    ControllerConfig,
    DecentralizedPDConfig,
    OpenLoopConfig,
)
from cablesim.scenario.facts import _TASK_POSITION_SIZE, _TASK_VELOCITY_SIZE, RobotFacts
from cablesim.scenario.issues import _Collector
from cablesim.scenario.locator import Path_
from cablesim.scenario.sections import ScenarioFile
from cablesim.scenario.validated import PERIOD_TOLERANCE, _multiple

__all__: list[str] = []

_SPOOL_DRIVES = ("elastic_winch", "slack_pulley")
_WINCH_DRIVES = ("elastic_winch", "rigid_pulley", "slack_pulley")


def _is_lp(method: str) -> bool:
    """Whether the registered tension method ``method`` solves the tension LP (its family)."""
    from cablesim.plugins import tension_methods

    return method in tension_methods and tension_methods.get(method).family == "lp"


def _controller_fits(kind: str, facts: RobotFacts) -> str | None:
    """Why the controller class registered as ``kind`` cannot drive the robot of ``facts``
    (its ``fits`` class method), or ``None`` where it can or says nothing."""
    from cablesim.control.registry import CONTROLLERS, ControllerUnavailable

    try:
        cls = CONTROLLERS[kind]
    except (KeyError, ControllerUnavailable):
        return None
    fits = getattr(cls, "fits", None)
    return None if fits is None else fits(facts)


def _check_semantics(
    top: ScenarioFile, controller: ControllerConfig, facts: RobotFacts, issues: _Collector
) -> tuple[float, str, float, int, int, int] | None:
    """Checks that need the robot; returns (timestep, integrator, period, nsub, n, stride)."""
    m, task, drive = facts.n_cables, facts.task or "", facts.drive or ""
    ov = top.robot.overrides
    ovp = ("robot", "overrides")

    # ---- overrides that apply to this robot only
    if ov.cable_stiffness is not None and drive != "elastic_winch":
        issues.add(
            (*ovp, "cable_stiffness"), f"applies to elastic cables; this robot's are {drive}"
        )
    for key in ("winch_inertia", "winch_damping"):
        if getattr(ov, key) is not None and drive not in _WINCH_DRIVES:
            issues.add((*ovp, key), f"applies to winch/pulley drives; this robot's is {drive}")
    if ov.tension_max is not None and drive != "force":
        issues.add(
            (*ovp, "tension_max"), f"applies to force-controlled cables; this robot's is {drive}"
        )
    if ov.cable_inertia and not facts.has_cable_density:
        issues.add(
            (*ovp, "cable_inertia"), "this robot declares no cablesim_cable_density (rod model)"
        )
    inertia_on = ov.cable_inertia if ov.cable_inertia is not None else facts.has_cable_density
    if ov.cable_weight and not inertia_on:
        issues.add((*ovp, "cable_weight"), "needs the cable inertia model (cable_inertia = true)")

    # ---- rates
    for key in ("timestep", "integrator"):
        if getattr(ov, key) is not None and getattr(top.physics, key) is not None:
            issues.add((*ovp, key), "given twice: set it in [physics] only")
    timestep = top.physics.timestep or ov.timestep or facts.timestep
    integrator = str(top.physics.integrator or ov.integrator or facts.integrator).lower()
    period = top.control.period if top.control.period is not None else timestep
    nsub = _multiple(period, timestep)
    if nsub is None:
        issues.add(
            ("control", "period"),
            f"{period} s must be a positive integer multiple of the physics timestep "
            f"{timestep} s (within {PERIOD_TOLERANCE:g} relative)",
        )
    n_periods = _multiple(top.duration, period)
    if n_periods is None and nsub is not None:
        issues.add(
            ("duration",),
            f"{top.duration} s must be a positive integer multiple of the control period "
            f"{period} s (within {PERIOD_TOLERANCE:g} relative)",
        )
    record_every = 1
    if top.recording.rate != "every_step":
        stride = _multiple(1.0 / float(top.recording.rate), period)
        if stride is None:
            issues.add(
                ("recording", "rate"),
                f"{top.recording.rate} Hz must divide the control rate {1.0 / period:g} Hz",
            )
        else:
            record_every = stride

    # ---- initial state
    ini = top.initial
    ip = ("initial",)
    if ini.keyframe is not None and ini.keyframe not in facts.keyframes:
        issues.add(
            (*ip, "keyframe"),
            f"no keyframe {ini.keyframe!r}; the robot has {list(facts.keyframes)}",
        )
    if ini.position is not None and len(ini.position) != _TASK_POSITION_SIZE[task]:
        issues.add(
            (*ip, "position"),
            f"a {task} robot's task position has {_TASK_POSITION_SIZE[task]} entries, got "
            f"{len(ini.position)}",
        )
    if ini.velocity is not None and len(ini.velocity) != _TASK_VELOCITY_SIZE[task]:
        issues.add(
            (*ip, "velocity"),
            f"a {task} robot's task velocity has {_TASK_VELOCITY_SIZE[task]} entries, got "
            f"{len(ini.velocity)}",
        )
    if ini.orientation is not None and task != "spatial":
        issues.add(
            (*ip, "orientation"), f"only spatial robots take an orientation; this one is {task}"
        )
    if ini.rest_length is not None:
        if drive not in _SPOOL_DRIVES:
            issues.add((*ip, "rest_length"), f"{drive} cables have no rest length to set")
        elif len(ini.rest_length) != m:
            issues.add(
                (*ip, "rest_length"),
                f"expected {m} entries (one per cable), got {len(ini.rest_length)}",
            )

    # ---- controller
    cp = ("controller",)
    _check_controller_plugin(controller, facts, issues)
    if isinstance(controller, OpenLoopConfig):
        commands: list[tuple[Path_, list[float]]] = []
        if controller.command is not None:
            commands.append(((*cp, "command"), controller.command))
        for k, entry in enumerate(controller.schedule or []):
            commands.append(((*cp, "schedule", k, "command"), entry.command))
        for where, command in commands:
            if len(command) != m:
                issues.add(where, f"expected {m} entries (one per cable), got {len(command)}")
            elif drive == "force" and any(x < 0 for x in command):
                issues.add(where, "cable tensions must be >= 0 N (a cable cannot push)")
    elif isinstance(controller, (CableSpacePDConfig, ComputedTorqueConfig, DecentralizedPDConfig)):
        size = m if isinstance(controller, CableSpacePDConfig) else facts.n_dof
        what = "cable" if isinstance(controller, CableSpacePDConfig) else "task DOF"
        for key in ("kp", "kv", "ks", "kd"):
            gain = getattr(controller, key, None)
            if isinstance(gain, list) and len(gain) != size:
                issues.add(
                    (*cp, key), f"expected one number or {size} (one per {what}), got {len(gain)}"
                )
        if isinstance(controller, DecentralizedPDConfig) and _is_lp(controller.tension.method):
            issues.add(
                (*cp, "tension", "method"),
                f"decentralized_pd resolves the redundancy with 'qp' or 'pinv', "
                f"not {controller.tension.method!r}",
            )
        if isinstance(controller, CableSpacePDConfig):
            if (
                controller.target_rest_length is not None
                and len(controller.target_rest_length) != m
            ):
                issues.add(
                    (*cp, "target_rest_length"),
                    f"expected {m} entries (one per cable), "
                    f"got {len(controller.target_rest_length)}",
                )
            if controller.target == "trajectory" and top.trajectory is None:
                issues.add((*cp, "target"), "target = 'trajectory' needs a [trajectory] table")

    # ---- fields that do not apply to this robot, paths that leave the output folder
    _check_rotation_fields(top, task, issues)
    _check_recording_path(top.recording.path, issues)

    # ---- render, compare
    cam = top.render.camera
    presets = ("front", "top", "iso", "track")  # the renderer synthesises those a model lacks
    if cam is not None and cam not in facts.cameras and cam not in presets:
        issues.add(
            ("render", "camera"),
            f"no camera {cam!r}; the model has {list(facts.cameras)}, presets {list(presets)}",
        )
    for key in ("width", "height"):
        if getattr(top.render, key) % 2:
            issues.add(("render", key), "must be even (H.264 with 4:2:0 chroma)")
    if top.compare.tolerances and drive == "force":
        for key in ("motor_angle", "motor_velocity"):
            if key in top.compare.tolerances:
                issues.add(("compare", "tolerances", key), "force-controlled cables have no motor")

    if nsub is None or n_periods is None:
        return None
    return timestep, integrator, period, nsub, n_periods, record_every


#: ``[trajectory]`` fields that set an orientation (every trajectory type's spelling)
_TRAJECTORY_ORIENTATION_FIELDS = (
    "orientation",
    "start_orientation",
    "end_orientation",
    "orientations",
)
#: record fields (``[compare.tolerances]`` keys) that are zero by construction on a robot that
#: cannot rotate
_ROTATION_FIELDS = ("orientation", "angular_velocity")


def _written_keys(section: Any) -> list[str]:
    """The keys a table of the file sets: a plain TOML table or a validated model."""
    if isinstance(section, Mapping):
        return [str(k) for k in section]
    return sorted(getattr(section, "model_fields_set", ()))


def _check_rotation_fields(top: ScenarioFile, task: str, issues: _Collector) -> None:
    """Orientations given to a robot that cannot rotate (``planar_translational``): the run
    would track a rotation the platform never makes and report it as an error."""
    if task != "planar_translational":
        return
    why = "a planar_translational robot cannot rotate (its platform only translates); remove it"
    if top.trajectory is not None:
        for key in _written_keys(top.trajectory):
            if key in _TRAJECTORY_ORIENTATION_FIELDS:
                issues.add(("trajectory", key), why)
    for key in _ROTATION_FIELDS:
        if key in top.compare.tolerances:
            issues.add(("compare", "tolerances", key), why)


def _check_recording_path(path: str | None, issues: _Collector) -> None:
    """``recording.path`` must name a file inside the output folder: relative, without ``..``
    segments or a home-folder ``~`` (a scenario from someone else must not write elsewhere)."""
    if path is None:
        return
    where = ("recording", "path")
    parts = re.split(r"[/\\]", path)
    if not path.strip() or not parts[-1] or parts[-1] in (".", ".."):
        issues.add(where, f"expected a file name inside the output folder, got {path!r}")
    elif path.startswith(("/", "\\", "~")) or re.match(r"^[A-Za-z]:", path):
        issues.add(
            where,
            f"{path!r} is outside the output folder: give a path relative to it "
            "(the folder is chosen with --out)",
        )
    elif ".." in parts:
        issues.add(
            where,
            f"{path!r} leaves the output folder ('..'): give a path inside it "
            "(the folder is chosen with --out)",
        )


def _check_controller_plugin(
    controller: ControllerConfig, facts: RobotFacts, issues: _Collector
) -> None:
    """The registry entry's checks: the drives and tasks it suits, its input kind, and its own
    ``check(config, facts)``."""
    from cablesim.plugins import controllers

    cp = ("controller",)
    entry = controllers.get(str(getattr(controller, "type", "")))
    why = entry.fits(facts.drive or "", facts.task or "")
    if why is not None:
        issues.add((*cp, "type"), why)
        return
    reason = _controller_fits(str(controller.type), facts)
    if reason is not None:
        issues.add((*cp, "type"), reason)
        return
    check = entry.check_function
    if check is not None:
        for path, reason in check(controller, facts) or ():
            issues.add((*cp, *path), reason)
