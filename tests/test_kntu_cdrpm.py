"""KNTU CDRPM (seed paper 002): the MJCF and the cable-inertia scheme against the analytic model,
and the paper's physical checks (static balance, vertical oscillation, free fall)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import mujoco
import numpy as np
import pytest
from numpy.typing import ArrayLike
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from cablesim.analytic.kntu import (
    VERTEX_SIGNS,
    KntuModel,
    KntuParams,
    cable_geometry,
    cable_jacobian,
    cable_lengths,
    kinetic_energy,
    platform_end_forces,
    quat_multiply,
    quat_to_matrix,
)
from cablesim.cable_inertia import CableInertia
from cablesim.exceptions import ModelError

ASSETS = Path(__file__).resolve().parent.parent / "assets" / "kntu_cdrpm"
SCENE = ASSETS / "scene.xml"
PARAMS = KntuParams()
N = 8
DT = 1e-3  # the MJCF's timestep, also the control period of the zero-order hold
G = 9.81

# --- tolerances -------------------------------------------------------------------------------
# Geometry: the MJCF writes positions with all their digits, so lengths agree to rounding.
GEOMETRY_TOL = 1e-12
# Central differences of cable lengths with h = 1e-6: truncation h²·L'''/6 ~ 1e-13, rounding
# eps·L/h ~ 5e-10.
FD_STEP = 1e-6
JACOBIAN_FD_TOL = 2e-9
# Lagrange's equations by finite differences of T and V (step 1e-5): truncation ~h² ~ 1e-10 and
# rounding ~eps/h ~ 1e-11, relative to the largest acceleration.
LAGRANGE_FD_STEP = 1e-5
LAGRANGE_FD_RTOL = 1e-8
# Massless cables: MuJoCo's RK4 against DOP853 at rtol 1e-11. The fastest motion is the
# platform's rotational oscillation (~58 rad/s at ~100 N tensions): RK4's error ~(ω dt)⁴ ≈ 1e-5
# of the ~0.01 rad excursion, ~1e-7 rad (measured ≲ 6e-8 rad and ≲ 2e-11 m, shrinking as dt⁴).
MASSLESS_TOL = 1e-6
# Cable inertia: the carrier masses and velocity forces are held over each step at the predicted
# mid-step state (cablesim.cable_inertia), a second-order error ~dt²; measured ≲ 4e-10 m and
# ≲ 8.5e-9 rad (tumbling fall), so 1e-7 keeps a 10× margin and is 100× tighter than the 1e-5
# required — a first-order hold (1.2e-6 m / 1.6e-5 rad) or a hook applied after the position stage
# (~8e-6 m) fails it.
INERTIA_TOL = 1e-7
# Platform-end forces of CableInertia vs the model: see test_platform_end_tension [N].
END_FORCE_TOL = 1e-5
# Static balance: residual forces are rounding (~1e-14 N) → ~1e-15 m over 2 s; 1e-9 m is the
# required bound.
STATIC_TOL = 1e-9
# Free fall without cable mass: z = −g t²/2 is a quadratic, which RK4 integrates exactly; only
# rounding remains (~1e-15 m).
FREE_FALL_EXACT_TOL = 1e-12
# The 1-DOF oscillation: period from the interpolated zero crossing of ż sampled every 1 ms
# (interpolation error ~dt²·|z⃛/z̈| ~ 1e-7 s), turning point from a parabola through the three
# samples around the minimum (error ~dt³) — both far below the bounds.
PERIOD_TOL = 1e-5  # [s]
AMPLITUDE_TOL = 1e-6  # [m]
# The motion must be large enough that the agreement is meaningful.
MIN_EXCURSION = 0.01  # [m] and [rad]
# "Inside the frame": far from the frame faces (the platform's half-size is 0.1 m).
MAX_EXCURSION = 0.5  # [m] and [rad]


# --- helpers ----------------------------------------------------------------------------------
def load_model() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    return model, data


def text_metadata(model: mujoco.MjModel, name: str) -> str:
    tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    assert tid >= 0, name
    adr, size = model.text_adr[tid], model.text_size[tid]
    return bytes(model.text_data[adr : adr + size - 1]).decode()


def free_joint(model: mujoco.MjModel) -> tuple[int, int]:
    j = model.joint("platform_free")
    return int(j.qposadr[0]), int(j.dofadr[0])


def set_platform(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    position: np.ndarray,
    quaternion: np.ndarray,
    v: np.ndarray | None = None,
    w_world: np.ndarray | None = None,
) -> None:
    qa, da = free_joint(model)
    data.qpos[qa : qa + 3] = position
    data.qpos[qa + 3 : qa + 7] = quaternion
    R = quat_to_matrix(np.asarray(quaternion))
    data.qvel[da : da + 3] = 0.0 if v is None else v
    # the free joint's angular velocity is in the body frame
    data.qvel[da + 3 : da + 6] = 0.0 if w_world is None else R.T @ w_world


def platform_pose(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    qa, _ = free_joint(model)
    return data.qpos[qa : qa + 3].copy(), data.qpos[qa + 3 : qa + 7].copy()


def rotation_angle(q1: np.ndarray, q2: np.ndarray) -> float:
    """Angle of the rotation between two unit quaternions [rad]."""
    conj = np.array([q1[0], -q1[1], -q1[2], -q1[3]])
    d = quat_multiply(conj, q2)
    return float(2.0 * np.arctan2(np.linalg.norm(d[1:]), abs(d[0])))


def axis_angle_quat(axis: ArrayLike, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.r_[np.cos(angle / 2), np.sin(angle / 2) * axis]


def actuator_ids(model: mujoco.MjModel) -> list[int]:
    return [model.actuator(f"cable_{i}").id for i in range(1, N + 1)]


def run_mujoco(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    tension: Callable[[float], np.ndarray],
    duration: float,
    hook: CableInertia | None,
) -> tuple[np.ndarray, np.ndarray]:
    """Step with tension(t_k) held over [t_k, t_k + dt); positions (K+1, 3) and quats (K+1, 4)."""
    steps = round(duration / DT)
    ids = actuator_ids(model)
    pos = np.empty((steps + 1, 3))
    quat = np.empty((steps + 1, 4))
    pos[0], quat[0] = platform_pose(model, data)
    for k in range(steps):
        data.ctrl[ids] = tension(k * DT)
        if hook is not None:
            hook.apply(model, data)
        mujoco.mj_step(model, data)
        pos[k + 1], quat[k + 1] = platform_pose(model, data)
    return pos, quat


def holding_tensions() -> np.ndarray:
    """100 N per cable plus the minimum-norm tensions that carry the weight at home [N], (8,).

    At the symmetric pose a uniform tension exerts no wrench, so this holds the platform still.
    """
    J = cable_jacobian(PARAMS, np.zeros(3), np.array([1.0, 0, 0, 0]))
    weight = np.r_[0.0, 0.0, PARAMS.M * G, 0.0, 0.0, 0.0]
    return 100.0 + np.linalg.pinv(-J.T) @ weight


# --- the MJCF ---------------------------------------------------------------------------------
def test_mjcf_follows_params_and_conventions() -> None:
    model, data = load_model()
    mujoco.mj_forward(model, data)
    for i in range(1, N + 1):
        np.testing.assert_allclose(data.site(f"anchor_{i}").xpos, PARAMS.anchors[i - 1], atol=0)
        np.testing.assert_allclose(
            data.site(f"attachment_{i}").xpos, PARAMS.attachments[i - 1], atol=0
        )
        np.testing.assert_array_equal(np.sign(PARAMS.anchors[i - 1]), VERTEX_SIGNS[i - 1])
        assert model.body_mass[model.body(f"cable_mass_{i}").id] == 0.0
        act = model.actuator(f"cable_{i}")
        assert act.trntype[0] == mujoco.mjtTrn.mjTRN_TENDON
        assert act.trnid[0] == model.tendon(f"cable_{i}").id
        assert act.gear[0] == -1.0
        assert act.ctrlrange[0] == 0.0 and act.ctrlrange[1] >= 500.0
    platform = model.body("platform").id
    assert model.body_mass[platform] == PARAMS.M
    np.testing.assert_allclose(model.body_inertia[platform], [PARAMS.I] * 3, atol=0)
    np.testing.assert_allclose(data.site("platform_center").xpos, 0.0, atol=0)
    np.testing.assert_allclose(model.opt.gravity, PARAMS.gravity, atol=0)
    assert model.opt.timestep == DT
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    np.testing.assert_array_equal(model.key("home").qpos, [0, 0, 0, 1, 0, 0, 0])
    density = model.numeric("cablesim_cable_density").data
    assert density[0] == PARAMS.rho
    assert text_metadata(model, "cablesim_drive") == "force"
    assert text_metadata(model, "cablesim_task") == "spatial"
    for cam in ("front", "top", "iso", "track"):
        model.camera(cam)
    # no contact can touch the dynamics: every robot geom is visual
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != 0:
            assert model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0


def test_cable_lengths_and_jacobian_against_finite_differences() -> None:
    model, data = load_model()
    _qa, da = free_joint(model)
    ten_ids = [model.tendon(f"cable_{i}").id for i in range(1, N + 1)]
    dense = np.zeros((model.ntendon, model.nv))
    poses = [
        (np.array([0.1, -0.2, 0.15]), axis_angle_quat([1, 2, 3], 0.4)),
        (np.array([-0.3, 0.25, -0.4]), axis_angle_quat([-2, 0.5, 1], 0.9)),
        (np.array([0.0, 0.0, 0.3]), axis_angle_quat([0, 0, 1], 1.2)),
    ]
    for p, q in poses:
        set_platform(model, data, p, q)
        mujoco.mj_fwdPosition(model, data)
        np.testing.assert_allclose(
            data.ten_length[ten_ids], cable_lengths(PARAMS, p, q), rtol=0, atol=GEOMETRY_TOL
        )
        # MuJoCo's tendon Jacobian is for qvel = (v world, ω body): ω_body = Rᵀ ω_world
        mujoco.mju_sparse2dense(
            dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
        )
        Jq = dense[ten_ids][:, da : da + 6]
        R = quat_to_matrix(q)
        J_mujoco = np.hstack([Jq[:, :3], Jq[:, 3:] @ R.T])
        # reference: central differences of the cable lengths along world translations and
        # world-frame rotations q ← exp(h e_k) ⊗ q
        J_fd = np.empty((N, 6))
        for k in range(3):
            e = np.zeros(3)
            e[k] = FD_STEP
            J_fd[:, k] = (cable_lengths(PARAMS, p + e, q) - cable_lengths(PARAMS, p - e, q)) / (
                2 * FD_STEP
            )
            qp = quat_multiply(axis_angle_quat(e, FD_STEP), q)
            qm = quat_multiply(axis_angle_quat(e, -FD_STEP), q)
            J_fd[:, 3 + k] = (cable_lengths(PARAMS, p, qp) - cable_lengths(PARAMS, p, qm)) / (
                2 * FD_STEP
            )
        np.testing.assert_allclose(J_mujoco, J_fd, rtol=0, atol=JACOBIAN_FD_TOL)
        np.testing.assert_allclose(cable_jacobian(PARAMS, p, q), J_fd, rtol=0, atol=JACOBIAN_FD_TOL)
        # the rotation is far from the identity: an unrotated b_i × ŝ would fail
        geo = cable_geometry(PARAMS, p, q)
        wrong = np.cross(PARAMS.attachments, geo.unit)
        assert np.abs(wrong - J_fd[:, 3:]).max() > 100 * JACOBIAN_FD_TOL


# --- the analytic model against its Lagrangian ------------------------------------------------
def _left_jacobian(phi: np.ndarray) -> np.ndarray:
    """ω = J_l(φ) φ̇ for R = exp([φ]×) R0 (world-frame rotation vector)."""
    th = np.linalg.norm(phi)
    S = np.array([[0, -phi[2], phi[1]], [phi[2], 0, -phi[0]], [-phi[1], phi[0], 0]])
    if th < 1e-3:  # series: the remainder is O(θ³) ~ 1e-15 at the FD steps used
        return np.eye(3) + S / 2 + S @ S / 6
    return np.eye(3) + (1 - np.cos(th)) / th**2 * S + (th - np.sin(th)) / th**3 * S @ S


def _lagrangian_parts(
    q: np.ndarray, qd: np.ndarray, q0: np.ndarray
) -> tuple[float, float, np.ndarray]:
    """(T, V, L) from the definitions, for coordinates q = (g, φ) about the orientation q0."""
    g, phi = q[:3], q[3:]
    th = np.linalg.norm(phi)
    quat = quat_multiply(axis_angle_quat(phi, float(th)) if th > 0 else np.r_[1.0, 0, 0, 0], q0)
    R = quat_to_matrix(quat)
    w = _left_jacobian(phi) @ qd[3:]
    E = PARAMS.attachments @ R.T
    B = g + E
    L = np.linalg.norm(B - PARAMS.anchors, axis=1)
    vB = qd[:3] + np.cross(w, E)
    T = 0.5 * PARAMS.M * qd[:3] @ qd[:3] + 0.5 * w @ (R @ PARAMS.inertia @ R.T) @ w
    T += float(np.sum(PARAMS.rho * L * np.sum(vB * vB, axis=1) / 6.0))
    gv = PARAMS.gravity
    V = -PARAMS.M * gv @ g - float(np.sum(PARAMS.rho * L * ((PARAMS.anchors + B) @ gv) / 2.0))
    return T, V, L


def _generalised_mass(q: np.ndarray, q0: np.ndarray) -> np.ndarray:
    # T is exactly quadratic in q̇: polarisation gives its Hessian without differencing
    basis = np.eye(6)
    t1 = [_lagrangian_parts(q, basis[j], q0)[0] for j in range(6)]
    M = np.empty((6, 6))
    for j in range(6):
        for k in range(6):
            M[j, k] = _lagrangian_parts(q, basis[j] + basis[k], q0)[0] - t1[j] - t1[k]
    return M


def test_analytic_model_solves_lagrange_equations() -> None:
    """Accelerations of KntuModel = Lagrange's equations of T = ½Mv² + ½ωᵀIω + Σ ρL|v_B|²/6 and
    V = −M g⃗·g + Σ ρ g L (z_A + z_B)/2, formed by finite differences at φ = 0."""
    p0 = np.array([0.2, -0.1, 0.3])
    q0 = axis_angle_quat([1, -1, 2], 0.7)
    v = np.array([1.2, -0.8, 0.5])
    w = np.array([0.9, 1.5, -1.1])
    # near-holding tensions keep the accelerations moderate, so the relative bound is tight
    tau = holding_tensions() + np.array([5.0, -3.0, 2.0, -4.0, 1.0, 3.0, -2.0, 4.0])
    q = np.r_[p0, 0.0, 0.0, 0.0]
    qd = np.r_[v, w]  # at φ = 0, φ̇ = ω and φ̈ = ω̇
    h = LAGRANGE_FD_STEP
    Mq = _generalised_mass(q, q0)
    dM = []
    dT = np.empty(6)
    dV = np.empty(6)
    dL = np.empty((N, 6))
    for k in range(6):
        e = np.zeros(6)
        e[k] = h
        Mp, Mm = _generalised_mass(q + e, q0), _generalised_mass(q - e, q0)
        dM.append((Mp - Mm) / (2 * h))
        dT[k] = 0.5 * qd @ dM[k] @ qd
        _, Vp, Lp = _lagrangian_parts(q + e, qd, q0)
        _, Vm, Lm = _lagrangian_parts(q - e, qd, q0)
        dV[k] = (Vp - Vm) / (2 * h)
        dL[:, k] = (Lp - Lm) / (2 * h)
    Mdot = sum(dM[k] * qd[k] for k in range(6))
    # d/dt(M q̇) − ∂T/∂q = −∂V/∂q − (∂L/∂q)ᵀ τ
    qdd = np.linalg.solve(Mq, -dV - dL.T @ tau - Mdot @ qd + dT)
    model = KntuModel(cable_inertia=True, cable_weight=True)
    y = np.r_[p0, q0, v, w]
    acc = model.acceleration(y, tau)
    tol = LAGRANGE_FD_RTOL * np.abs(qdd).max()
    np.testing.assert_allclose(acc, qdd, rtol=0, atol=tol)
    # the cable terms are far above the tolerance, so the check is sensitive to them
    massless = KntuModel(cable_inertia=False, cable_weight=False).acceleration(y, tau)
    assert np.abs(acc - massless).max() > 1e4 * tol


def test_analytic_energy_conserved_without_forces() -> None:
    params = KntuParams(gravity=np.zeros(3))
    model = KntuModel(params, cable_inertia=True)
    v0, w0 = np.array([0.4, -0.3, 0.5]), np.array([1.0, -2.0, 1.5])
    model.set_state(np.zeros(3), [1, 0, 0, 0], v0, w0)
    e0 = kinetic_energy(params, np.zeros(3), np.r_[1.0, 0, 0, 0], v0, w0)
    model.advance(np.zeros(N), 0.5)
    y = model.y
    e1 = kinetic_energy(params, y[0:3], y[3:7], y[7:10], y[10:13])
    # DOP853 at rtol 1e-11 over 0.5 s: relative energy error ~1e-11
    assert abs(e1 - e0) / e0 < 1e-9


# --- MuJoCo against the analytic model --------------------------------------------------------
def _constant_tension() -> Callable[[float], np.ndarray]:
    tau = holding_tensions() + np.array([4.0, -3.0, 2.0, -1.0, -2.0, 3.0, -4.0, 1.0])
    return lambda t: tau


def _sinusoidal_tension() -> Callable[[float], np.ndarray]:
    base = holding_tensions()
    amp = np.array([6.0, -5.0, 4.0, 6.0, -4.0, 5.0, -6.0, 3.0])
    freq = 0.5 + 0.2 * np.arange(N)  # [Hz]
    phase = np.arange(N, dtype=float)
    return lambda t: base + amp * np.sin(2 * np.pi * freq * t + phase)


@pytest.mark.parametrize("cable_inertia", [False, True], ids=["massless", "cable_inertia"])
@pytest.mark.parametrize("profile", ["constant", "sinusoid"])
def test_mujoco_matches_analytic_model(profile: str, cable_inertia: bool) -> None:
    duration = 2.0
    tension = _constant_tension() if profile == "constant" else _sinusoidal_tension()
    model, data = load_model()
    hook = CableInertia(model, density=PARAMS.rho) if cable_inertia else None
    pos, quat = run_mujoco(model, data, tension, duration, hook)

    ref = KntuModel(cable_inertia=cable_inertia)
    ref.set_state(np.zeros(3), [1, 0, 0, 0])
    steps = round(duration / DT)
    # constant tensions: one hold over 0.1 s chunks is the same zero-order hold, and cheaper
    chunk = 100 if profile == "constant" else 1
    err_p = err_q = 0.0
    for k in range(0, steps, chunk):
        ref.advance(tension(k * DT), chunk * DT)
        s = ref.state()
        err_p = max(err_p, float(np.abs(pos[k + chunk] - s.position).max()))
        err_q = max(err_q, rotation_angle(quat[k + chunk], s.orientation))
    tol = INERTIA_TOL if cable_inertia else MASSLESS_TOL
    assert err_p <= tol, f"position error {err_p:.3e} m"
    assert err_q <= tol, f"orientation error {err_q:.3e} rad"
    # the platform moved, in translation and rotation, and stayed well inside the frame
    angles = [rotation_angle(np.r_[1.0, 0, 0, 0], qk) for qk in quat]
    assert np.abs(pos).max() > MIN_EXCURSION and max(angles) > MIN_EXCURSION / 10
    assert np.abs(pos).max() < MAX_EXCURSION and max(angles) < MAX_EXCURSION


def test_cable_weight_matches_analytic_model() -> None:
    """The rods' weight (off in the paper) through CableInertia(include_weight=True), 1 s."""
    duration = 1.0
    tension = _sinusoidal_tension()
    model, data = load_model()
    hook = CableInertia(model, density=PARAMS.rho, include_weight=True)
    pos, quat = run_mujoco(model, data, tension, duration, hook)
    ref = KntuModel(cable_inertia=True, cable_weight=True)
    weightless = KntuModel(cable_inertia=True)
    for k in range(round(duration / DT)):
        ref.advance(tension(k * DT), DT)
        weightless.advance(tension(k * DT), DT)
    assert np.abs(pos[-1] - ref.y[0:3]).max() <= INERTIA_TOL
    assert rotation_angle(quat[-1], ref.y[3:7]) <= INERTIA_TOL
    # the weight moves the platform by far more than the tolerance (~1e-3 m)
    assert np.abs(weightless.y[0:3] - ref.y[0:3]).max() > 1e3 * INERTIA_TOL


# --- the paper's physical checks --------------------------------------------------------------
@pytest.mark.parametrize("cable_inertia", [False, True], ids=["massless", "cable_inertia"])
def test_static_balance_without_gravity(cable_inertia: bool) -> None:
    """(i) All tensions 100 N, no gravity: the symmetric pose stays at rest."""
    model, data = load_model()
    model.opt.gravity[:] = 0.0
    hook = CableInertia(model, density=PARAMS.rho) if cable_inertia else None
    pos, quat = run_mujoco(model, data, lambda t: np.full(N, 100.0), 2.0, hook)
    assert np.abs(pos).max() <= STATIC_TOL
    assert max(rotation_angle(np.r_[1.0, 0, 0, 0], qk) for qk in quat) <= STATIC_TOL


def vertical_cable_force(z: float, tension: float) -> float:
    """CF_z (paper eqs. 34–37) at the pose (0, 0, z), identity orientation [N].

    The four top cables pull up with sin σ = (f − z)/L_top, the four bottom ones down with
    sin α = (f + z)/L_bottom, f = f_h − C the vertical anchor–attachment offset at z = 0.
    """
    f = PARAMS.f_h - PARAMS.C
    dx, dy = PARAMS.f_a - PARAMS.C, PARAMS.f_b - PARAMS.C
    L_top = np.sqrt(dx**2 + dy**2 + (f - z) ** 2)
    L_bottom = np.sqrt(dx**2 + dy**2 + (f + z) ** 2)
    return 4.0 * tension * ((f - z) / L_top - (f + z) / L_bottom)


def test_vertical_oscillation_matches_one_dof_equation() -> None:
    """(ii) Gravity on, all tensions 100 N: undamped vertical oscillation M z̈ = CF_z(z) − M g."""
    tension, duration = 100.0, 2.0
    model, data = load_model()
    pos, quat = run_mujoco(model, data, lambda t: np.full(N, tension), duration, None)
    t = np.arange(pos.shape[0]) * DT

    M = PARAMS.M
    sol = solve_ivp(
        lambda _t, s: [s[1], (vertical_cable_force(s[0], tension) - M * G) / M],
        (0.0, duration),
        [0.0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-13,
        t_eval=t,
    )
    assert sol.success
    np.testing.assert_allclose(pos[:, 2], sol.y[0], rtol=0, atol=MASSLESS_TOL)
    # symmetry keeps the motion purely vertical
    assert np.abs(pos[:, :2]).max() <= STATIC_TOL
    assert max(rotation_angle(np.r_[1.0, 0, 0, 0], qk) for qk in quat) <= STATIC_TOL

    # Energy: U(z) = τ Σ L_i(z) + M g z (CF_z = −τ Σ dL_i/dz). Released at rest at z = 0, the
    # platform turns at U(z_min) = U(0) and the period is 2 ∫ dz / sqrt(2 (U(0) − U(z)) / M).
    f = PARAMS.f_h - PARAMS.C
    dx, dy = PARAMS.f_a - PARAMS.C, PARAMS.f_b - PARAMS.C

    def potential(z: float) -> float:
        L_top = np.sqrt(dx**2 + dy**2 + (f - z) ** 2)
        L_bottom = np.sqrt(dx**2 + dy**2 + (f + z) ** 2)
        return 4.0 * tension * (L_top + L_bottom) + M * G * z

    z_min = brentq(lambda z: potential(z) - potential(0.0), -1.5, -1e-3)
    # substitution z = z_min + (0 − z_min) sin²(θ) removes both endpoint singularities
    span = -z_min

    def integrand(th: float) -> float:
        z = z_min + span * np.sin(th) ** 2
        dz = 2 * span * np.sin(th) * np.cos(th)
        return dz / np.sqrt(2 * (potential(0.0) - potential(z)) / M)

    period = 2.0 * quad(integrand, 0.0, np.pi / 2, epsabs=1e-13, epsrel=1e-12)[0]

    # measured: turning point (parabola through the samples around the minimum) and period (the
    # return to the top: ż crosses zero from + to −, linearly interpolated)
    z = pos[:, 2]
    k = int(np.argmin(z))
    a, b, c = z[k - 1], z[k], z[k + 1]
    z_low = b - (a - c) ** 2 / (8 * (a - 2 * b + c))
    vz = np.gradient(z, DT, edge_order=2)
    up = np.nonzero((vz[:-1] > 0) & (vz[1:] <= 0))[0]
    assert up.size >= 1, "no return to the top within 2 s"
    j = up[0]
    t_top = t[j] + DT * vz[j] / (vz[j] - vz[j + 1])
    assert abs(z_low - z_min) <= AMPLITUDE_TOL, f"{z_low} vs {z_min}"
    assert abs(t_top - period) <= PERIOD_TOL, f"{t_top} vs {period}"
    # the paper's linearised form M z̈ = k0 − k1 z is close but not exact: the exact turning
    # point differs from its prediction by more than the tolerance (the check has teeth)
    k1 = -(vertical_cable_force(1e-6, tension) - vertical_cable_force(-1e-6, tension)) / 2e-6
    assert abs(-2 * M * G / k1 - z_min) > 100 * AMPLITUDE_TOL


@pytest.mark.parametrize("cable_inertia", [False, True], ids=["massless", "cable_inertia"])
def test_free_fall(cable_inertia: bool) -> None:
    """(iii) Zero tensions: exactly g without cable mass, slower (by the model's amount) with."""
    duration = 0.5
    model, data = load_model()
    hook = CableInertia(model, density=PARAMS.rho) if cable_inertia else None
    ids = actuator_ids(model)
    data.ctrl[ids] = 0.0
    if hook is not None:
        hook.apply(model, data)
    mujoco.mj_forward(model, data)
    _, da = free_joint(model)
    a0 = data.qacc[da + 2]
    pos, _quat = run_mujoco(model, data, lambda t: np.zeros(N), duration, hook)
    t = np.arange(pos.shape[0]) * DT
    if not cable_inertia:
        assert abs(a0 + G) <= FREE_FALL_EXACT_TOL
        np.testing.assert_allclose(pos[:, 2], -0.5 * G * t**2, rtol=0, atol=FREE_FALL_EXACT_TOL)
        return
    # at rest at the symmetric pose the cable masses only add inertia: a = −g M / (M + Σ ρL/3)
    L0 = cable_lengths(PARAMS, np.zeros(3), np.r_[1.0, 0, 0, 0])
    expected = -G * PARAMS.M / (PARAMS.M + PARAMS.rho * L0.sum() / 3.0)
    assert abs(a0 - expected) <= 1e-12 * G
    assert expected > -0.995 * G  # slower than g by ~1 %: the effect is well resolved
    ref = KntuModel(cable_inertia=True)
    ref.set_state(np.zeros(3), [1, 0, 0, 0])
    for k in range(0, 500, 50):
        ref.advance(np.zeros(N), 50 * DT)
        assert np.abs(pos[k + 50] - ref.y[0:3]).max() <= INERTIA_TOL
    assert pos[-1, 2] > -0.5 * G * duration**2 + 1e-3  # fell less than a free body


def test_spinning_fall_needs_the_velocity_terms() -> None:
    """A tumbling fall (zero tensions, large v and ω): the rod's velocity-dependent forces matter,
    and CableInertia reproduces them."""
    duration = 0.5
    v0, w0 = np.array([0.2, 0.1, -0.3]), np.array([0.3, -0.5, 0.8])
    ref = KntuModel(cable_inertia=True)
    ref.set_state(np.zeros(3), [1, 0, 0, 0], v0, w0)
    ref.advance(np.zeros(N), duration)
    errors = []
    for velocity_terms in (True, False):
        model, data = load_model()
        hook = CableInertia(model, density=PARAMS.rho)
        set_platform(model, data, np.zeros(3), np.r_[1.0, 0, 0, 0], v0, w0)
        for _ in range(round(duration / DT)):
            hook.apply(model, data)
            if not velocity_terms:
                data.xfrc_applied[:] = 0.0  # point masses only
            mujoco.mj_step(model, data)
        p, q = platform_pose(model, data)
        errors.append(max(np.abs(p - ref.y[0:3]).max(), rotation_angle(q, ref.y[3:7])))
    assert errors[0] <= INERTIA_TOL, f"{errors[0]:.3e}"
    assert errors[1] > 10 * INERTIA_TOL, f"{errors[1]:.3e}"


def test_platform_end_tension() -> None:
    """The platform-end tension of CableInertia agrees with the analytic model's, and differs
    from the actuator tension by the rod's inertia."""
    model, data = load_model()
    hook = CableInertia(model, density=PARAMS.rho)
    p, q = np.array([0.1, -0.2, 0.1]), axis_angle_quat([1, 1, 0], 0.3)
    v, w = np.array([0.8, -0.5, 0.3]), np.array([1.0, 0.5, -2.0])
    tau = np.linspace(50.0, 150.0, N)
    set_platform(model, data, p, q, v, w)
    data.ctrl[actuator_ids(model)] = tau
    hook.apply(model, data)
    mujoco.mj_forward(model, data)
    F_mj, t_mj = hook.platform_end_forces(model, data, tau)
    ref = KntuModel(cable_inertia=True)
    ref.set_state(p, q, v, w)
    acc = ref.acceleration(ref.y, tau)
    F_an, t_an = platform_end_forces(PARAMS, p, q, v, w, acc[:3], acc[3:], tau)
    # apply() evaluates the rod terms at the predicted mid-step state, so MuJoCo's qacc differs
    # from the model's at the current state by ~½dt·(rate of those terms): ~1.5e-6 N here
    np.testing.assert_allclose(F_mj, F_an, rtol=0, atol=END_FORCE_TOL)
    np.testing.assert_allclose(t_mj, t_an, rtol=0, atol=END_FORCE_TOL)
    # the rod's inertia shows at the platform end, far above the tolerance
    assert np.abs(t_an - tau).max() > 100 * END_FORCE_TOL
    # massless: the platform end carries the actuator tension
    _, t0 = platform_end_forces(PARAMS, p, q, v, w, acc[:3], acc[3:], tau, cable_inertia=False)
    np.testing.assert_allclose(t0, tau, rtol=1e-15, atol=0)


def test_cable_inertia_rejects_models_without_carriers() -> None:
    xml = """
    <mujoco><worldbody><site name="anchor_1" pos="0 0 1"/>
      <body name="platform"><freejoint name="platform_free"/><geom size="0.1"/>
        <site name="attachment_1"/></body></worldbody>
      <tendon><spatial name="cable_1"><site site="anchor_1"/><site site="attachment_1"/></spatial>
      </tendon></mujoco>"""
    model = mujoco.MjModel.from_xml_string(xml)
    with pytest.raises(ModelError, match="cable_mass_1"):
        CableInertia(model)
