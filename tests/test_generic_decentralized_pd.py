"""The decentralised PD on spatial robots that are not paper 002's.

Its platform model (:mod:`cablesim.bridges.spatial_platform`: any m cables, the centre of mass
anywhere on the platform, a full inertia tensor) is checked against MuJoCo's own mass matrix and
bias forces and against paper 002's model on the KNTU robot; the law runs closed loops on a
variant of ``tests/assets/box_spatial`` whose platform has its centre of mass off the reference
point and a rotated anisotropic inertia (line and circle: tracking and tensions within bounds
derived from the trajectory, the gains and the platform's mass matrix; the compiled and Python
loops log the same; ``--compare`` against the generic Newton–Euler plant); ``fits`` accepts the
imported spatial force robots and refuses the others with the reason.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cablesim.analytic.kntu import dynamics_terms as kntu_dynamics_terms
from cablesim.assets import available_robots
from cablesim.bridges import kntu_cdrpm, spatial_platform
from cablesim.control.decentralized_pd import DecentralizedPD, rotation_error
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.runner import RunResult, prepare_run, run_scenario
from cablesim.scenario import load_scenario
from cablesim.trajectories.factory import trajectory_from_dict

ASSETS = Path(__file__).resolve().parent / "assets"
BOX = ASSETS / "box_spatial"
REPO = Path(__file__).resolve().parents[1]

# MuJoCo's composite-rigid-body mass matrix and RNE bias against the closed forms: the same
# quantities by other operations, a few ulps of the largest entry (~80 N of weight): 1e-11.
MODEL_TOL = 1e-11  # [kg, kg·m, kg·m², N, N·m] relative to the largest entry
# Paper 002's model (numpy, BLAS products) and the generic one (scalar loops) on the KNTU robot:
# the same sums in other orders, a few ulps of the largest entry; 1e-13 of it leaves room.
KNTU_TOL = 1e-13
# The foundation bound of MuJoCo against an analytic model for rigid, massless force-controlled
# cables (tests/test_compare_scenarios.py, tests/test_generic_robots.py: 1e-6 m).
COMPARE_POSITION_TOL = 1e-6  # [m]
COMPARE_ORIENTATION_TOL = 1e-6  # [rad]
# Horizon of the comparison [s] (the analytic plant takes ~10 ms per period here).
COMPARE_HORIZON = 0.3
# The Python and the compiled loop: the same operations in another order, well within 1e-8 m.
LOOP_POSITION_TOL = 1e-8  # [m]

#: the box platform with its centre of mass 5.4 cm off platform_center and a rotated,
#: anisotropic inertia (MuJoCo normalises the quaternion)
OFFSET_INERTIAL = (
    '<inertial pos="0.03 -0.02 0.04" quat="0.9 0.2 -0.3 0.25" mass="8" '
    'diaginertia="0.04 0.06 0.09"/>'
)


def _offset_box(tmp_path: Path) -> Path:
    """tests/assets/box_spatial with :data:`OFFSET_INERTIAL`, its scenarios next to it."""
    tmp_path.mkdir(parents=True, exist_ok=True)
    xml = (BOX / "box_spatial.xml").read_text(encoding="utf-8")
    old = '<inertial pos="0 0 0" mass="8" diaginertia="0.06 0.06 0.06"/>'
    assert xml.count(old) == 1
    (tmp_path / "box_spatial.xml").write_text(xml.replace(old, OFFSET_INERTIAL), encoding="utf-8")
    (tmp_path / "scene.xml").write_text(
        (BOX / "scene.xml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    for name in ("line", "circle"):
        text = (BOX / f"{name}.toml").read_text(encoding="utf-8")
        (tmp_path / f"{name}.toml").write_text(text, encoding="utf-8")
    return tmp_path


# ------------------------------------------------------------------------ the platform model
def _mujoco_terms(robot: Robot, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """(pose p, q; twist v, ω in world axes; M and h mapped to that twist) from MuJoCo at a
    random pose and twist: mj_fullM and qfrc_bias are in the free joint's coordinates (v of the
    body origin in world axes, ω in body axes), ν = T q̇ with T = diag(1, R), so M = T⁻ᵀ M_q T⁻¹
    and h = T⁻ᵀ h_q (Ṫ q̇ = (0, ω × ω) = 0)."""
    model, data = robot.model, robot.data
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    adr = model.jnt_qposadr[model.joint("platform_free").id]
    dof = model.jnt_dofadr[model.joint("platform_free").id]
    data.qpos[adr : adr + 3] = rng.normal(scale=0.05, size=3)
    data.qpos[adr + 3 : adr + 7] = q
    data.qvel[dof : dof + 6] = rng.normal(size=6)
    mujoco.mj_forward(model, data)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    rows = slice(dof, dof + 6)
    R = data.xmat[model.body("platform").id].reshape(3, 3)
    Tinv = np.eye(6)
    Tinv[3:, 3:] = R.T
    M = Tinv.T @ full[rows, rows] @ Tinv
    h = Tinv.T @ data.qfrc_bias[rows]
    center = data.site("platform_center")
    assert np.max(np.abs(center.xpos - data.xpos[model.body("platform").id])) == 0.0
    v = data.qvel[dof : dof + 3].copy()
    w = R @ data.qvel[dof + 3 : dof + 6]
    return data.qpos[adr : adr + 3].copy(), q, v, w, M, h


def _payload_box(tmp_path: Path) -> Path:
    """The offset box carrying a 2 kg payload body welded below it (its own rotated inertia)."""
    folder = _offset_box(tmp_path)
    path = folder / "box_spatial.xml"
    xml = path.read_text(encoding="utf-8")
    payload = (
        '<body name="payload" pos="0.05 0.02 -0.12" quat="0.8 0.0 0.6 0.0">'
        '<inertial pos="0.01 0 0.02" mass="2" diaginertia="0.004 0.006 0.01"/></body>'
    )
    assert xml.count(OFFSET_INERTIAL) == 1
    path.write_text(xml.replace(OFFSET_INERTIAL, OFFSET_INERTIAL + payload), encoding="utf-8")
    return path


@pytest.mark.parametrize("which", ["offset_box", "payload_box", "caspr_cogiro", "caspr_ipanema_1"])
def test_the_model_is_mujocos_rigid_body(which: str, tmp_path: Path) -> None:
    """M(x) and h(x, ν) of the spatial platform model (centre of mass off P, full inertia
    tensor, bodies welded to the platform) against MuJoCo's mj_fullM and qfrc_bias at random
    poses and twists."""
    names = {
        "offset_box": lambda: str(_offset_box(tmp_path) / "box_spatial.xml"),
        "payload_box": lambda: str(_payload_box(tmp_path)),
    }
    name = names[which]() if which in names else which
    robot = Robot.load(name)
    prm = spatial_platform.params_from_robot(robot)
    if which != "caspr_ipanema_1":
        assert np.linalg.norm(prm.com) > 0.03  # the terms the paper's model lacks are there
    rng = np.random.default_rng(7)
    for _ in range(5):
        p, q, v, w, M_ref, h_ref = _mujoco_terms(robot, rng)
        _, M, h = spatial_platform.dynamics_terms(prm, p, q, v, w, False, False)
        scale = max(1.0, float(np.max(np.abs(M_ref))))
        assert np.max(np.abs(M - M_ref)) <= MODEL_TOL * scale
        scale = max(1.0, float(np.max(np.abs(h_ref))))
        assert np.max(np.abs(h - h_ref)) <= MODEL_TOL * scale


@pytest.mark.parametrize("cable_weight", [False, True])
def test_the_kntu_robot_gets_paper_002s_model(cable_weight: bool) -> None:
    """On kntu_cdrpm (G on P, one moment of inertia, cable rods on) the generic model is paper
    002's: the same parameters, the same M(x) and h(x, ν)."""
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": True, "cable_weight": cable_weight})
    prm = spatial_platform.params_from_robot(robot)
    kntu = kntu_cdrpm.params_from_robot(robot)
    np.testing.assert_array_equal(prm.anchors, kntu.anchors)
    np.testing.assert_array_equal(prm.attachments, kntu.attachments)
    np.testing.assert_array_equal(prm.inertia, kntu.inertia)
    assert prm.mass == kntu.M and prm.rho == kntu.rho > 0.0
    np.testing.assert_array_equal(prm.com, np.zeros(3))
    rng = np.random.default_rng(3)
    for _ in range(5):
        p = rng.normal(scale=0.2, size=3)
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        v, w = rng.normal(size=3), rng.normal(size=3)
        _, M, h = spatial_platform.dynamics_terms(prm, p, q, v, w, True, cable_weight)
        _, M_ref, h_ref = kntu_dynamics_terms(kntu, p, q, v, w, True, cable_weight)
        assert np.max(np.abs(M - M_ref)) <= KNTU_TOL * float(np.max(np.abs(M_ref)))
        assert np.max(np.abs(h - h_ref)) <= KNTU_TOL * float(np.max(np.abs(h_ref)))


# ------------------------------------------------------------------ closed loops, offset box
def _impulse_area(lam: float, kp: float, kd: float) -> float:
    """λ ∫|g| dt for the impulse response g of λ ÿ + k_d ẏ + k_p y = δ:
    λ coth(πζ/(2√(1 − ζ²)))/k_p under-damped, λ/k_p otherwise (g ≥ 0)."""
    zeta = kd / (2.0 * math.sqrt(kp * lam))
    if zeta >= 1.0:
        return lam / kp
    return lam / math.tanh(math.pi * zeta / (2.0 * math.sqrt(1.0 - zeta**2))) / kp


def _modes(robot: Robot) -> np.ndarray:
    """Eigenvalues λ_k of the platform's mass matrix M (6, 6) (no cable rods: a rigid body's M
    is T M_body Tᵀ with T = diag(R, R) orthogonal, so they do not depend on the pose)."""
    prm = spatial_platform.params_from_robot(robot)
    M = spatial_platform.mass_matrix(prm, np.zeros(3), np.array([1.0, 0, 0, 0]), False)
    return np.linalg.eigvalsh(M)


def _envelope(lam: float, kp: float, kd: float, s: np.ndarray) -> np.ndarray:
    """sup_{s' ≥ s} λ|g(s')| for the impulse response g of λ ÿ + k_d ẏ + k_p y = δ, s ≥ 0 [s]:
    e^{−σ s}/ω_d under-damped (λ|g| = e^{−σs}|sin ω_d s|/ω_d); λ g(max(s, t*)) otherwise (g ≥ 0
    rises to its peak at t*, then falls)."""
    disc = kd * kd - 4.0 * lam * kp
    sigma = kd / (2.0 * lam)
    if disc < 0.0:
        return np.exp(-sigma * s) / (math.sqrt(-disc) / (2.0 * lam))
    if disc == 0.0:
        u = np.maximum(s, 1.0 / sigma)
        return u * np.exp(-sigma * u)
    s1 = (-kd + math.sqrt(disc)) / (2.0 * lam)
    s2 = (-kd - math.sqrt(disc)) / (2.0 * lam)
    u = np.maximum(s, math.log(s2 / s1) / (s1 - s2))
    return (np.exp(s1 * u) - np.exp(s2 * u)) / (s1 - s2)


def tracking_bound(scenario: object, robot: Robot, piecewise: bool = False) -> float:
    """Bound on |e| (position [m] and rotation [rad] together) of the decentralised PD with an
    exact model, equal gains on the six axes, one trajectory point per period T.

    In the eigenbasis of M (M = Q Λ Qᵀ, Q orthogonal; K_p, K_d multiples of 1), η = Qᵀ e obeys
    λ_k η̈_k + k_d η̇_k + k_p η_k = (Qᵀ f)_k for the force the law misses, so |e| = |η|.
    - ``piecewise`` (LSPB pieces, piecewise-constant acceleration): a jump Δa_j at t_j inside a
      period makes the held feed-forward miss M Δa_j for at most that period, and the reference
      carried half a period ahead at the old acceleration misses by (h Δa_j, ½ h² Δa_j),
      h = T/2, through K_d and K_p: per mode an impulse of at most T λ_k |Δa_jk| c_k,
      c_k = 1 + (k_d h + ½ k_p h²)/λ_k, felt from t_j + T on. With E_k(s) the envelope of
      λ_k|g_k| (:func:`_envelope`), |η_k(t)| ≤ T c_k Σ_j |Δa_jk| E_k(t − t_j − T), and by
      Minkowski |e(t)| ≤ T Σ_j |Δa_j| max_k c_k E_k(t − t_j − T) (E at 0 for t < t_j + T).
    - smooth trajectories: the feed-forward misses M δa with |δa| ≤ (T/2) max|jerk| on average
      over the period, so |η_k| ≤ (T/2) |jerk_k| λ_k ∫|g_k|, |e| ≤ (T/2) max|jerk| max_k
      λ_k ∫|g_k|.
    """
    cfg = scenario.controller_config  # type: ignore[attr-defined]
    kp, kd = float(cfg["kp"]), float(cfg["kd"])
    T = float(scenario.period)  # type: ignore[attr-defined]
    spec = scenario.file.trajectory  # type: ignore[attr-defined]
    modes = _modes(robot)
    traj = trajectory_from_dict(spec)
    duration = float(spec["duration"]) if "duration" in spec else float(spec["times"][-1])
    dt = 1e-4
    t = np.arange(dt, duration - dt, dt)
    acc = np.array(
        [
            np.concatenate((p.acceleration, p.angular_acceleration))
            for p in (traj.evaluate(float(s)) for s in t)
        ]
    )
    steps = np.linalg.norm(np.diff(acc, axis=0), axis=1)
    if not piecewise:
        jerk = float(np.max(steps) / dt)
        return 0.5 * T * jerk * max(_impulse_area(lam, kp, kd) for lam in modes)
    # the start and end of the trajectory are jumps from and to rest too
    first = np.linalg.norm(acc[0])
    last = np.linalg.norm(acc[-1])
    size = np.concatenate(((first,), steps, (last,)))
    when = np.concatenate(((0.0,), t[:-1] + 0.5 * dt, (duration,)))
    keep = size > 1e-9 * float(np.max(size))
    size, when = size[keep], when[keep]
    h = 0.5 * T
    grid = np.arange(0.0, duration + 2.0, 1e-3)
    worst = 0.0
    for lam in modes:
        c = 1.0 + (kd * h + 0.5 * kp * h * h) / lam
        lag = np.maximum(grid[:, None] - when[None, :] - T, 0.0)
        felt = grid[:, None] >= when[None, :] - T
        total = (np.where(felt, _envelope(lam, kp, kd, lag), 0.0) * size).sum(axis=1)
        worst = max(worst, float(np.max(c * total)))
    return T * worst


def _run(path: Path, out: Path, **kw: object) -> RunResult:
    result = run_scenario(load_scenario(path), out, quiet=True, **kw)  # type: ignore[arg-type]
    assert result.status == "completed", result.message
    return result


@pytest.mark.parametrize("name", ["line", "circle"])
def test_tracks_a_platform_with_its_centre_of_mass_off_the_reference_point(
    name: str, tmp_path: Path
) -> None:
    """The offset box: compiled loop, tracking and tensions within their derived bounds, the
    Python loop logs the same."""
    folder = _offset_box(tmp_path / "robot")
    path = folder / f"{name}.toml"
    scenario = load_scenario(path)
    robot = Robot.load(folder / "box_spatial.xml")
    fast = _run(path, tmp_path / "compiled", engine="compiled")
    assert fast.summary["engine"] == "compiled"
    s = fast.summary
    bound = tracking_bound(scenario, robot, scenario.file.trajectory["type"] == "lspb")
    assert 0.0 < s["max_position_error_m"] <= bound, (s["max_position_error_m"], bound)
    assert s["max_orientation_error_rad"] <= bound, (s["max_orientation_error_rad"], bound)
    # the coupling is there: translating the offset centre of mass takes a moment, so without
    # the centre-of-mass terms the platform would turn by more than the bound
    assert s["max_orientation_error_rad"] > 0.0
    # Tensions: the QP keeps each in [t_min, t_max] up to DAQP's primal tolerance, and the
    # force-controlled cables carry exactly the (clipped) command.
    cfg = scenario.controller_config
    t_min, t_max = float(cfg["tension"]["t_min"]), float(cfg["tension"]["t_max"])
    assert s["min_tension_n"] >= t_min - BOUND_TOL
    assert s["max_tension_n"] <= t_max
    assert s["infeasible_tension_steps"] == 0

    slow = _run(path, tmp_path / "python", engine="python")
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == len(b) > 0
    np.testing.assert_allclose(a["position"], b["position"], rtol=0.0, atol=LOOP_POSITION_TOL)


def test_the_paper_model_alone_would_not_track_the_offset_box(tmp_path: Path) -> None:
    """The bound above is not loose enough to pass without the new terms: the same circle under
    a controller whose model puts G on P with the mean moment of inertia leaves it."""
    folder = _offset_box(tmp_path / "robot")
    scenario = load_scenario(folder / "circle.toml")
    robot, state, trajectory, ctrl = prepare_run(scenario)
    assert isinstance(ctrl, DecentralizedPD)
    prm = ctrl.params
    ctrl.params = spatial_platform.SpatialPlatformParams(
        anchors=prm.anchors,
        attachments=prm.attachments,
        mass=prm.mass,
        com=np.zeros(3),
        inertia=np.trace(prm.inertia) / 3.0 * np.eye(3),
        rho=prm.rho,
        gravity=prm.gravity,
    )
    ctrl.reset(state)
    worst = 0.0
    for k in range(scenario.n_periods):
        t = k * scenario.period
        point = trajectory.evaluate(t)
        out = ctrl.compute(t, state, point)
        robot.step(np.asarray(out.command, dtype=float), scenario.steps_per_period)
        state = robot.state()
        ref = trajectory.evaluate(state.t)
        turn = rotation_error(ref.orientation, state.orientation)
        worst = max(worst, float(np.linalg.norm(state.position - ref.position)))
        worst = max(worst, float(np.linalg.norm(turn)))
    assert worst > tracking_bound(scenario, Robot.load(folder / "box_spatial.xml"))


def test_compare_the_offset_box_against_the_generic_plant(tmp_path: Path) -> None:
    """``--compare``: MuJoCo and the generic Newton–Euler plant under the decentralised PD agree
    within the foundation bounds on the offset platform."""
    from cablesim.analytic.generic import GenericPlatformModel
    from cablesim.plants import analytic_plant

    folder = _offset_box(tmp_path / "robot")
    scenario = load_scenario(folder / "circle.toml")
    robot, *_ = prepare_run(scenario)
    assert isinstance(analytic_plant(robot), GenericPlatformModel)
    result = run_scenario(
        scenario, tmp_path / "out", quiet=True, duration=COMPARE_HORIZON, compare=True
    )
    assert result.status == "completed", result.message
    dev = result.comparison
    assert dev is not None, result.summary.get("comparison")
    assert 0.0 < dev["position"] <= COMPARE_POSITION_TOL
    assert dev["orientation"] <= COMPARE_ORIENTATION_TOL


# ------------------------------------------------------------------------------------- fits
def test_fits_the_imported_spatial_force_robots_and_refuses_the_others() -> None:
    """Every imported spatial robot on force-controlled cables is accepted and its model built;
    every other robot is refused with the reason (drive and task, or the cable count)."""
    accepted = refused = 0
    for name in available_robots():
        if not name.startswith(("caspr_", "wirex_")):
            continue
        robot = Robot.load(name)
        reason = DecentralizedPD.fits(robot)
        if robot.drive == "force" and robot.task == "spatial" and robot.n_cables >= 6:
            assert reason is None, (name, reason)
            ctrl = DecentralizedPD.from_config({}, robot)
            assert ctrl.n_cables == robot.n_cables
            accepted += 1
        else:
            assert reason is not None, name
            assert robot.drive in reason or "at least 6 cables" in reason, (name, reason)
            refused += 1
    assert accepted >= 2 and refused >= 1


# ------------------------------------------------------------------- the kernel, per call
# The requested wrench: the same functions (law and platform model), interpreted and compiled;
# only the library calls of the rotation error may round an ulp apart: 1e-12 relative.
WRENCH_TOL = 1e-12
# The tensions: the same DAQP problem on both sides, its primal tolerance.
COMMAND_TOL = BOUND_TOL  # [N]


# The platform model is one code for both loops (tests/test_spatial_platform.py); what is left to
# compare is the kernel's passing of the model's parameters (centre of mass off P, a welded
# payload) and the distribution, on one robot.
def test_the_kernel_computes_what_the_law_computes(tmp_path: Path) -> None:
    """The compiled decentralised PD against ``DecentralizedPD.compute`` at random states and
    reference points on a robot with the centre of mass off P (the wrench and the commands)."""
    from test_compiled_decentralized_pd import kernel_call

    from cablesim.compiled.decentralized_pd import WRENCH_PARAM, compile_decentralized_pd
    from cablesim.trajectories import TrajectoryPoint

    robot = Robot.load(str(_payload_box(tmp_path)))
    # the box scenarios' gains and bounds: the random references stay within reach
    t_min, t_max = 10.0, 800.0
    config = {
        "kp": 100.0,
        "kd": 20.0,
        "tension": {"method": "qp", "t_min": t_min, "t_max": t_max, "t_ref": 2 * t_min},
    }
    ctrl = DecentralizedPD.from_config(config, robot)
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    rng = np.random.default_rng(11)
    home = robot.state()
    for k in range(20):
        state = dataclasses.replace(
            home,
            linear_velocity=rng.normal(scale=0.05, size=3),
            angular_velocity=rng.normal(scale=0.05, size=3),
        )
        q = np.concatenate(((1.0,), rng.normal(scale=0.01, size=3)))
        point = TrajectoryPoint(
            t=0.0,
            position=home.position + rng.normal(scale=0.01, size=3),
            velocity=rng.normal(scale=0.1, size=3),
            acceleration=rng.normal(scale=0.3, size=3),
            orientation=q / np.linalg.norm(q),
            angular_velocity=rng.normal(scale=0.1, size=3),
            angular_acceleration=rng.normal(scale=0.1, size=3),
            yaw=0.0,
        )
        t = 1e-3 * k
        py = ctrl.compute(t, state, point)
        code, out = kernel_call(compiled, t, state, point)
        assert code == 0
        wrench = py.info["wrench"]
        scale = float(np.max(np.abs(wrench)))
        assert np.max(np.abs(compiled.params[WRENCH_PARAM] - wrench)) <= WRENCH_TOL * scale
        assert py.feasible and bool(out.feasible[0]), py.solver_status
        assert np.max(np.abs(out.command - py.command)) <= COMMAND_TOL


def test_a_planar_imported_robot_is_refused_with_exit_2(tmp_path: Path) -> None:
    """``cablesim run`` of the decentralised PD on CASPR's planar KNTU robot (force drive, 1R2T):
    exit 2, ``FILE:LINE: controller.type: ...`` naming the task, no traceback."""
    import subprocess
    import sys

    text = (REPO / "scenarios" / "ipanema1_pick_and_place.toml").read_text(encoding="utf-8")
    text = text.replace('name = "caspr_ipanema_1"', 'name = "caspr_kntu_planar"')
    path = tmp_path / "planar.toml"
    path.write_text(text, encoding="utf-8")
    proc = subprocess.run(
        [sys.executable, "-m", "cablesim.cli", "run", str(path), "--out", str(tmp_path / "o")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    assert f"{path}:" in proc.stderr and ": controller.type: " in proc.stderr
    assert "planar" in proc.stderr
