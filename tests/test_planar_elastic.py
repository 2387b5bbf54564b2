"""The planar elastic-cable robot (paper 000): MJCF asset against the analytic model of eqs. 13–14.

MuJoCo is read only through named access (``model.tendon("cable_1")``, ``data.joint("winch_1")``).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import mujoco
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from cablesim.analytic.khosravi2011 import (
    KhosraviModel,
    KhosraviParams,
    cable_jacobian,
    cable_lengths,
    cable_tensions,
    static_equilibrium,
)

SCENE = Path(__file__).resolve().parents[1] / "assets" / "planar_elastic" / "scene.xml"
CABLES = (1, 2, 3, 4)
PLATFORM_JOINTS = ("platform_x", "platform_y", "platform_yaw")
GRAVITY = np.array([0.0, -9.81, 0.0])
SETPOINTS = ([2.0, 1.0, 3.0, 4.0], [5.0, 2.0, 6.0, 8.0])  # paper §4: initial and final L2 [m]

DT = 1e-3  # MuJoCo timestep = control period [s] (zero-order hold over one step)
DURATION = 2.0  # [s]
N_STEPS = round(DURATION / DT)

# --- tolerances -------------------------------------------------------------------------------
# Text precision of the MJCF numbers: geometry and L0 are written with 16 significant digits.
GEOMETRY_TOL = 1e-12  # [m]
# RK4's global error on an oscillator of frequency ω over time T is ≈ A·T·ω⁵·dt⁴/120. The fastest
# mode of the linearised robot has ω ≈ 5 rad/s (README, "Integrator"), amplitudes here are ≤ 1 m,
# so ≈ 5e-11 m after 2 s; the analytic reference (DOP853, rtol 1e-11) adds ≈ 1e-10. 1e-8 leaves
# two orders of margin.
SMOOTH_POSE_TOL = 1e-8  # [m], [rad]
# When a cable goes slack or re-tensions the tension has a kink (continuous, slope jumps by K·L̇1),
# and RK4 drops to second order in the step that contains it; measured ≈ 1e-7 m. This is the
# 1e-6 m / 1e-6 rad agreement asked of the simulator.
SLACK_POSE_TOL = 1e-6  # [m], [rad]


def tension_tol(pose_tol: float, params: KhosraviParams) -> float:
    """τ = K(L1 − L2): |ΔL1| ≤ |Jx| + |Jy| + |Jφ| ≤ 2 + R_B per unit pose error, and the
    winch contributes |ΔL2| = r|Δq| ≤ pose_tol (the winch angle tolerance is pose_tol / r)."""
    radius = float(np.max(np.linalg.norm(params.attachments, axis=1)))
    return params.stiffness * (2.0 + radius + 1.0) * pose_tol


# Central differences with step h: truncation h²/6·|L'''| (|L'''| ≲ 1 m⁻² here) plus rounding
# eps·L/h ≈ 2e-16·15/1e-6; both ≲ 1e-9.
FD_STEP = 1e-6
FD_TOL = 1e-8
# MuJoCo's tendon Jacobian against the closed form: both are exact, only rounding differs.
JACOBIAN_TOL = 1e-12
# Static residuals: forces of O(500 N) summed in double precision leave ~1e-13 N; divided by the
# smallest inertia (Iz = 20 kg·m²) this is ~1e-14. 1e-10 also covers the 16-digit keyframe text.
QACC_TOL = 1e-10  # [m/s², rad/s²]
# A rest state must stay put: with qacc ≈ 1e-14 the drift over 1 s is ~1e-14 m.
REST_DRIFT_TOL = 1e-10  # [m]
# Smallest platform excursion [m] a dynamic scenario must produce to be a meaningful comparison.
MIN_EXCURSION = 0.05
# Energy of the undamped, unforced analytic model (DOP853 at rtol 1e-11 on energies of ~1e4 J).
ENERGY_TOL = 1e-6  # [J]


# --- helpers ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE))


@pytest.fixture
def data(model: mujoco.MjModel) -> Iterator[mujoco.MjData]:
    model.opt.gravity[:] = GRAVITY  # tests that switch gravity off restore it here
    yield mujoco.MjData(model)
    model.opt.gravity[:] = GRAVITY


def numeric(model: mujoco.MjModel, name: str) -> np.ndarray:
    return np.array(model.numeric(name).data)


def text(model: mujoco.MjModel, name: str) -> str:
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    assert i >= 0, f"custom text {name} missing"
    adr, size = model.text_adr[i], model.text_size[i]
    return model.text_data[adr : adr + size].rstrip(b"\x00").decode()


def winch_radius(model: mujoco.MjModel) -> float:
    return float(numeric(model, "cablesim_winch_radius")[0])


def params_for(model: mujoco.MjModel) -> KhosraviParams:
    """Analytic parameters (defaults) with the gravity the MuJoCo model uses now."""
    return KhosraviParams(gravity=np.array(model.opt.gravity[:2]))


def platform_pose(data: mujoco.MjData) -> np.ndarray:
    return np.array([data.joint(n).qpos[0] for n in PLATFORM_JOINTS])


def platform_velocity(data: mujoco.MjData) -> np.ndarray:
    return np.array([data.joint(n).qvel[0] for n in PLATFORM_JOINTS])


def motor_angles(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Winch angles q = s / r [rad] from the spool slides s [m]."""
    return np.array([data.joint(f"winch_{i}").qpos[0] for i in CABLES]) / winch_radius(model)


def motor_velocities(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    return np.array([data.joint(f"winch_{i}").qvel[0] for i in CABLES]) / winch_radius(model)


def mujoco_tensions(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """The spring force MuJoCo applies along each cable tendon [N] (deadband above springlength)."""
    out = []
    for i in CABLES:
        tid = model.tendon(f"cable_{i}").id
        stretch = data.tendon(f"cable_{i}").length[0] - model.tendon_lengthspring[tid, 1]
        out.append(model.tendon_stiffness[tid] * max(stretch, 0.0))
    return np.array(out)


def set_platform(data: mujoco.MjData, pose: np.ndarray) -> None:
    for name, value in zip(PLATFORM_JOINTS, pose, strict=True):
        data.joint(name).qpos[0] = value


def set_ctrl(data: mujoco.MjData, u: np.ndarray) -> None:
    for i, value in zip(CABLES, u, strict=True):
        data.actuator(f"winch_{i}").ctrl[0] = value


def tendon_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Dense ten_J rows of cable_1..4, columns of the platform DOFs, shape (4, 3)."""
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    rows = [model.tendon(f"cable_{i}").id for i in CABLES]
    cols = [model.joint(n).dofadr[0] for n in PLATFORM_JOINTS]
    return dense[np.ix_(rows, cols)]


def home_holding_torques(model: mujoco.MjModel) -> np.ndarray:
    return np.array(model.key("home").ctrl)


# --- asset metadata and geometry --------------------------------------------------------------
def test_metadata_and_parameters_match_analytic_model(model: mujoco.MjModel) -> None:
    p = KhosraviParams()
    r = winch_radius(model)
    assert text(model, "cablesim_drive") == "elastic_winch"
    assert text(model, "cablesim_task") == "planar"
    assert r == p.winch_radius
    assert numeric(model, "cablesim_winch_inertia")[0] == p.winch_inertia
    assert numeric(model, "cablesim_winch_damping")[0] == p.winch_damping
    np.testing.assert_allclose(numeric(model, "cablesim_reference_length"), p.L0, atol=GEOMETRY_TOL)
    np.testing.assert_array_equal(model.opt.gravity, GRAVITY)
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.timestep == DT

    platform = model.body("platform")
    assert platform.mass[0] == p.mass
    assert platform.inertia[2] == p.inertia
    np.testing.assert_array_equal(platform.ipos, np.zeros(3))  # no Coriolis terms: COM at P

    d0 = numeric(model, "cablesim_spool_offset")[0]
    for i in CABLES:
        tid = model.tendon(f"cable_{i}").id
        assert model.tendon_stiffness[tid] == p.stiffness
        assert model.tendon_damping[tid] == 0.0  # damping would push while slack
        lower, upper = model.tendon_lengthspring[tid]
        assert lower == 0.0
        assert upper - d0 == pytest.approx(p.L0[i - 1], abs=GEOMETRY_TOL)
        winch = model.joint(f"winch_{i}")
        assert winch.armature[0] * r**2 == pytest.approx(p.winch_inertia, rel=1e-15)
        assert winch.damping[0] * r**2 == pytest.approx(p.winch_damping, rel=1e-15)
        act = model.actuator(f"winch_{i}")
        assert act.trnid[0] == winch.id
        assert act.gear[0] * r == pytest.approx(1.0, rel=1e-15)


def test_geometry_matches_analytic_model(model: mujoco.MjModel) -> None:
    """At q = 0 with the platform at the frame centre, the sites are A_i and b_i and every cable
    is exactly at its reference length (no stretch), as paper eq. 4 defines L0."""
    p = KhosraviParams()
    d = mujoco.MjData(model)  # qpos = 0: platform at the centre, φ = 0, no pay-out
    mujoco.mj_forward(model, d)
    d0 = numeric(model, "cablesim_spool_offset")[0]
    for i in CABLES:
        anchor = d.site(f"anchor_{i}").xpos
        attachment = d.site(f"attachment_{i}").xpos
        np.testing.assert_allclose(anchor, [*p.anchors[i - 1], 0.0], atol=GEOMETRY_TOL)
        np.testing.assert_allclose(attachment, [*p.attachments[i - 1], 0.0], atol=GEOMETRY_TOL)
        spool = d.site(f"spool_{i}").xpos
        assert np.linalg.norm(spool - anchor) == pytest.approx(d0, abs=GEOMETRY_TOL)
        assert d.tendon(f"cable_{i}").length[0] == pytest.approx(d0 + p.L0[i - 1], abs=1e-12)
    np.testing.assert_allclose(mujoco_tensions(model, d), 0.0, atol=1e-9)
    np.testing.assert_allclose(d.site("platform_center").xpos, 0.0, atol=0.0)


POSES = np.array(
    [
        [0.0, 0.0, 0.0],
        [0.4, -2.3, 0.3],
        [-1.5, 2.0, -0.6],
        [2.5, 1.0, 1.2],
        [-3.0, -3.5, -2.0],
    ]
)


@pytest.mark.parametrize("pose", POSES, ids=[f"pose{k}" for k in range(len(POSES))])
def test_tendon_jacobian_matches_analytic_and_finite_differences(
    model: mujoco.MjModel, data: mujoco.MjData, pose: np.ndarray
) -> None:
    p = KhosraviParams()
    # arbitrary pay-outs: the spool segment must not leak into the platform columns
    for i, s in zip(CABLES, (-1.0, 0.5, 2.0, -3.0), strict=True):
        data.joint(f"winch_{i}").qpos[0] = s
    set_platform(data, pose)
    mujoco.mj_forward(model, data)
    j_mujoco = tendon_jacobian(model, data)
    j_analytic = cable_jacobian(pose, p)
    np.testing.assert_allclose(j_mujoco, j_analytic, atol=JACOBIAN_TOL)

    # L1 from MuJoCo: tendon length minus the spool segment d0 − s
    d0 = numeric(model, "cablesim_spool_offset")[0]
    l1 = [
        data.tendon(f"cable_{i}").length[0] - (d0 - data.joint(f"winch_{i}").qpos[0])
        for i in CABLES
    ]
    np.testing.assert_allclose(l1, cable_lengths(pose, p), atol=1e-12)

    # each winch slide changes only its own cable, by −1 m per metre paid out
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    for i in CABLES:
        for k in CABLES:
            entry = dense[model.tendon(f"cable_{i}").id, model.joint(f"winch_{k}").dofadr[0]]
            assert entry == pytest.approx(-1.0 if i == k else 0.0, abs=JACOBIAN_TOL)

    # central differences of the analytic lengths and of MuJoCo's tendon lengths
    fd_analytic = np.zeros((4, 3))
    fd_mujoco = np.zeros((4, 3))
    for c in range(3):
        step = np.zeros(3)
        step[c] = FD_STEP
        fd_analytic[:, c] = (cable_lengths(pose + step, p) - cable_lengths(pose - step, p)) / (
            2 * FD_STEP
        )
        lengths = []
        for sign in (1.0, -1.0):
            set_platform(data, pose + sign * step)
            mujoco.mj_kinematics(model, data)
            mujoco.mj_tendon(model, data)
            lengths.append(np.array([data.tendon(f"cable_{i}").length[0] for i in CABLES]))
        fd_mujoco[:, c] = (lengths[0] - lengths[1]) / (2 * FD_STEP)
    np.testing.assert_allclose(j_analytic, fd_analytic, atol=FD_TOL)
    np.testing.assert_allclose(j_mujoco, fd_mujoco, atol=FD_TOL)


# --- statics ----------------------------------------------------------------------------------
def test_home_keyframe_is_static_equilibrium(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    p = KhosraviParams()
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.qacc, 0.0, atol=QACC_TOL)
    tension = mujoco_tensions(model, data)
    assert np.all(tension > 0.0)

    # the keyframe is the analytic equilibrium for the paper's initial set-point
    eq = static_equilibrium(SETPOINTS[0], p)
    np.testing.assert_allclose(platform_pose(data), eq.pose, atol=GEOMETRY_TOL)
    np.testing.assert_allclose(motor_angles(model, data), eq.motor_angle, atol=GEOMETRY_TOL)
    np.testing.assert_allclose(home_holding_torques(model), eq.holding_torque, atol=1e-9)
    np.testing.assert_allclose(tension, eq.tension, atol=1e-9)

    # and it stays there for 1 s under the holding torques
    start = data.qpos.copy()
    for _ in range(round(1.0 / DT)):
        mujoco.mj_step(model, data)
    np.testing.assert_allclose(data.qpos, start, atol=REST_DRIFT_TOL)


@pytest.mark.parametrize("gravity_on", [True, False], ids=["gravity", "no_gravity"])
@pytest.mark.parametrize("setpoint", SETPOINTS, ids=["L2_2134", "L2_5268"])
def test_paper_setpoints_have_taut_stable_equilibria(
    model: mujoco.MjModel, data: mujoco.MjData, setpoint: list[float], gravity_on: bool
) -> None:
    """Both set-points of paper §4 are fully constrained equilibria, and MuJoCo agrees."""
    if not gravity_on:
        model.opt.gravity[:] = 0.0
    p = params_for(model)
    eq = static_equilibrium(setpoint, p)
    assert eq.all_taut, f"slack cable at {eq.pose}: tensions {eq.tension}"
    assert np.min(eq.tension) > 50.0  # well inside the taut region, not marginally so

    # independent residual: net wrench on the platform from the closed-form J and τ
    wrench = -cable_jacobian(eq.pose, p).T @ cable_tensions(eq.pose, eq.rest_length, p)
    np.testing.assert_allclose(wrench + p.gravity_wrench, 0.0, atol=1e-9)

    # stable: the stiffness matrix ∂(Jᵀτ)/∂x is positive definite
    stiffness = np.zeros((3, 3))
    for c in range(3):
        step = np.zeros(3)
        step[c] = FD_STEP
        fplus = cable_jacobian(eq.pose + step, p).T @ cable_tensions(
            eq.pose + step, eq.rest_length, p
        )
        fminus = cable_jacobian(eq.pose - step, p).T @ cable_tensions(
            eq.pose - step, eq.rest_length, p
        )
        stiffness[:, c] = (fplus - fminus) / (2 * FD_STEP)
    assert np.all(np.linalg.eigvalsh(0.5 * (stiffness + stiffness.T)) > 0.0)

    # MuJoCo at that pose, winch pay-outs and holding torques does not accelerate
    set_platform(data, eq.pose)
    for i, q in zip(CABLES, eq.motor_angle, strict=True):
        data.joint(f"winch_{i}").qpos[0] = winch_radius(model) * q
    set_ctrl(data, eq.holding_torque)
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.qacc, 0.0, atol=QACC_TOL)
    np.testing.assert_allclose(mujoco_tensions(model, data), eq.tension, atol=1e-9)


# --- dynamics: MuJoCo against eqs. 13–14 ------------------------------------------------------
def constant_input(hold: np.ndarray) -> np.ndarray:
    """Holding torques plus an offset [N·m]: ~0.1–0.3 m of winch travel and platform motion."""
    return np.tile(hold + np.array([150.0, -100.0, 120.0, -80.0]), (N_STEPS, 1))


def sinusoidal_input(hold: np.ndarray) -> np.ndarray:
    """Two sinusoids (1 Hz and 0.4 Hz) about the holding torques [N·m]."""
    t = np.arange(N_STEPS) * DT
    return (
        hold
        + np.outer(np.sin(2 * np.pi * 1.0 * t), [200.0, -150.0, 120.0, 90.0])
        + np.outer(np.sin(2 * np.pi * 0.4 * t), [-100.0, 120.0, 150.0, -170.0])
    )


def slackening_input(hold: np.ndarray, cable: int) -> np.ndarray:
    """Pay cable ``cable`` out hard for 0.5 s, reel it back for 0.5 s, then hold [N·m].

    The home stretch is 3.7–5.4 m (K = 100 N/m) and the winch reflects 4000 kg onto the cable, so
    it takes ~1e4 N·m to unwind a cable until it goes slack within a second.
    """
    t = np.arange(N_STEPS) * DT
    u = np.tile(hold, (N_STEPS, 1))
    u[t < 0.5, cable - 1] += 1.0e4
    u[(t >= 0.5) & (t < 1.0), cable - 1] -= 1.0e4
    return u


# (input, gravity on, cable that must go slack or None, pose tolerance)
SCENARIOS = {
    "constant": (lambda h: constant_input(h), True, None, SMOOTH_POSE_TOL),
    "sinusoid": (lambda h: sinusoidal_input(h), True, None, SMOOTH_POSE_TOL),
    "slack": (lambda h: slackening_input(h, 1), True, 1, SLACK_POSE_TOL),
    "constant_no_gravity": (lambda h: constant_input(h), False, None, SMOOTH_POSE_TOL),
    "sinusoid_no_gravity": (lambda h: sinusoidal_input(h), False, None, SMOOTH_POSE_TOL),
    # without gravity the platform sits higher and cable 1 stays taut; cable 4 goes slack instead
    "slack_no_gravity": (lambda h: slackening_input(h, 4), False, 4, SLACK_POSE_TOL),
}


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_mujoco_matches_analytic_dynamics(
    model: mujoco.MjModel, data: mujoco.MjData, name: str
) -> None:
    make_input, gravity_on, slack_cable, pose_tol = SCENARIOS[name]
    if not gravity_on:
        model.opt.gravity[:] = 0.0
    p = params_for(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)

    analytic = KhosraviModel(p)
    analytic.set_state(
        platform_pose(data),
        platform_velocity(data),
        motor_angles(model, data),
        motor_velocities(model, data),
    )
    inputs = make_input(home_holding_torques(model))

    pose_err = np.zeros((N_STEPS, 3))
    q_err = np.zeros((N_STEPS, 4))
    tension_err = np.zeros((N_STEPS, 4))
    tension_mj = np.zeros((N_STEPS, 4))
    excursion = np.zeros(N_STEPS)
    home = platform_pose(data)
    for k, u in enumerate(inputs):
        set_ctrl(data, u)  # held for the whole step: RK4 sees a constant ctrl in every stage
        mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)  # recompute tendon lengths at the new state
        analytic.advance(u, DT)
        ref = analytic.state()
        pose_err[k] = platform_pose(data) - ref.task_position
        q_err[k] = motor_angles(model, data) - ref.motor_angle
        tension_mj[k] = mujoco_tensions(model, data)
        tension_err[k] = tension_mj[k] - ref.tension
        excursion[k] = np.linalg.norm(ref.task_position[:2] - home[:2])
    assert data.time == pytest.approx(analytic.t, abs=1e-12)

    max_pose = np.max(np.abs(pose_err), axis=0)
    max_q = float(np.max(np.abs(q_err)))
    max_tension = float(np.max(np.abs(tension_err)))
    assert np.all(max_pose <= pose_tol), f"pose error [m, m, rad] {max_pose}"
    assert max_q <= pose_tol / p.winch_radius, f"winch angle error {max_q} rad"
    assert max_tension <= tension_tol(pose_tol, p), f"tension error {max_tension} N"

    # the inputs must really move the robot, or agreement proves little
    assert np.max(excursion) > MIN_EXCURSION, f"platform moved only {np.max(excursion)} m"

    if slack_cable is None:
        assert np.all(tension_mj > 0.0), "a cable went slack in a taut scenario"
    else:
        slack = tension_mj[:, slack_cable - 1] == 0.0
        assert slack.sum() > 100, "the cable did not go slack for long enough"
        assert not slack[-1], "the cable did not re-tension"
        assert np.all(tension_mj[-1] > 0.0)


def test_analytic_model_conserves_energy_without_damping_and_input() -> None:
    """Eqs. 13–14 with D = 0 and u = 0 conserve T + V, V = ½KΣmax(0, L1−L2)² − m g·P, through
    slack phases too: an independent check of the signs in the analytic model."""
    p = KhosraviParams(winch_damping=0.0, winch_inertia=0.4)  # light winches: cables go slack
    model = KhosraviModel(p)
    eq = static_equilibrium(SETPOINTS[0], p)
    model.set_state(eq.pose, [0.3, -0.2, 0.1], eq.motor_angle, [20.0, -10.0, 5.0, 30.0])

    def energy(y: np.ndarray) -> float:
        pose, q, xdot, qdot = y[:3], y[3:7], y[7:10], y[10:]
        stretch = np.maximum(cable_lengths(pose, p) - (p.L0 + p.winch_radius * q), 0.0)
        kinetic = 0.5 * xdot @ p.mass_matrix @ xdot + 0.5 * p.winch_inertia * qdot @ qdot
        potential = 0.5 * p.stiffness * stretch @ stretch - p.gravity_wrench[:2] @ pose[:2]
        return float(kinetic + potential)

    u = np.zeros(4)
    sol = solve_ivp(
        lambda t, y: model.derivative(t, y, u),
        (0.0, 2.0),
        model.y,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=False,
        t_eval=np.linspace(0.0, 2.0, 201),
    )
    energies = np.array([energy(y) for y in sol.y.T])
    slack_seen = any(
        np.any(cable_tensions(y[:3], p.L0 + p.winch_radius * y[3:7], p) == 0.0) for y in sol.y.T
    )
    assert slack_seen, "the check should cross slack phases"
    np.testing.assert_allclose(energies, energies[0], atol=ENERGY_TOL)
