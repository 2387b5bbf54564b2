"""What validation needs to know of a robot, read from its MJCF without compiling it."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from cablesim.exceptions import ModelError

__all__ = ["RobotFacts", "robot_facts"]

_TASK_POSITION_SIZE = {"planar": 3, "planar_translational": 2, "spatial": 3}
_TASK_VELOCITY_SIZE = {"planar": 3, "planar_translational": 2, "spatial": 6}


# --------------------------------------------------------------------------------- robot facts
@dataclass(frozen=True)
class RobotFacts:
    """What validation needs to know of a robot's MJCF, read without compiling it."""

    path: Path
    drive: str | None
    task: str | None
    n_cables: int
    timestep: float
    """the file's physics timestep [s]"""
    integrator: str
    has_cable_density: bool
    keyframes: tuple[str, ...]
    cameras: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        return _TASK_VELOCITY_SIZE.get(self.task or "", 0)


def robot_facts(path: str | os.PathLike[str]) -> RobotFacts:
    """Read ``path`` (an MJCF file) with ``mujoco.MjSpec``.

    Raises:
        ModelError: MuJoCo cannot parse it.
    """
    import mujoco

    try:
        spec = mujoco.MjSpec.from_file(os.fspath(path))
    except ValueError as err:
        # every line: an XML error's second line names the element and its line number
        lines = [line.strip() for line in str(err).strip().splitlines() if line.strip()]
        raise ModelError("; ".join(lines) or "bad MJCF") from None
    texts = {t.name: str(t.data).strip() for t in spec.texts}
    numerics = {n.name for n in spec.numerics}
    tendons = {t.name for t in spec.tendons}
    m = 0
    while f"cable_{m + 1}" in tendons:
        m += 1
    return RobotFacts(
        path=Path(path),
        drive=texts.get("cablesim_drive"),
        task=texts.get("cablesim_task"),
        n_cables=m,
        timestep=float(spec.option.timestep),
        integrator=mujoco.mjtIntegrator(spec.option.integrator).name[6:].lower(),
        has_cable_density="cablesim_cable_density" in numerics,
        keyframes=tuple(k.name for k in spec.keys),
        cameras=tuple(c.name for c in spec.cameras),
    )
