"""A sliding-mode controller for spatial cable robots with force-controlled cables, as a plug-in.

One file: the config model of its ``[controller]`` table, the Python controller, its numba
kernel and the one ``register_controller`` call. Load it with ``--plugin``::

    cablesim run examples/sliding_mode.toml --plugin examples/sliding_mode.py

Control law, per task axis i (x, y, z, then the rotation about x, y, z in the world frame)::

    e = x_ref − x            (position [m]; rotation: 2·sign(q_w)·vec(q_ref ⊗ q⁻¹) [rad])
    ė = v_ref − v            ([m/s]; angular velocity [rad/s], world frame)
    s = ė + λ·e              (the sliding variable)
    w = M·(a_ref + λ·ė + k·sat(s/φ)) − m·g

M = diag(m, m, m, I_xx, I_yy, I_zz) from the platform body, g the model's gravity, sat the
saturation (the boundary layer of width φ keeps the switching term continuous). The wrench
w [N, N·m] is turned into tensions by the structure matrix W = −Jᵀ (6 × m) and its
pseudo-inverse around a reference tension t_ref (the minimum-norm change from t_ref·1, i.e. the
pseudo-inverse solution plus the null-space term (I − W⁺W)·t_ref·1)::

    t = t_ref·1 + Wᵀ (W Wᵀ)⁻¹ (w − W·t_ref·1),   then clamped to [t_min, t_max]

The solve is a Cholesky factorisation of the 6 × 6 matrix W Wᵀ written out in the kernel. The
Python controller calls the same kernel function as plain Python, so both loops compute the same
numbers (the compiled loop's run equals the Python loop's to rounding).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numba
import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from cablesim import register_controller
from cablesim.compiled.buffers import (
    CompiledController,
    kernel_output,
    kernel_reference,
    kernel_state,
    status_code,
)
from cablesim.control import Controller, ControlOutput

__all__ = ["SlidingMode", "SlidingModeConfig", "compile_sliding_mode", "sliding_mode_kernel"]

_PSEUDO_INVERSE = status_code("pseudo_inverse")
_CLAMPED = status_code("pseudo_inverse:clamped")
#: kernel return code: W Wᵀ is not positive definite (the cables cannot span every wrench)
ERROR_SINGULAR = 1
#: smallest pivot of the Cholesky factorisation [N²] below which W Wᵀ counts as singular: the
#: unit-tension wrenches of a well-built frame give pivots of order 0.1-1; 1e-12 is far below
#: that and far above the rounding of a 6 × 6 product (~1e-16)
PIVOT_MIN = 1e-12


class SlidingModeConfig(BaseModel):
    """``type = "sliding_mode"``."""

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    type: Literal["sliding_mode"] = "sliding_mode"
    slope: float = Field(20.0, gt=0)
    """λ [1/s]: the sliding surface s = ė + λ·e"""
    gain: float = Field(2.0, gt=0)
    """k [m/s², rad/s²]: the switching gain (per unit of inertia)"""
    boundary: float = Field(0.05, gt=0)
    """φ [m/s, rad/s]: width of the boundary layer"""
    t_ref: float = Field(100.0, ge=0)
    """[N]: the tension every cable is pulled towards (the null-space term)"""
    t_min: float = Field(10.0, ge=0)
    """[N]"""
    t_max: float = Field(1000.0, gt=0)
    """[N]"""

    @model_validator(mode="after")
    def _bounds(self) -> SlidingModeConfig:
        if not self.t_min <= self.t_ref <= self.t_max or not self.t_min < self.t_max:
            raise ValueError(
                f"need t_min < t_max and t_min <= t_ref <= t_max, got t_min = {self.t_min}, "
                f"t_ref = {self.t_ref}, t_max = {self.t_max} N"
            )
        return self


@numba.njit(cache=True)
def sliding_mode_kernel(t, state, ref, params, out):
    """The kernel protocol (``docs/extending.md``): write ``out`` for the period at ``t`` [s]
    from ``state`` (KState) and ``ref`` (KReference); return 0, or ERROR_SINGULAR.

    ``params`` = (inertia (6,) [kg, kg·m²], gravity (3,) [m/s²], gains (6,) = (λ, k, φ, t_ref,
    t_min, t_max), wrench (6,), gram (6, 6) and tension (m,) work arrays).
    """
    inertia, gravity, gains, w, gram, tension = params
    lam, k, phi, t_ref, t_min, t_max = gains[0], gains[1], gains[2], gains[3], gains[4], gains[5]
    q, qr = state.orientation, ref.orientation
    # rotation error 2·vec(q_ref ⊗ q⁻¹), sign-corrected for the shorter way round
    rw = qr[0] * q[0] + qr[1] * q[1] + qr[2] * q[2] + qr[3] * q[3]
    rx = -qr[0] * q[1] + qr[1] * q[0] - qr[2] * q[3] + qr[3] * q[2]
    ry = -qr[0] * q[2] + qr[1] * q[3] + qr[2] * q[0] - qr[3] * q[1]
    rz = -qr[0] * q[3] - qr[1] * q[2] + qr[2] * q[1] + qr[3] * q[0]
    sign = 2.0 if rw >= 0.0 else -2.0
    rot = (sign * rx, sign * ry, sign * rz)
    for i in range(6):
        if i < 3:
            e = ref.position[i] - state.position[i]
            de = ref.velocity[i] - state.linear_velocity[i]
            a = ref.acceleration[i]
        else:
            e = rot[i - 3]
            de = ref.angular_velocity[i - 3] - state.angular_velocity[i - 3]
            a = ref.angular_acceleration[i - 3]
        s = de + lam * e
        sat = min(1.0, max(-1.0, s / phi))
        w[i] = inertia[i] * (a + lam * de + k * sat)
        if i < 3:
            w[i] -= inertia[i] * gravity[i]
    # W = −Jᵀ: residual r = w − W·t_ref·1 = w + Jᵀ·t_ref·1
    jac = state.jacobian
    m = jac.shape[0]
    for i in range(6):
        acc = 0.0
        for c in range(m):
            acc += jac[c, i]
        w[i] += t_ref * acc
    # gram = W Wᵀ = Jᵀ J, factorised in place as L Lᵀ (lower triangle)
    for i in range(6):
        for j in range(i + 1):
            acc = 0.0
            for c in range(m):
                acc += jac[c, i] * jac[c, j]
            gram[i, j] = acc
    for j in range(6):
        d = gram[j, j]
        for p in range(j):
            d -= gram[j, p] * gram[j, p]
        if not d > PIVOT_MIN:
            return ERROR_SINGULAR
        d = math.sqrt(d)
        gram[j, j] = d
        for i in range(j + 1, 6):
            acc = gram[i, j]
            for p in range(j):
                acc -= gram[i, p] * gram[j, p]
            gram[i, j] = acc / d
    # y = (W Wᵀ)⁻¹ r by forward and back substitution, in w
    for i in range(6):
        acc = w[i]
        for p in range(i):
            acc -= gram[i, p] * w[p]
        w[i] = acc / gram[i, i]
    for i in range(5, -1, -1):
        acc = w[i]
        for p in range(i + 1, 6):
            acc -= gram[p, i] * w[p]
        w[i] = acc / gram[i, i]
    # t = t_ref + Wᵀ y = t_ref − J y, clamped
    clamped = False
    for c in range(m):
        acc = 0.0
        for i in range(6):
            acc += jac[c, i] * w[i]
        x = t_ref - acc
        tension[c] = x
        if x < t_min:
            x, clamped = t_min, True
        elif x > t_max:
            x, clamped = t_max, True
        out.command[c] = x
        out.tension_command[c] = tension[c]
    out.status[0] = _CLAMPED if clamped else _PSEUDO_INVERSE
    out.feasible[0] = 0 if clamped else 1
    return 0


class SlidingMode(Controller):
    """The sliding-mode law of the module docstring (force-controlled cables, spatial task).

    Args:
        inertia: (m, m, m, I_xx, I_yy, I_zz) [kg, kg·m²], the model's inertia per task axis.
        gravity: the gravity vector [m/s²], shape (3,).
        n_cables: m.
        slope, gain, boundary, t_ref, t_min, t_max: as :class:`SlidingModeConfig`.
    """

    input_kind = "cable_tension"

    def __init__(
        self,
        inertia: np.ndarray,
        gravity: np.ndarray,
        n_cables: int,
        slope: float = 20.0,
        gain: float = 2.0,
        boundary: float = 0.05,
        t_ref: float = 100.0,
        t_min: float = 10.0,
        t_max: float = 1000.0,
    ) -> None:
        self.inertia = np.array(inertia, dtype=float).reshape(6)
        self.gravity = np.array(gravity, dtype=float).reshape(3)
        self.gains = np.array([slope, gain, boundary, t_ref, t_min, t_max], dtype=float)
        self.n_cables = int(n_cables)

    @classmethod
    def from_config(cls, config: dict[str, Any], robot: Any) -> SlidingMode:
        """From the validated ``[controller]`` table (without ``type``) and the robot: the
        inertia of its ``platform`` body and its gravity."""
        body = robot.model.body("platform")
        mass = float(body.mass[0])
        inertia = np.concatenate(([mass] * 3, np.asarray(body.inertia, dtype=float)))
        return cls(inertia, robot.model.opt.gravity, robot.n_cables, **config)

    def kernel_params(self) -> tuple[np.ndarray, ...]:
        """The kernel's ``params``: fresh work arrays, copies of the gains."""
        return (
            self.inertia.copy(),
            self.gravity.copy(),
            self.gains.copy(),
            np.zeros(6),
            np.zeros((6, 6)),
            np.zeros(self.n_cables),
        )

    def compute(self, t: float, state: Any, reference: Any) -> ControlOutput:
        """The kernel's function run as plain Python on copies of ``state`` and ``reference``."""
        out = kernel_output(self.n_cables)
        params = self.kernel_params()
        code = sliding_mode_kernel.py_func(
            t, kernel_state(state), kernel_reference(reference), params, out
        )
        if code == ERROR_SINGULAR:
            raise ValueError("the cables cannot span every wrench here (W Wᵀ is singular)")
        clamped = int(out.status[0]) == _CLAMPED
        return ControlOutput(
            command=out.command,
            tension_command=out.tension_command,
            solver_status="pseudo_inverse:clamped" if clamped else "pseudo_inverse",
            feasible=not clamped,
        )


def compile_sliding_mode(controller: SlidingMode) -> CompiledController:
    """The kernel and its parameters (``errors`` maps the kernel's codes to messages)."""
    errors = {ERROR_SINGULAR: "the cables cannot span every wrench here (W Wᵀ is singular)"}
    return CompiledController(sliding_mode_kernel, controller.kernel_params(), errors)


register_controller(
    "sliding_mode",
    config=SlidingModeConfig,
    factory=SlidingMode,
    kernel=compile_sliding_mode,
    drives=("force",),
    tasks=("spatial",),
    input_kind="cable_tension",
    summary="sliding-mode task-space law with a pseudo-inverse tension solve around t_ref",
)
