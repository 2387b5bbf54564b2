"""Everything a figure reads from one MCAP log: the simulated run, the analytic plant's run where
it was logged, the scenario, the MJCF as run and the bounds they set.

Shapes use ``N`` for the number of records and ``m`` for the number of cables.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from cablesim.recording import ANALYTIC_TOPIC, Log, read_mcap

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["PlotSource", "is_flagged", "load_source"]

# status strings the tension distributions write when the requested wrench was out of reach
# (cablesim.control): "infeasible", "fallback:<how>" (least-violation tensions were used instead),
# "<method>:clamped" (a pseudo-inverse solution clipped to the bounds). Every other status
# ("optimal", "feasible", "pseudo_inverse", "open_loop") met the wrench within the bounds.
_FLAGGED_MARKERS = ("infeasible", "fallback", "clamped", "fail", "error")


def is_flagged(status: str) -> bool:
    """Whether a ``solver_status`` string marks a step whose tensions missed the wrench or the
    bounds."""
    s = status.lower()
    return any(marker in s for marker in _FLAGGED_MARKERS)


@dataclass
class PlotSource:
    """One log, ready to plot."""

    log: Log
    """the simulated robot (``/cablesim/state``)"""
    analytic: Log | None
    """the analytic plant of the same run (``/cablesim/analytic/state``), where logged"""
    scenario: dict[str, Any] = field(default_factory=dict)
    """the ``scenario.toml`` attachment, parsed; empty when absent or unreadable"""
    model: mujoco.MjModel | None = None
    """the ``model.xml`` attachment, compiled; ``None`` when absent or not loadable"""

    @property
    def path(self) -> Path:
        return self.log.path

    @property
    def robot(self) -> str:
        """robot name from the metadata ('' when the log does not say)"""
        return self.log.metadata.get("robot", "")

    @property
    def t(self) -> np.ndarray:
        """simulation time [s], shape (N,)"""
        return self.log.t

    def has(self, name: str) -> bool:
        """Whether the log carries the field ``name`` with at least one entry per record."""
        v = self.log.fields.get(name)
        return v is not None and v.size > 0 and v.dtype != object

    @property
    def n_cables(self) -> int:
        return int(self.log["tension"].shape[1]) if self.has("tension") else 0

    @property
    def controller(self) -> str:
        """controller type: metadata, else the scenario's ``[controller] type``, else ''"""
        return self.log.metadata.get("controller") or str(self.controller_table.get("type", ""))

    @property
    def controller_table(self) -> dict[str, Any]:
        table = self.scenario.get("controller", {})
        return table if isinstance(table, dict) else {}

    @property
    def trajectory_type(self) -> str:
        """the scenario's ``[trajectory] type`` ('' when there is none)"""
        table = self.scenario.get("trajectory", {})
        return str(table.get("type", "")) if isinstance(table, dict) else ""

    # ------------------------------------------------------------------------------ bounds
    def tension_bounds(self) -> tuple[float | None, float | None]:
        """(lower, upper) tension bound [N], ``None`` where unknown.

        The controller's tension distribution bounds (``[controller.tension] t_min, t_max``) come
        first: they are what the solver enforced. Otherwise the range of force-controlled cable
        actuators (``cable_<i>``, ``ctrlrange 0 Tmax``) in the MJCF.
        """
        table = self.controller_table.get("tension", {})
        lo = _number(table.get("t_min")) if isinstance(table, dict) else None
        hi = _number(table.get("t_max")) if isinstance(table, dict) else None
        a_lo, a_hi = self._actuator_range("cable_")
        return (lo if lo is not None else a_lo, hi if hi is not None else a_hi)

    def torque_limit(self) -> tuple[float | None, float | None]:
        """(lower, upper) motor torque limit [N·m]: the controller's ``torque_limit`` (±), else the
        ``ctrlrange`` of the ``winch_<i>`` actuators where limited; ``None`` where unknown."""
        limit = _number(self.controller_table.get("torque_limit"))
        if limit is not None:
            return (-abs(limit), abs(limit))
        return self._actuator_range("winch_")

    def _actuator_range(self, prefix: str) -> tuple[float | None, float | None]:
        model = self.model
        if model is None:
            return (None, None)
        ranges = [
            model.actuator_ctrlrange[i]
            for i in range(model.nu)
            if model.actuator(i).name.startswith(prefix) and model.actuator_ctrllimited[i]
        ]
        if not ranges:
            return (None, None)
        r = np.array(ranges)
        return (float(np.min(r[:, 0])), float(np.max(r[:, 1])))

    # ------------------------------------------------------------------------- model data
    def custom_numeric(self, name: str) -> np.ndarray | None:
        """A ``<custom><numeric>`` of the MJCF (for example ``cablesim_winch_radius``)."""
        model = self.model
        if model is None:
            return None
        try:
            return np.array(model.numeric(name).data, dtype=float)
        except KeyError:
            return None

    # --------------------------------------------------------------------- derived series
    def orientation_angles(self, log: Log | None = None, field: str = "orientation") -> np.ndarray:
        """Roll, pitch, yaw (extrinsic x-y-z) of a quaternion field [deg], shape (N, 3)."""
        q = (log or self.log)[field]
        return Rotation.from_quat(q, scalar_first=True).as_euler("xyz", degrees=True)

    def orientation_error(self, log: Log | None = None) -> np.ndarray:
        """Rotation vector of R·R_refᵀ (world frame) [deg], shape (N, 3): the small rotation that
        takes the reference orientation to the platform's."""
        lg = log or self.log
        r = Rotation.from_quat(lg["orientation"], scalar_first=True)
        r_ref = Rotation.from_quat(lg["reference_orientation"], scalar_first=True)
        return np.degrees((r * r_ref.inv()).as_rotvec())

    def position_error(self, log: Log | None = None) -> np.ndarray:
        """platform point minus reference [m], shape (N, 3)"""
        lg = log or self.log
        return lg["position"] - lg["reference_position"]

    def solver_flags(self) -> np.ndarray:
        """Which records the tension distribution flagged (see :func:`is_flagged`), shape (N,)."""
        if "solver_status" not in self.log.fields:
            return np.zeros(len(self.t), dtype=bool)
        return np.array([is_flagged(str(s)) for s in self.log["solver_status"]], dtype=bool)


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value)


def load_source(path: str | os.PathLike[str]) -> PlotSource:
    """Read ``path`` (and its analytic topic, attachments and model) for plotting.

    Raises:
        RecordingError: the file cannot be read or has no ``/cablesim/state`` topic.
    """
    log = read_mcap(path)
    analytic = read_mcap(path, ANALYTIC_TOPIC) if log.topics.get(ANALYTIC_TOPIC, 0) > 0 else None
    scenario: dict[str, Any] = {}
    text = log.attachments.get("scenario.toml")
    if text is not None:
        try:
            scenario = tomllib.loads(text.decode("utf-8"))
        except (UnicodeDecodeError, tomllib.TOMLDecodeError):
            scenario = {}  # the figures that need it are skipped or drawn without bounds
    model: mujoco.MjModel | None = None
    xml = log.attachments.get("model.xml")
    if xml is not None:
        try:
            model = mujoco.MjModel.from_xml_string(xml.decode("utf-8"))
        except (UnicodeDecodeError, ValueError):
            model = None  # geometry falls back to the robot's published dimensions
    return PlotSource(log=log, analytic=analytic, scenario=scenario, model=model)
