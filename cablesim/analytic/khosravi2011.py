"""Planar 3-DOF cable robot with four elastic cables and winches (Khosravi & Taghirad, 2011).

The platform pose is x = (x, y, φ) [m, m, rad] in the world x–y plane; y is "up" for this robot, so
gravity g = (0, −9.81) m/s² acts in the plane of motion. Cable ``i`` runs from the frame anchor A_i
to the platform attachment B_i = P + R(φ) b_i, where b_i is the attachment in the platform frame.

Kinematics (paper §4.1, with φ_i = φ + θ_Bi and b_i = R_B (cos θ_Bi, sin θ_Bi)):

    L1_i = |P + R(φ) b_i − A_i|                                     stretched (geometric) length [m]
    s_i  = (P + R(φ) b_i − A_i) / L1_i                              unit vector A_i → B_i
    J_i  = [s_ix, s_iy, (R(φ) b_i) × s_i]                           so that L̇1 = J ẋ, J: (4, 3)

Elastic cable with winch (paper eqs. 4, 8, 9), made tension-only because a cable cannot push:

    L2 = L0 + r q                                                   unstretched length [m]
    τ_i = K max(0, L1_i − L2_i)                                     tension [N]

Dynamics (paper eqs. 13, 14). The platform's centre of mass is its reference point and its mass
matrix M = diag(m, m, Iz) is constant, so C(x, ẋ) ẋ = 0 and G = −(m g_x, m g_y, 0):

    M ẍ + G = J(x)ᵀ K (L2 − L1)   i.e.   M ẍ = −J(x)ᵀ τ + (m g, 0)          (13)
    Im q̈ + D q̇ − r τ = u                                                    (14)

with motor torque u [N·m], shape (4,): positive u pays cable out (q grows, L2 grows). At rest the
holding torque is u = −r τ. The state is y = [x, y, φ, q1..q4, ẋ, ẏ, φ̇, q̇1..q̇4] (14,).

Static equilibrium: with q̇ = ẋ = 0, the pose solves Jᵀ τ(x) = (m g, 0), the stationary point of the
potential V(x) = ½ K Σ max(0, L1 − L2)² − m g·P. :func:`static_equilibrium` minimises V (so the
result is a stable equilibrium) and polishes the root of its gradient.

The paper gives no geometry; the defaults are those of ``assets/planar_elastic`` (its README states
the reasons): anchors at (±5, ±5) m, attachments at the corners of a 0.564 m × 0.205 m bar,
R_B = 0.3 m, θ_B = (200°, 340°, 20°, 160°).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from cablesim.analytic.base import AnalyticModel
from cablesim.exceptions import CablesimError
from cablesim.state import RobotState

__all__ = [
    "DEFAULT_ANCHORS",
    "DEFAULT_ATTACHMENTS",
    "EquilibriumNotFound",
    "KhosraviModel",
    "KhosraviParams",
    "StaticEquilibrium",
    "attachment_points",
    "cable_jacobian",
    "cable_kinematics",
    "cable_lengths",
    "cable_tensions",
    "cable_unit_vectors",
    "planar_cable_kinematics",
    "static_equilibrium",
]

#: Frame anchors A_i [m], shape (4, 2): corners of a 10 m × 10 m square frame, cable 1 bottom-left,
#: numbered counter-clockwise (y is up).
DEFAULT_ANCHORS = np.array([[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]])

#: Radius of the attachment circle R_B [m] and attachment angles θ_Bi [rad]. Each attachment sits
#: 25° off the diagonal towards the x axis, alternately on either side, so the cable moments change
#: sign from one cable to the next: the four wrenches then positively span the planar wrench space
#: (vector closure, paper §3.1) and J has full rank at the frame centre.
ATTACHMENT_RADIUS = 0.3
ATTACHMENT_ANGLES = np.deg2rad([200.0, 340.0, 20.0, 160.0])

#: Attachments b_i in the platform frame [m], shape (4, 2).
DEFAULT_ATTACHMENTS = ATTACHMENT_RADIUS * np.column_stack(
    [np.cos(ATTACHMENT_ANGLES), np.sin(ATTACHMENT_ANGLES)]
)


def _reference_lengths(anchors: np.ndarray, attachments: np.ndarray) -> np.ndarray:
    """L0 [m], shape (4,): cable lengths with the platform at the frame centre, φ = 0 (eq. 4)."""
    return np.linalg.norm(attachments - anchors, axis=1)


# eq=False: the fields are arrays, whose == is elementwise; identity equality and hashing instead.
@dataclass(frozen=True, eq=False)
class KhosraviParams:
    """Parameters of the planar elastic-cable robot (SI units).

    Values from paper 000 §4: Im = 40 kg·m², D = 15 N·m·s, r = 0.1 m, K = 100 N/m, m = 50 kg,
    Iz = 20 kg·m². Geometry and gravity are the asset's choices (see the module docstring).
    """

    anchors: np.ndarray = field(default_factory=lambda: DEFAULT_ANCHORS.copy())
    """frame anchors A_i, world frame [m], shape (4, 2)"""
    attachments: np.ndarray = field(default_factory=lambda: DEFAULT_ATTACHMENTS.copy())
    """attachments b_i, platform frame [m], shape (4, 2)"""
    mass: float = 50.0
    """platform mass m [kg]"""
    inertia: float = 20.0
    """platform moment of inertia about z through its centre of mass, Iz [kg·m²]"""
    stiffness: float = 100.0
    """cable stiffness K [N/m]"""
    winch_inertia: float = 40.0
    """motor + winch inertia Im [kg·m²]"""
    winch_damping: float = 15.0
    """motor viscous friction D [N·m·s]"""
    winch_radius: float = 0.1
    """winch radius r [m]"""
    reference_length: np.ndarray | None = None
    """L0 [m], shape (4,): unstretched length at q = 0; None → cable length at the frame centre"""
    gravity: np.ndarray = field(default_factory=lambda: np.array([0.0, -9.81]))
    """gravitational acceleration in the plane of motion [m/s²], shape (2,)"""

    def __post_init__(self) -> None:
        anchors = np.array(self.anchors, dtype=float).reshape(-1, 2)
        attachments = np.array(self.attachments, dtype=float).reshape(-1, 2)
        if anchors.shape != attachments.shape:
            raise ValueError("anchors and attachments must both have shape (m, 2)")
        ref = (
            _reference_lengths(anchors, attachments)
            if self.reference_length is None
            else np.array(self.reference_length, dtype=float).reshape(-1)
        )
        # frozen dataclass: normalise the arrays once, through object.__setattr__
        object.__setattr__(self, "anchors", anchors)
        object.__setattr__(self, "attachments", attachments)
        object.__setattr__(self, "reference_length", ref)
        object.__setattr__(self, "gravity", np.array(self.gravity, dtype=float).reshape(2))

    @property
    def L0(self) -> np.ndarray:
        """Reference (q = 0) unstretched lengths L0 [m], shape (m,)."""
        assert self.reference_length is not None
        return self.reference_length

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    @property
    def mass_matrix(self) -> np.ndarray:
        """M = diag(m, m, Iz), shape (3, 3)."""
        return np.diag([self.mass, self.mass, self.inertia])

    @property
    def gravity_wrench(self) -> np.ndarray:
        """Weight on the platform (m g_x, m g_y, 0) [N, N, N·m], shape (3,); equals −G(x)."""
        return np.array([self.mass * self.gravity[0], self.mass * self.gravity[1], 0.0])


def _rotation(phi: float) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def attachment_points(pose: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """World attachments B_i = P + R(φ) b_i [m], shape (m, 2), for pose (x, y, φ), shape (3,)."""
    pose = np.asarray(pose, dtype=float)
    return pose[:2] + params.attachments @ _rotation(pose[2]).T


def planar_cable_kinematics(
    x: float,
    y: float,
    phi: float,
    anchors: np.ndarray,
    attachments: np.ndarray,
    jacobian: np.ndarray,
    lengths: np.ndarray,
) -> None:
    """J(x) into ``jacobian`` (m, 3) and L1(x) [m] into ``lengths`` (m,) at the pose
    (x, y, φ) [m, m, rad], for frame anchors A_i and platform attachments b_i [m], both (m, 2):
    row i of J is [s_x, s_y, (R(φ) b_i) × s_i] [1, 1, m] with s_i the unit vector A_i → B_i.

    The one implementation of the planar kinematics: :func:`cable_jacobian` and
    :func:`cable_lengths` call it as it is, the compiled cable-space PD compiles it
    (``numba.extending.register_jitable``); written cable by cable in scalars, which numba
    compiles to a loop without temporaries.
    """
    c = math.cos(phi)
    s = math.sin(phi)
    for i in range(anchors.shape[0]):
        bx = attachments[i, 0]
        by = attachments[i, 1]
        rbx = c * bx - s * by  # R(φ) b_i
        rby = s * bx + c * by
        dx = x + rbx - anchors[i, 0]
        dy = y + rby - anchors[i, 1]
        norm = math.sqrt(dx * dx + dy * dy)
        sx = dx / norm
        sy = dy / norm
        jacobian[i, 0] = sx
        jacobian[i, 1] = sy
        jacobian[i, 2] = rbx * sy - rby * sx
        lengths[i] = norm


def cable_kinematics(pose: np.ndarray, params: KhosraviParams) -> tuple[np.ndarray, np.ndarray]:
    """(J(x) (m, 3), L1(x) [m] (m,)) of :func:`planar_cable_kinematics` at ``pose``."""
    m = params.n_cables
    jacobian = np.empty((m, 3))
    lengths = np.empty(m)
    planar_cable_kinematics(
        float(pose[0]),
        float(pose[1]),
        float(pose[2]),
        params.anchors,
        params.attachments,
        jacobian,
        lengths,
    )
    return jacobian, lengths


def cable_lengths(pose: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """Geometric (stretched) cable lengths L1 = |B_i − A_i| [m], shape (m,)."""
    return cable_kinematics(pose, params)[1]


def cable_unit_vectors(pose: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """Unit vectors s_i from A_i to B_i, shape (m, 2). A tension τ_i pulls B_i along −s_i."""
    return cable_kinematics(pose, params)[0][:, :2].copy()


def cable_jacobian(pose: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """J(x), shape (m, 3), with L̇1 = J ẋ: rows [s_x, s_y, (R(φ) b_i) × s_i] [1, 1, m]."""
    return cable_kinematics(pose, params)[0]


def cable_tensions(pose: np.ndarray, rest_length: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """Tension-only spring τ = K max(0, L1 − L2) [N], shape (m,), for unstretched lengths L2 [m]."""
    return _spring(cable_lengths(pose, params), rest_length, params)


def _spring(lengths: np.ndarray, rest_length: np.ndarray, params: KhosraviParams) -> np.ndarray:
    """τ = K max(0, L1 − L2) [N], shape (m,), for L1, L2 [m]."""
    stretch = lengths - np.asarray(rest_length, dtype=float)
    return params.stiffness * np.maximum(stretch, 0.0)


@dataclass(frozen=True, eq=False)
class StaticEquilibrium:
    """A static equilibrium of the platform for fixed unstretched lengths L2."""

    pose: np.ndarray
    """platform pose (x, y, φ) [m, m, rad], shape (3,)"""
    rest_length: np.ndarray
    """unstretched lengths L2 [m], shape (m,)"""
    cable_length: np.ndarray
    """stretched lengths L1 [m], shape (m,)"""
    tension: np.ndarray
    """cable tensions τ [N], shape (m,)"""
    motor_angle: np.ndarray
    """winch angles q = (L2 − L0)/r [rad], shape (m,)"""
    holding_torque: np.ndarray
    """motor torques that keep the winches at rest, u = −r τ [N·m], shape (m,) (eq. 14)"""
    residual: float
    """|Jᵀ τ − m g| at the returned pose [N, N·m] (max norm)"""

    @property
    def all_taut(self) -> bool:
        """True when every cable carries a positive tension."""
        return bool(np.all(self.tension > 0.0))


class EquilibriumNotFound(CablesimError):
    """The static equilibrium solver did not converge."""


# Residual force/moment below which a static equilibrium is accepted [N, N·m]. Tensions here are
# O(100 N); 1e-9 N is ~1e-11 relative, a few hundred ulps of the sums in Jᵀτ.
EQUILIBRIUM_RESIDUAL_TOL = 1e-9


def static_equilibrium(
    rest_length: Sequence[float] | np.ndarray,
    params: KhosraviParams | None = None,
    gravity: Sequence[float] | np.ndarray | None = None,
    initial_pose: Sequence[float] | np.ndarray | None = None,
) -> StaticEquilibrium:
    """Platform pose at rest for unstretched lengths L2 [m], shape (m,).

    Args:
        rest_length: L2 [m], shape (m,).
        params: robot parameters (defaults: :class:`KhosraviParams`).
        gravity: in-plane gravity [m/s²], shape (2,); None → ``params.gravity``.
        initial_pose: start of the search (x, y, φ); None → the frame centre.

    Returns:
        the equilibrium; check :attr:`StaticEquilibrium.all_taut` for a fully constrained pose.

    Raises:
        EquilibriumNotFound: when the residual force stays above ``EQUILIBRIUM_RESIDUAL_TOL``.
    """
    p = params or KhosraviParams()
    L2 = np.asarray(rest_length, dtype=float)
    g = p.gravity if gravity is None else np.asarray(gravity, dtype=float)
    weight = np.array([p.mass * g[0], p.mass * g[1], 0.0])
    x0 = np.zeros(3) if initial_pose is None else np.asarray(initial_pose, dtype=float)

    def potential(x: np.ndarray) -> float:
        stretch = np.maximum(cable_lengths(x, p) - L2, 0.0)
        return float(0.5 * p.stiffness * stretch @ stretch - weight[:2] @ x[:2])

    def gradient(x: np.ndarray) -> np.ndarray:
        # dV/dx = Jᵀ τ − m g: the negative of the net wrench on the platform
        return cable_jacobian(x, p).T @ cable_tensions(x, L2, p) - weight

    # Minimising V picks a stable equilibrium; the root polish then removes the optimiser's
    # gradient tolerance.
    from scipy.optimize import minimize, root  # on first use: slow to import

    coarse = minimize(potential, x0, jac=gradient, method="BFGS", options={"gtol": 1e-8})
    sol = root(gradient, coarse.x, method="hybr", options={"xtol": 1e-14})
    pose = sol.x
    residual = float(np.max(np.abs(gradient(pose))))
    if residual > EQUILIBRIUM_RESIDUAL_TOL:
        raise EquilibriumNotFound(
            f"no static equilibrium for L2={L2.tolist()}: residual {residual:.3e} N"
        )
    tension = cable_tensions(pose, L2, p)
    return StaticEquilibrium(
        pose=pose,
        rest_length=L2.copy(),
        cable_length=cable_lengths(pose, p),
        tension=tension,
        motor_angle=(L2 - p.L0) / p.winch_radius,
        holding_torque=-p.winch_radius * tension,
        residual=residual,
    )


class KhosraviModel(AnalyticModel):
    """Eqs. 13–14 of paper 000 with tension-only cables, integrated by :class:`AnalyticModel`.

    State y = [x, y, φ, q1..q4, ẋ, ẏ, φ̇, q̇1..q̇4] [m, m, rad, rad; m/s, m/s, rad/s, rad/s];
    input u = motor torques [N·m], shape (4,), positive pays cable out.
    """

    task = "planar"
    input_kind = "motor_torque"
    n_cables = 4

    def __init__(self, params: KhosraviParams | None = None) -> None:
        self.params = params or KhosraviParams()
        if self.params.n_cables != self.n_cables:
            raise ValueError(f"KhosraviModel has {self.n_cables} cables")
        p = self.params
        self._inv_mass = 1.0 / np.array([p.mass, p.mass, p.inertia])
        super().__init__()

    @property
    def state_size(self) -> int:
        return 2 * (3 + self.n_cables)

    def set_state(
        self,
        task_position: Sequence[float] | np.ndarray,
        task_velocity: Sequence[float] | np.ndarray | None = None,
        motor_angle: Sequence[float] | np.ndarray | None = None,
        motor_velocity: Sequence[float] | np.ndarray | None = None,
        t: float = 0.0,
    ) -> None:
        """Set pose (x, y, φ) [m, m, rad], its rate, winch angles q [rad], their rates, time t [s].

        Missing rates are zero; missing winch angles are q = 0 (L2 = L0).
        """
        m = self.n_cables
        zeros3, zerosm = np.zeros(3), np.zeros(m)
        self.y = np.concatenate(
            [
                np.asarray(task_position, dtype=float).reshape(3),
                zerosm if motor_angle is None else np.asarray(motor_angle, float).reshape(m),
                zeros3 if task_velocity is None else np.asarray(task_velocity, float).reshape(3),
                zerosm if motor_velocity is None else np.asarray(motor_velocity, float).reshape(m),
            ]
        )
        self.t = float(t)

    def derivative(self, t: float, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        p = self.params
        m = self.n_cables
        pose, q = y[:3], y[3 : 3 + m]
        xdot, qdot = y[3 + m : 6 + m], y[6 + m :]
        L2 = p.L0 + p.winch_radius * q
        jac, lengths = cable_kinematics(pose, p)
        tension = _spring(lengths, L2, p)
        xddot = self._inv_mass * (p.gravity_wrench - jac.T @ tension)  # eq. 13
        qddot = (u - p.winch_damping * qdot + p.winch_radius * tension) / p.winch_inertia  # eq. 14
        return np.concatenate([xdot, qdot, xddot, qddot])

    def state(self) -> RobotState:
        p = self.params
        m = self.n_cables
        pose, q = self.y[:3].copy(), self.y[3 : 3 + m].copy()
        xdot, qdot = self.y[3 + m : 6 + m].copy(), self.y[6 + m :].copy()
        L2 = p.L0 + p.winch_radius * q
        jac, lengths = cable_kinematics(pose, p)
        half = 0.5 * pose[2]
        return RobotState(
            t=self.t,
            task_position=pose,
            task_velocity=xdot,
            position=np.array([pose[0], pose[1], 0.0]),
            orientation=np.array([np.cos(half), 0.0, 0.0, np.sin(half)]),
            linear_velocity=np.array([xdot[0], xdot[1], 0.0]),
            angular_velocity=np.array([0.0, 0.0, xdot[2]]),
            cable_length=lengths,
            cable_velocity=jac @ xdot,
            cable_rest_length=L2,
            tension=_spring(lengths, L2, p),
            motor_angle=q,
            motor_velocity=qdot,
            jacobian=jac,
        )
