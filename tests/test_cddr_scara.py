"""cddr_scara (Trevisani, Gallina & Williams 2006) in MuJoCo against the analytic model.

The analytic model (cablesim.analytic.trevisani2006) is written from the paper's equations and
knows nothing of MuJoCo; MuJoCo integrates the MJCF in assets/cddr_scara. Both receive the same
pulley torques held over each 1 ms step (zero-order hold).
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cablesim.analytic.trevisani2006 import (
    TrevisaniModel,
    TrevisaniParams,
    cable_jacobian,
    cable_lengths,
    forward_kinematics,
    forward_velocity,
    kinetic_energy,
    m_eqx,
    n_x,
    pulley_angles,
    pulley_jacobian,
    scara_forward_kinematics,
    scara_inverse_kinematics,
    scara_jacobian,
    scara_joint_angles,
    structure_matrix,
    task_acceleration,
)

ASSETS = Path(__file__).resolve().parents[1] / "assets" / "cddr_scara"
PARAMS = TrevisaniParams()
DT = 1e-3  # [s] the MJCF timestep and the torque hold period
DURATION = 2.0  # [s]

# --- tolerances -----------------------------------------------------------------------------
# Regression bound of the rigid model. RK4's global error is about A·ωT·(ω dt)⁴/120 for the
# slowest-decaying mode: ω ≈ 3 rad/s (cable-tension stiffness Σ T_i/L_i ≈ 400 N/m on ≈ 45 kg),
# A ≈ 0.1 m, T = 2 s, dt = 1e-3 s gives ~1e-11 m; the reference (DOP853, rtol 1e-11) adds ~1e-10 m.
# 1e-6 m is the project-wide bound, four orders above both.
POSITION_TOL = 1e-6  # [m]
# The same bound carried through T = τ/r + (J/r²) L̈ + (c/r²) L̇ at ω ≈ 3 rad/s:
# (J/r²) ω² · 1e-6 + (c/r²) ω · 1e-6 ≈ 9.9·9e-6 + 123·3e-6 ≈ 4.6e-4 N.
TENSION_TOL = 5e-4  # [N]
# A pulley angle error is a cable length error over r: 1e-6 m / 9e-3 m.
PULLEY_ANGLE_TOL = POSITION_TOL / PARAMS.r  # [rad]
# SCARA joint angles: 1e-6 m at the tip over the shortest lever of J_k within the workspace
# (|det J_k| / max column norm ≥ 0.1 m), i.e. 1e-5 rad.
JOINT_ANGLE_TOL = 1e-5  # [rad]
# Geometry read back from the compiled MJCF: written with 16 significant digits.
GEOMETRY_TOL = 1e-12
# M_eqX, N_X against MuJoCo's mass matrix and bias: double round-off through two 2×2 inversions
# of J_k (condition number < 1e2 in the workspace) and a Schur complement; relative.
DYNAMICS_RTOL = 1e-9
# Central finite differences with step h = 1e-5: truncation ~h²·|∂³T| ≈ 1e-10 relative, round-off
# ~eps·|T|/h ≈ 1e-11 relative; both well below this relative bound.
FD_STEP = 1e-5
FD_RTOL = 1e-6

# Unilateral (slack_pulley) variant against the rigid analytic model. Its cables stretch by the
# softness of the tendon limit (solreflimit 2 ms, default solimplimit): measured ≤ 1.3e-5 m at
# ≈ 180 N, so the end-effector may deviate by that order; measured 2.2e-6 m over 2 s.
SLACK_STRETCH_TOL = 3e-5  # [m]
SLACK_POSITION_TOL = 5e-6  # [m]
# Once a cable has engaged (≥ 25 limit time constants, 50 ms), the limit force follows the rigid
# tension to ≈ 1e-4 of its value; measured ≤ 0.022 N at 70–181 N.
SLACK_SETTLE = 0.05  # [s]
SLACK_TENSION_TOL = 0.05  # [N]
# A slack cable carries exactly zero limit force; its slack must exceed the limit's stretch.
SLACK_MARGIN = 1e-4  # [m]


# --- helpers --------------------------------------------------------------------------------


def load(scene: str = "scene.xml") -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(ASSETS / scene))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.keyframe("home").id)
    mujoco.mj_forward(model, data)
    return model, data


def tendon_param(model: mujoco.MjModel, name: str, field: str) -> np.ndarray:
    """``model.tendon_<field>`` of tendon ``name``: MuJoCo 4.0.1's ``model.tendon(name)`` view
    lacks the tendon parameters, so they are read from the model arrays by the tendon's id."""
    return np.atleast_1d(getattr(model, f"tendon_{field}")[model.tendon(name).id])


def custom_text(model: mujoco.MjModel, name: str) -> str:
    """A ``<custom><text>`` value (MuJoCo has no named view for these)."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    assert i >= 0, f"missing <text name={name!r}>"
    adr, size = model.text_adr[i], model.text_size[i]
    return bytes(model.text_data[adr : adr + size]).rstrip(b"\0").decode()


def set_task_state(
    model: mujoco.MjModel, data: mujoco.MjData, X: np.ndarray, V: np.ndarray, branch: int = 1
) -> None:
    """Place the SCARA tip at X [m] with velocity V [m/s] (wrist at rest in the world)."""
    q = scara_joint_angles(PARAMS, X, branch)
    phi = scara_inverse_kinematics(PARAMS, X, branch)
    w = np.linalg.solve(scara_jacobian(PARAMS, phi), V)  # absolute link rates
    data.joint("scara_shoulder").qpos = q[0]
    data.joint("scara_elbow").qpos = q[1]
    data.joint("scara_wrist").qpos = -(q[0] + q[1])
    data.joint("scara_shoulder").qvel = w[0]
    data.joint("scara_elbow").qvel = w[1] - w[0]
    data.joint("scara_wrist").qvel = -w[1]
    mujoco.mj_forward(model, data)


def scara_dofs(model: mujoco.MjModel) -> np.ndarray:
    return np.array(
        [model.joint(n).dofadr[0] for n in ("scara_shoulder", "scara_elbow", "scara_wrist")]
    )


def site_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """∂X/∂q of platform_center, (2, nv)."""
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, model.site("platform_center").id)
    return jacp[:2]


def tendon_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    return np.array([dense[model.tendon(f"cable_{i}").id] for i in range(1, 5)])


def task_position(data: mujoco.MjData) -> np.ndarray:
    return data.site("platform_center").xpos[:2].copy()


def rigid_tensions(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Cable tensions of the rigid model [N]: T = −gear·τ + a L̈ + b L̇ from MuJoCo's own motion.

    a, b, gear are the tendon armature, damping and actuator gear of the MJCF; L̈ comes from the
    platform acceleration MuJoCo computes (mj_rnePostConstraint), L̇ from ten_velocity.
    """
    mujoco.mj_rnePostConstraint(model, data)
    sid = model.site("platform_center").id
    acc6 = np.zeros(6)
    vel6 = np.zeros(6)
    mujoco.mj_objectAcceleration(model, data, mujoco.mjtObj.mjOBJ_SITE, sid, acc6, 0)
    mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_SITE, sid, vel6, 0)
    a, v = acc6[3:5], vel6[3:5]
    tensions = np.zeros(4)
    for k in range(4):
        name = f"cable_{k + 1}"
        act = model.actuator(f"winch_{k + 1}")
        d = data.site(f"attachment_{k + 1}").xpos[:2] - data.site(f"anchor_{k + 1}").xpos[:2]
        length = np.linalg.norm(d)
        u = d / length
        l_ddot = u @ a + (v @ v - (u @ v) ** 2) / length
        l_dot = data.tendon(f"cable_{k + 1}").velocity[0]
        tensions[k] = (
            -act.gear[0] * data.actuator(f"winch_{k + 1}").ctrl[0]
            + tendon_param(model, name, "armature")[0] * l_ddot
            + tendon_param(model, name, "damping")[0] * l_dot
        )
    return tensions


def slack_tensions(data: mujoco.MjData) -> np.ndarray:
    return np.array([data.sensor(f"cable_{i}_tension").data[0] for i in range(1, 5)])


def constant_torques(t: float) -> np.ndarray:
    """Unequal constant torques [N·m]: the end-effector settles at an off-centre equilibrium."""
    return np.array([1.0, 1.6, 0.6, 1.2])


def sinusoidal_torques(t: float) -> np.ndarray:
    """Torques [N·m] at 1 Hz, a quarter period apart, around a positive mean (cables stay taut)."""
    return np.array([1.0, 1.3, 0.8, 1.1]) + 0.6 * np.sin(2 * np.pi * t + np.arange(4) * np.pi / 2)


def slack_torques(t: float) -> np.ndarray:
    """Constant torques, but pulley 3 pays out (−1 N·m) during 0.4–0.6 s: cable 3 goes slack
    (measured: slack from 0.400 s to 0.775 s, up to 7 cm) and is reeled in taut again."""
    tau = np.array([1.0, 1.3, 0.8, 1.1])
    if 0.4 <= t < 0.6:
        tau[2] = -1.0
    return tau


PROFILES = {"constant": constant_torques, "sinusoidal": sinusoidal_torques, "slack": slack_torques}


@cache
def analytic_run(profile: str, duration: float) -> dict[str, np.ndarray]:
    """Rigid analytic model from home (X = 0, at rest) under the profile's ZOH torques."""
    model = TrevisaniModel(PARAMS)
    model.set_state([0.0, 0.0], [0.0, 0.0])
    torques = np.array([PROFILES[profile](k * DT) for k in range(round(duration / DT))])
    states = model.simulate(torques, DT)[1:]
    return {
        "X": np.array([s.task_position for s in states]),
        "tension": np.array([s.tension for s in states]),
        "beta": np.array([s.motor_angle for s in states]),
        "q": np.array([s.passive_joint_angle for s in states]),
    }


@cache
def mujoco_run(scene: str, profile: str, duration: float) -> dict[str, np.ndarray]:
    """MuJoCo from the home keyframe under the same torques; values read after each step."""
    model, data = load(scene)
    rigid = scene == "scene.xml"
    out: dict[str, list[np.ndarray]] = {k: [] for k in ("X", "tension", "beta", "q", "slack")}
    for k in range(round(duration / DT)):
        tau = PROFILES[profile](k * DT)
        for i in range(4):
            data.actuator(f"winch_{i + 1}").ctrl = tau[i]
        mujoco.mj_step(model, data)
        mujoco.mj_forward(model, data)  # derived quantities at the new state, same ctrl
        out["X"].append(task_position(data))
        out["q"].append(
            np.array([data.joint("scara_shoulder").qpos[0], data.joint("scara_elbow").qpos[0]])
        )
        lengths = np.array(
            [
                np.linalg.norm(data.site(f"attachment_{i}").xpos - data.site(f"anchor_{i}").xpos)
                for i in range(1, 5)
            ]
        )
        out["beta"].append((PARAMS.L0 - lengths) / PARAMS.r)
        if rigid:
            out["tension"].append(rigid_tensions(model, data))
        else:
            out["tension"].append(slack_tensions(data))
            payout = np.array([data.joint(f"winch_{i}").qpos[0] for i in range(1, 5)])
            out["slack"].append(PARAMS.L0 + payout - lengths)  # > 0 slack, < 0 stretch
    return {k: np.array(v) for k, v in out.items()}


def wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def workspace_points(n: int, seed: int) -> np.ndarray:
    """Random end-effector positions [m], shape (n, 2), at least 5 cm inside the rectangle."""
    rng = np.random.default_rng(seed)
    half = np.array([PARAMS.L_B / 2 - 0.05, PARAMS.L_A / 2 - 0.05])
    return rng.uniform(-half, half, size=(n, 2))


# --- model geometry -------------------------------------------------------------------------


@pytest.mark.parametrize("scene", ["scene.xml", "scene_slack.xml"])
def test_mjcf_matches_paper_parameters(scene: str) -> None:
    model, data = load(scene)
    p = PARAMS
    for i in range(4):
        np.testing.assert_allclose(
            data.site(f"anchor_{i + 1}").xpos, [*p.anchors[i], 0.0], atol=GEOMETRY_TOL
        )
    # SCARA base at {1} = (0, −L_A/2); link lengths from the joint positions
    link1, link2, plat = (data.body(n) for n in ("scara_link_1", "scara_link_2", "platform"))
    np.testing.assert_allclose(link1.xpos, [*p.base, 0.0], atol=GEOMETRY_TOL)
    assert np.linalg.norm(link2.xpos - link1.xpos) == pytest.approx(p.z1, abs=GEOMETRY_TOL)
    assert np.linalg.norm(plat.xpos - link2.xpos) == pytest.approx(p.z2, abs=GEOMETRY_TOL)
    # masses, centres of mass at mid-link, I = M z²/12 about z
    for name, z, inertia in (
        ("scara_link_1", p.z1, p.link_inertia[0]),
        ("scara_link_2", p.z2, p.link_inertia[1]),
    ):
        body = model.body(name)
        assert body.mass[0] == pytest.approx(p.link_mass, abs=GEOMETRY_TOL)
        np.testing.assert_allclose(body.ipos, [z / 2, 0, 0], atol=GEOMETRY_TOL)
        assert body.inertia[2] == pytest.approx(inertia, abs=GEOMETRY_TOL)
    assert model.body("platform").mass[0] == pytest.approx(p.m, abs=GEOMETRY_TOL)
    np.testing.assert_allclose(model.body("platform").ipos, 0.0, atol=GEOMETRY_TOL)
    for i in range(1, 5):
        np.testing.assert_allclose(
            data.site(f"attachment_{i}").xpos, data.site("platform_center").xpos, atol=0
        )
    # every hinge along z, so gravity (−z) does no work
    for j in ("scara_shoulder", "scara_elbow", "scara_wrist"):
        np.testing.assert_allclose(model.joint(j).axis, [0, 0, 1], atol=0)
    # pulley reflected onto the cable (rigid) or onto the spool slide (slack)
    drive = "rigid_pulley" if scene == "scene.xml" else "slack_pulley"
    for i in range(1, 5):
        act = model.actuator(f"winch_{i}")
        assert act.gear[0] == pytest.approx(-1 / p.r, rel=GEOMETRY_TOL)
        np.testing.assert_allclose(act.ctrlrange, [-p.tau_max, p.tau_max], atol=0)
        assert act.ctrllimited[0] == 1
        cable = f"cable_{i}"
        if drive == "rigid_pulley":
            armature = tendon_param(model, cable, "armature")[0]
            damping = tendon_param(model, cable, "damping")[0]
            assert tendon_param(model, cable, "limited")[0] == 0
        else:
            armature = model.joint(f"winch_{i}").armature[0]
            damping = model.joint(f"winch_{i}").damping[0]
            assert tendon_param(model, cable, "armature")[0] == 0
            assert tendon_param(model, cable, "damping")[0] == 0
            assert tendon_param(model, cable, "limited")[0] == 1
            d0 = model.numeric("cablesim_spool_offset").data[0]
            np.testing.assert_allclose(
                tendon_param(model, cable, "range"), [0, d0 + p.L0], rtol=GEOMETRY_TOL
            )
            assert tendon_param(model, cable, "solref_lim")[0] >= 2 * model.opt.timestep
            assert (
                model.sensor(f"cable_{i}_tension").type[0] == mujoco.mjtSensor.mjSENS_TENDONLIMITFRC
            )
        assert armature == pytest.approx(p.J / p.r**2, rel=GEOMETRY_TOL)
        assert damping == pytest.approx(p.c / p.r**2, rel=GEOMETRY_TOL)
    # metadata
    assert custom_text(model, "cablesim_drive") == drive
    assert custom_text(model, "cablesim_task") == "planar_translational"
    assert model.numeric("cablesim_winch_radius").data[0] == p.r
    assert model.numeric("cablesim_winch_inertia").data[0] == p.J
    assert model.numeric("cablesim_winch_damping").data[0] == p.c
    np.testing.assert_allclose(model.numeric("cablesim_reference_length").data, [p.L0] * 4)
    # home: end-effector at {0}, every cable at L0, elbow branch +1
    np.testing.assert_allclose(task_position(data), 0.0, atol=GEOMETRY_TOL)
    np.testing.assert_allclose(
        data.joint("scara_elbow").qpos, scara_joint_angles(p, [0, 0], 1)[1], atol=GEOMETRY_TOL
    )
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4
    assert model.opt.timestep == DT


# --- kinematics -----------------------------------------------------------------------------


def test_tendon_jacobian_matches_analytic_and_finite_differences() -> None:
    model, data = load()
    dofs = scara_dofs(model)[:2]
    for X in workspace_points(20, seed=1):
        set_task_state(model, data, X, np.zeros(2))
        # L̇ = J_ten q̇ and Ẋ = J_site q̇ on the shoulder/elbow dofs (the wrist moves neither)
        j_task = tendon_jacobian(model, data)[:, dofs] @ np.linalg.inv(
            site_jacobian(model, data)[:, dofs]
        )
        j_analytic = cable_jacobian(PARAMS, X)
        np.testing.assert_allclose(j_task, j_analytic, atol=DYNAMICS_RTOL)
        np.testing.assert_allclose(
            [data.tendon(f"cable_{i}").length[0] for i in range(1, 5)],
            cable_lengths(PARAMS, X),
            atol=GEOMETRY_TOL,
        )
        fd = np.column_stack(
            [
                (cable_lengths(PARAMS, X + FD_STEP * e) - cable_lengths(PARAMS, X - FD_STEP * e))
                / (2 * FD_STEP)
                for e in np.eye(2)
            ]
        )
        np.testing.assert_allclose(j_analytic, fd, atol=FD_RTOL)
        np.testing.assert_allclose(pulley_jacobian(PARAMS, X), -j_analytic / PARAMS.r)
        np.testing.assert_allclose(structure_matrix(PARAMS, X), -j_analytic.T)


@pytest.mark.parametrize("branch", [1, -1])
def test_scara_and_cable_kinematics_round_trip(branch: int) -> None:
    model, data = load()
    for X in workspace_points(30, seed=2):
        phi = scara_inverse_kinematics(PARAMS, X, branch)
        np.testing.assert_allclose(scara_forward_kinematics(PARAMS, phi), X, atol=GEOMETRY_TOL)
        assert branch * (phi[1] - phi[0]) > 0
        # MuJoCo places the tip at X from the same joint angles
        set_task_state(model, data, X, np.zeros(2), branch)
        np.testing.assert_allclose(task_position(data), X, atol=GEOMETRY_TOL)
        # eq. (3): X from the pulley angles of cables 1 and 2, which eq. (6) gives from X
        beta = pulley_angles(PARAMS, X)
        np.testing.assert_allclose(forward_kinematics(PARAMS, beta[:2]), X, atol=GEOMETRY_TOL)
        # eq. (8) inverts eq. (7)
        V = np.array([0.3, -0.2])
        np.testing.assert_allclose(
            forward_velocity(PARAMS, X, pulley_jacobian(PARAMS, X)[:2] @ V), V, atol=GEOMETRY_TOL
        )


# --- dynamics (eq. 25) ----------------------------------------------------------------------


def test_task_dynamics_match_mujoco_mass_matrix_and_bias() -> None:
    """M_eqX/r and N_X/r against mj_fullM and qfrc_bias − qfrc_passive mapped to task space."""
    model, data = load()
    rng = np.random.default_rng(3)
    dofs = scara_dofs(model)
    a, b = dofs[:2], dofs[2:]
    for X in workspace_points(15, seed=4):
        V = rng.uniform(-1.0, 1.0, size=2)
        set_task_state(model, data, X, V)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        # the wrist carries no torque: eliminate it (Schur complement) to get the 2-dof dynamics
        bias = data.qfrc_bias - data.qfrc_passive  # Coriolis/centrifugal + pulley friction
        m_ab_inv = full[np.ix_(a, b)] @ np.linalg.inv(full[np.ix_(b, b)])
        m_eff = full[np.ix_(a, a)] - m_ab_inv @ full[np.ix_(b, a)]
        b_eff = bias[a] - m_ab_inv @ bias[b]
        # Ẍ = J q̈ + J̇ q̇ with J, J̇ of the platform_center site from MuJoCo
        jac = site_jacobian(model, data)
        jdot = np.zeros((3, model.nv))
        mujoco.mj_jacDot(
            model, data, jdot, None, data.site("platform_center").xpos, model.body("platform").id
        )
        j_inv = np.linalg.inv(jac[:, a])
        m_task = j_inv.T @ m_eff @ j_inv
        n_task = j_inv.T @ (b_eff - m_eff @ j_inv @ (jdot[:2] @ data.qvel))
        np.testing.assert_allclose(m_eqx(PARAMS, X) / PARAMS.r, m_task, rtol=DYNAMICS_RTOL)
        scale = np.abs(n_task).max()
        np.testing.assert_allclose(n_x(PARAMS, X, V) / PARAMS.r, n_task, atol=DYNAMICS_RTOL * scale)
        # and the forward dynamics: MuJoCo's qacc under torques, mapped to Ẍ
        tau = rng.uniform(0.5, 2.0, size=4)
        for i in range(4):
            data.actuator(f"winch_{i + 1}").ctrl = tau[i]
        mujoco.mj_forward(model, data)
        acc = jac @ data.qacc + jdot[:2] @ data.qvel
        np.testing.assert_allclose(
            task_acceleration(PARAMS, X, V, tau), acc, atol=DYNAMICS_RTOL * np.abs(acc).max()
        )
        # eq. (25) itself: S τ = M_eqX Ẍ + N_X
        np.testing.assert_allclose(
            structure_matrix(PARAMS, X) @ tau,
            m_eqx(PARAMS, X) @ acc + n_x(PARAMS, X, V),
            atol=DYNAMICS_RTOL * np.abs(structure_matrix(PARAMS, X) @ tau).max(),
        )


def test_task_dynamics_match_lagrangian_finite_differences() -> None:
    """M_eqX and N_X from the kinetic energy computed body by body (Euler–Lagrange, FD)."""
    p = PARAMS
    rng = np.random.default_rng(5)

    def mass(X: np.ndarray) -> np.ndarray:
        # T = ½ ẊᵀMẊ: M_ij = T(e_i + e_j) − T(e_i) − T(e_j), exact up to round-off
        e = np.eye(2)
        m = np.empty((2, 2))
        for i in range(2):
            for j in range(2):
                m[i, j] = (
                    kinetic_energy(p, X, e[i] + e[j])
                    - kinetic_energy(p, X, e[i])
                    - kinetic_energy(p, X, e[j])
                )
        return m

    for X in workspace_points(10, seed=6):
        V = rng.uniform(-1.0, 1.0, size=2)
        m = mass(X)
        np.testing.assert_allclose(m_eqx(p, X) / p.r, m, rtol=FD_RTOL)
        # N = (dM/dt) Ẋ − ∂T/∂X + ∂D/∂Ẋ with the pulley dissipation D = ½ c |β̇|²
        dm_dt = (mass(X + FD_STEP * V) - mass(X - FD_STEP * V)) / (2 * FD_STEP)
        dt_dx = np.array(
            [
                (kinetic_energy(p, X + FD_STEP * e, V) - kinetic_energy(p, X - FD_STEP * e, V))
                / (2 * FD_STEP)
                for e in np.eye(2)
            ]
        )
        pj = pulley_jacobian(p, X)
        n_fd = dm_dt @ V - dt_dx + p.c * pj.T @ (pj @ V)
        np.testing.assert_allclose(n_x(p, X, V) / p.r, n_fd, atol=FD_RTOL * np.abs(n_fd).max())


# --- regression: MuJoCo against the analytic model ------------------------------------------


@pytest.mark.parametrize("profile", ["constant", "sinusoidal"])
def test_rigid_model_tracks_analytic_model(profile: str) -> None:
    ref = analytic_run(profile, DURATION)
    sim = mujoco_run("scene.xml", profile, DURATION)
    # the run must actually move the end-effector, or the comparison proves little
    assert np.abs(ref["X"]).max() > 0.03
    pos_err = np.abs(sim["X"] - ref["X"]).max()
    ten_err = np.abs(sim["tension"] - ref["tension"]).max()
    print(f"{profile}: position error {pos_err:.2e} m, tension error {ten_err:.2e} N")
    assert pos_err <= POSITION_TOL
    assert ten_err <= TENSION_TOL
    assert ref["tension"].min() > 0  # all cables taut: the rigid model is valid throughout
    np.testing.assert_allclose(sim["beta"], ref["beta"], atol=PULLEY_ANGLE_TOL)
    np.testing.assert_allclose(wrap(sim["q"] - ref["q"]), 0.0, atol=JOINT_ANGLE_TOL)


def test_analytic_state_is_consistent() -> None:
    model = TrevisaniModel(PARAMS)
    X, V = np.array([0.1, -0.05]), np.array([0.2, 0.4])
    model.set_state(X, V, torque=[1.0, 2.0, 1.0, 30.0])
    s = model.state()
    assert s.cable_length.shape == (4,) and s.jacobian.shape == (4, 2)
    np.testing.assert_allclose(s.cable_velocity, s.jacobian @ V)
    np.testing.assert_allclose(s.motor_angle, pulley_angles(PARAMS, X))
    np.testing.assert_allclose(s.motor_velocity, -s.cable_velocity / PARAMS.r)
    np.testing.assert_allclose(s.position, [*X, 0.0])
    np.testing.assert_allclose(s.cable_rest_length, s.cable_length)
    np.testing.assert_allclose(
        scara_forward_kinematics(PARAMS, [s.passive_joint_angle[0], s.passive_joint_angle.sum()]), X
    )
    # eq. (17) with the torque saturated (30 → 20 N·m) and β̈ from central second differences of β
    # along X(t ± h) = X ± V h + ½ Ẍ h² (the jerk terms cancel), Richardson-extrapolated over
    # h and h/2 so that the O(h²) truncation (≈ 1e-2 relative at |Ẍ| ≈ 40 m/s²) drops out.
    tau = np.array([1.0, 2.0, 1.0, PARAMS.tau_max])
    acc = task_acceleration(PARAMS, X, V, tau)

    def second_difference(h: float) -> np.ndarray:
        ahead = pulley_angles(PARAMS, X + V * h + 0.5 * acc * h**2)
        behind = pulley_angles(PARAMS, X - V * h + 0.5 * acc * h**2)
        return (ahead + behind - 2 * pulley_angles(PARAMS, X)) / h**2

    h = 2e-3
    beta_ddot = (4 * second_difference(h / 2) - second_difference(h)) / 3
    expected = (tau - PARAMS.J * beta_ddot - PARAMS.c * s.motor_velocity) / PARAMS.r
    np.testing.assert_allclose(s.tension, expected, rtol=FD_RTOL)


# --- unilateral variant ---------------------------------------------------------------------


def test_slack_variant_matches_rigid_model_while_taut() -> None:
    ref = analytic_run("sinusoidal", DURATION)
    sim = mujoco_run("scene_slack.xml", "sinusoidal", DURATION)
    settled = slice(round(SLACK_SETTLE / DT), None)
    pos_err = np.abs(sim["X"] - ref["X"]).max()
    ten_err = np.abs(sim["tension"][settled] - ref["tension"][settled]).max()
    stretch = -sim["slack"].min()
    print(
        f"slack variant, taut: position {pos_err:.2e} m, tension {ten_err:.2e} N, "
        f"stretch {stretch:.2e} m"
    )
    assert pos_err <= SLACK_POSITION_TOL
    assert ten_err <= SLACK_TENSION_TOL
    assert 0 < stretch <= SLACK_STRETCH_TOL
    assert sim["tension"][settled].min() > 0


def test_slack_variant_cable_goes_slack() -> None:
    duration = 1.2
    ref = analytic_run("slack", duration)
    sim = mujoco_run("scene_slack.xml", "slack", duration)
    t = DT * (1 + np.arange(round(duration / DT)))
    slack_phase = (t > 0.41) & (t < 0.75)
    # pulley 3 pays out faster than the end-effector can follow: cable 3 is slack, carries nothing
    assert np.all(sim["tension"][slack_phase, 2] == 0.0)
    assert sim["slack"][slack_phase, 2].max() > SLACK_MARGIN
    assert np.all(sim["tension"][slack_phase][:, [0, 1, 3]] > 0)
    # a rigid cable would have to push there: the unilateral model is what makes it physical
    assert ref["tension"][(t > 0.41) & (t < 0.6), 2].max() < 0
    # before the pay-out both models agree; after it cable 3 re-engages and pulls again
    before = (t > SLACK_SETTLE) & (t < 0.4)
    np.testing.assert_allclose(sim["X"][before], ref["X"][before], atol=SLACK_POSITION_TOL)
    assert np.all(sim["tension"][t > 1.0, 2] > 0)
