"""Common machinery of the analytic reference models (numpy/scipy only, no MuJoCo).

A model integrates its first-order state ``y`` with ``scipy.integrate.solve_ivp`` at tight
tolerances. Inputs (motor torques [N·m] or cable tensions [N], shape (m,)) are held constant over
each call of :meth:`AnalyticModel.advance` — a zero-order hold at the control rate.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence

import numpy as np

from cablesim.state import RobotState

__all__ = ["ATOL", "RTOL", "AnalyticModel"]

# Integration tolerances of the reference models. DOP853 (8th order) at these settings keeps the
# global error near 1e-10 m over a few seconds for the seed robots — four orders of magnitude below
# the 1e-6 m agreement the MuJoCo regression asks for, so the reference is not the error source.
RTOL = 1e-11
ATOL = 1e-12


class AnalyticModel(ABC):
    """Base of the analytic plants. Subclasses define the state layout and :meth:`derivative`."""

    #: task-space kind: "planar", "planar_translational" or "spatial"
    task: str = ""
    #: "motor_torque" [N·m] or "cable_tension" [N]
    input_kind: str = ""
    n_cables: int = 0

    def __init__(self) -> None:
        self.t = 0.0
        self.y = np.zeros(self.state_size)

    @property
    @abstractmethod
    def state_size(self) -> int:
        """Length of the first-order state vector ``y``."""

    @abstractmethod
    def derivative(self, t: float, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        """dy/dt at time ``t`` [s] under input ``u``, shape (m,)."""

    @abstractmethod
    def state(self) -> RobotState:
        """The current state as a :class:`~cablesim.state.RobotState`."""

    def post_step(self) -> None:  # noqa: B027 - optional hook
        """Called after each :meth:`advance` (for example to renormalise a quaternion)."""

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] with the input ``u`` held constant (zero-order hold)."""
        u = np.asarray(u, dtype=float)
        from scipy.integrate import solve_ivp  # on first use: slow to import, seldom needed

        sol = solve_ivp(
            lambda t, y: self.derivative(t, y, u),
            (self.t, self.t + duration),
            self.y,
            method="DOP853",
            rtol=rtol,
            atol=atol,
        )
        if not sol.success:
            from cablesim.exceptions import SimulationDiverged

            raise SimulationDiverged(
                f"analytic model integration failed at t={self.t}: {sol.message}"
            )
        self.t = float(sol.t[-1])
        self.y = sol.y[:, -1].copy()
        self.post_step()

    def simulate(self, inputs: np.ndarray, dt: float) -> list[RobotState]:
        """Apply ``inputs[k]`` (shape (N, m)) on [k·dt, (k+1)·dt); return the N+1 states."""
        states = [self.state()]
        for u in np.asarray(inputs, dtype=float):
            self.advance(u, dt)
            states.append(self.state())
        return states
