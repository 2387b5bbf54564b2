"""Wrench-feasible workspace: batched geometry against MuJoCo, exactness against independent LP/QP
solvers, and poses whose feasibility and margin are known by hand."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest
from scipy.optimize import linprog

from cablesim.control import TensionSolver, solve_tensions
from cablesim.robot import Robot
from cablesim.workspace import (
    FeasibilityChecker,
    FeasibilityStats,
    WorkspaceGeometry,
    cli_main,
    default_tension_max,
    main,
    structure_matrices,
    task_dynamics_mujoco,
    wrench_feasible_workspace,
)
from cablesim.workspace.cli import add_cli_arguments

# Batched W against MuJoCo's tendon Jacobian: both are a few floating-point operations on
# metre-sized coordinates, so they agree to rounding (~1e-16); 1e-12 leaves room for the
# Jacobian inversion inside Robot.jacobian().
W_TOL = 1e-12
# Closed-form rigid-body M, g against MuJoCo's mass matrix (composite inertia, a 6×6 inverse):
# rounding only, ~1e-14 at masses of 5–50 kg.
DYN_TOL = 1e-9
# Margins of the vectorised Helly test against the margin LP (DAQP, checked, HiGHS fallback):
# both exact up to the solvers' feasibility tolerance, BOUND_TOL = 1e-6 N; measured ≤ 2e-9 N.
MARGIN_TOL = 1e-6
# A pose whose margin is within this of zero sits on the boundary at the tolerance of the
# reference solvers (HiGHS primal feasibility 1e-7 relative), so either answer is right there.
BORDER = 1e-5
# Hand-derived margins are exact; the computed ones carry the LP/closed-form rounding (~1e-12 N).
HAND_TOL = 1e-8
# Newton's law through MuJoCo: the acceleration from the computed tensions (RK4 not involved, one
# mj_forward) equals the requested one to the tension solver's residual 1e-6 N over ~5–25 kg.
ACC_TOL = 1e-6

T_MIN, T_MAX = 1.0, 100.0


@pytest.fixture(scope="module")
def kntu() -> Robot:
    return Robot.load("kntu_cdrpm", {"cable_inertia": False})


@pytest.fixture(scope="module")
def elastic() -> Robot:
    return Robot.load("planar_elastic")


@pytest.fixture(scope="module")
def scara() -> Robot:
    return Robot.load("cddr_scara")


def _quat(rotation: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, rotation.ravel())
    return q


def _highs_feasible(W: np.ndarray, w: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    bounds = [(a, None if math.isinf(b) else b) for a, b in zip(lo, hi, strict=True)]
    res = linprog(np.zeros(W.shape[1]), A_eq=W, b_eq=w, bounds=bounds, method="highs")
    return bool(res.status == 0)


# ---------------------------------------------------------------------------- geometry


@pytest.mark.parametrize(
    ("name", "rpy", "points"),
    [
        ("kntu_cdrpm", (10.0, -20.0, 30.0), [[0.2, -0.3, 0.5], [-0.5, 0.7, -1.2]]),
        ("planar_elastic", (0.0, 0.0, 15.0), [[1.0, -2.0], [-3.0, 2.5]]),
        ("cddr_scara", (0.0, 0.0, 0.0), [[0.1, 0.05], [-0.3, 0.2]]),
        # swivel pulleys: the cables pull towards the pulleys' exit points
        ("wirex_ipanema", (5.0, -5.0, 10.0), [[0.3, -0.4, 1.2], [-0.9, 0.6, 0.7], [1.2, 0.9, 1.5]]),
        ("caspr_caroca_pulleys", (-4.0, 3.0, -8.0), [[0.5, -1.0, 1.4], [-1.5, 1.2, 0.8]]),
        ("wirex_cogiro", (0.0, 0.0, 20.0), [[2.0, -1.5, 1.5], [-3.0, 2.0, 3.0]]),
    ],
)
def test_structure_matrices_equal_robot(name: str, rpy: tuple, points: list) -> None:
    robot = Robot.load(name, {"cable_inertia": False})
    geometry = WorkspaceGeometry.from_robot(robot)
    rotation = geometry.platform_rotation(np.array(rpy))
    pts = np.array(points, dtype=float)
    positions = np.zeros((len(pts), 3))
    positions[:, : pts.shape[1]] = pts
    W, lengths = structure_matrices(geometry, positions, rotation)
    for k, p in enumerate(positions):
        robot.set_task_state(
            geometry.task_coordinates(p, np.array(rpy)),
            orientation=_quat(rotation) if geometry.task == "spatial" else None,
        )
        np.testing.assert_allclose(W[k], robot.structure_matrix(), rtol=0, atol=W_TOL)
        np.testing.assert_allclose(lengths[k], robot.cable_lengths(), rtol=0, atol=W_TOL)
    if len(geometry.swivel_rows):
        # straight lines to the anchors would be wrong by far more than the tolerance
        straight = replace(geometry, swivel_rows=np.zeros(0, dtype=int))
        assert np.abs(structure_matrices(straight, positions, rotation)[0] - W).max() > 1e6 * W_TOL


@pytest.mark.parametrize(
    ("name", "rpy", "point"),
    [("kntu_cdrpm", (10.0, -20.0, 30.0), [0.2, -0.3, 0.5]), ("planar_elastic", (0, 0, 15), [1, 2])],
)
def test_rigid_dynamics_equal_mujoco(name: str, rpy: tuple, point: list) -> None:
    robot = Robot.load(name, {"cable_inertia": False})
    geometry = WorkspaceGeometry.from_robot(robot)
    rotation = geometry.platform_rotation(np.array(rpy))
    mass_matrix, g = geometry.task_dynamics(rotation)
    p = np.zeros(3)
    p[: len(point)] = point
    mm, gm = task_dynamics_mujoco(
        robot,
        geometry.task_coordinates(p, np.array(rpy)),
        _quat(rotation) if geometry.task == "spatial" else None,
    )
    np.testing.assert_allclose(mass_matrix, mm, rtol=0, atol=DYN_TOL)
    np.testing.assert_allclose(g, gm, rtol=0, atol=DYN_TOL)


def test_default_tension_max(kntu: Robot, scara: Robot, elastic: Robot) -> None:
    assert np.all(default_tension_max(kntu) == 1000.0)  # ctrlrange 0..1000 N
    np.testing.assert_allclose(default_tension_max(scara), 20.0 / 0.009)  # τ_max / r
    assert np.all(np.isinf(default_tension_max(elastic)))  # unlimited winch torque


# ---------------------------------------------------------------------------- exactness


def test_kntu_grid_matches_highs_and_lp(kntu: Robot) -> None:
    """Every pose of a small grid, static and dynamic, against HiGHS; margins against the LP."""
    accel = [[0, 0, 3.0, 0, 0, 0], [2.0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 5.0]]
    result = wrench_feasible_workspace(
        kntu,
        grid=8,
        orientations=[(0, 0, 0), (3, -2, 4)],
        t_min=T_MIN,
        t_max=T_MAX,
        accelerations=accel,
    )
    geometry = WorkspaceGeometry.from_robot(kntu)
    checker = FeasibilityChecker(8, 6, T_MIN, T_MAX)
    border = 0
    for s, rpy in enumerate(result.orientations):
        rotation = geometry.platform_rotation(rpy)
        mass_matrix, g = geometry.task_dynamics(rotation)
        wrenches = np.array(accel) @ mass_matrix.T - g
        W, _ = structure_matrices(geometry, result.points, rotation)
        lp = checker.margins(W, wrenches, method="lp")
        np.testing.assert_allclose(result.margin[s], lp, rtol=0, atol=MARGIN_TOL)
        for p in range(len(result.points)):
            if abs(result.margin[s, p]) < BORDER:
                border += 1
                continue
            ref = all(_highs_feasible(W[p], wk, checker.t_min, checker.t_max) for wk in wrenches)
            assert ref == result.feasible[s, p], (s, result.points[p], result.margin[s, p])
    assert 0.02 < result.feasible_fraction < 0.9  # the grid crosses the boundary
    assert border <= 2


def test_planar_matches_clarabel_and_tension_solver(elastic: Robot) -> None:
    """planar_elastic (m − n = 1) with gravity and an external force, rotated: the feasible set
    equals qpsolvers→clarabel's and cablesim's TensionSolver's verdicts."""
    ext = [[30.0, 0.0, 0.0], [0.0, 0.0, -20.0]]
    result = wrench_feasible_workspace(
        elastic,
        grid=9,
        orientations=[(0, 0, 10)],
        t_min=5.0,
        t_max=800.0,
        external_wrenches=ext,
    )
    geometry = WorkspaceGeometry.from_robot(elastic)
    rotation = geometry.platform_rotation(np.array([0, 0, 10.0]))
    _, g = geometry.task_dynamics(rotation)
    wrenches = -g - np.array(ext)
    positions = np.hstack([result.points, np.zeros((len(result.points), 1))])
    W, _ = structure_matrices(geometry, positions, rotation)
    solver = TensionSolver(4, 3, 5.0, 800.0, fallback="none")
    for p in range(len(result.points)):
        if abs(result.margin[0, p]) < BORDER:
            continue
        ours = bool(result.feasible[0, p])
        assert all(solver.solve(W[p], wk).feasible for wk in wrenches) == ours
        if p % 3 == 0:  # clarabel (interior point, ~1 ms a solve) on a third of the grid
            ref = all(
                solve_tensions(W[p], wk, 5.0, 800.0, solver="clarabel", fallback="none").feasible
                for wk in wrenches
            )
            assert ref == ours, result.points[p]
    assert 0.05 < result.feasible_fraction < 0.95


@pytest.mark.parametrize("redundancy", [0, 1, 2, 4])
def test_checker_random_matrices(redundancy: int) -> None:
    """Random structure matrices of every redundancy (r = 4 takes the LP path) against HiGHS."""
    rng = np.random.default_rng(redundancy)
    n = 3
    m = n + redundancy
    W = rng.normal(size=(200, n, m))
    w = rng.normal(size=(200, 2, n)) * 3.0
    lo, hi = rng.uniform(0.0, 1.0, m), rng.uniform(2.0, 4.0, m)
    checker = FeasibilityChecker(m, n, lo, hi)
    margins = checker.margins(W, w)
    if redundancy <= 2:
        np.testing.assert_allclose(margins, checker.margins(W, w, method="lp"), atol=MARGIN_TOL)
    for p in range(len(W)):
        if abs(margins[p]) < BORDER:
            continue
        ref = all(_highs_feasible(W[p], wk, lo, hi) for wk in w[p])
        assert ref == (margins[p] >= -1e-6)
        assert ref == all(checker.solve_feasible(W[p], wk, FeasibilityStats()) for wk in w[p])


# ---------------------------------------------------------------------------- known poses


def test_symmetric_centre_feasible_outside_hull_infeasible(
    kntu: Robot, elastic: Robot, scara: Robot
) -> None:
    """Centres of the symmetric frames hold; beyond the anchors every cable pulls one way along
    x (u_x of one sign, t ≥ t_min > 0), which no weight along y or z can balance."""
    r = wrench_feasible_workspace(
        kntu,
        grid=np.array([[0.0, 0.0, 0.0], [1.15, 0.0, 0.0], [0.0, 0.0, 2.3]]),
        t_min=T_MIN,
        t_max=T_MAX,
    )
    assert r.feasible[0].tolist() == [True, False, False]
    r = wrench_feasible_workspace(
        elastic, grid=np.array([[0.0, 0.0], [-5.4, 0.0], [5.4, -2.0]]), t_min=5.0, t_max=2000.0
    )
    assert r.feasible[0].tolist() == [True, False, False]
    r = wrench_feasible_workspace(
        scara, grid=np.array([[0.0, 0.0], [0.6, 0.0], [-0.2, 0.4]]), t_min=10.0
    )
    assert r.feasible[0].tolist() == [True, False, False]


def _ratio(x: float, a: float, b: float) -> float:
    """ρ(x) = c_L/c_R of the 4-anchor point robot on the x axis: c = x-share of a unit vector."""
    c_left = (a + x) / math.hypot(a + x, b)
    c_right = (a - x) / math.hypot(a - x, b)
    return c_left / c_right


def test_scara_hand_boundary_on_x_axis(scara: Robot) -> None:
    """cddr_scara's point platform on y = 0, no wrench (gravity is normal to the plane).

    The frame's reflection y → −y maps the feasible set onto itself, so a symmetric solution
    exists: t_1 = t_4 = t_L, t_2 = t_3 = t_R, and the x balance is t_R c_R = t_L c_L. Hence the
    margin is max s with t_L ≥ t_min + s, t_R = ρ t_L ≤ t_max − s:
    s(x) = (t_max − ρ(x) t_min)/(1 + ρ(x)), and the boundary is where ρ(x_b) = t_max/t_min.
    """
    a, b = 0.55, 0.35
    x_b = 0.4
    t_min = 10.0
    t_max = t_min * _ratio(x_b, a, b)
    xs = np.array([0.0, 0.1, 0.25, 0.39, x_b - 1e-4, x_b + 1e-4, 0.45, -0.39, -(x_b + 1e-4)])
    pts = np.stack([xs, np.zeros_like(xs)], axis=1)
    result = wrench_feasible_workspace(scara, grid=pts, t_min=t_min, t_max=t_max)
    rho = np.array([_ratio(abs(x), a, b) for x in xs])
    expected = (t_max - rho * t_min) / (1.0 + rho)
    np.testing.assert_allclose(result.margin[0], expected, rtol=0, atol=HAND_TOL)
    assert result.feasible[0].tolist() == [abs(x) <= x_b for x in xs]


def test_scara_hand_external_force(scara: Robot) -> None:
    """An external force F along x at the centre: 2c(t_R − t_L) = −F with c = a/√(a² + b²), so
    the margin is (t_max − t_min − F/(2c))/2 and the largest force 2c(t_max − t_min)."""
    a, b = 0.55, 0.35
    c = a / math.hypot(a, b)
    t_min, t_max = 10.0, 200.0
    forces = [0.0, 100.0, 2 * c * (t_max - t_min) - 1e-3, 2 * c * (t_max - t_min) + 1e-3]
    margins = []
    for force in forces:
        r = wrench_feasible_workspace(
            scara,
            grid=np.zeros((1, 2)),
            t_min=t_min,
            t_max=t_max,
            external_wrenches=[[force, 0.0]],
        )
        margins.append(float(r.margin[0, 0]))
    expected = [(t_max - t_min - f / (2 * c)) / 2 for f in forces]
    np.testing.assert_allclose(margins, expected, rtol=0, atol=HAND_TOL)
    assert [m >= 0 for m in margins] == [True, True, True, False]


def test_kntu_hand_vertical_acceleration(kntu: Robot) -> None:
    """Centre, identity: every cable has |u_z| = 1.9/L (L = √(0.9² + 1.4² + 1.9²)), top cables
    pull up, bottom ones down, so F_z ≤ 4(1.9/L)(t_max − t_min) — reached by equal top and equal
    bottom tensions, which produce no other wrench. With F_z = m(a_z + g) the margin is
    (t_max − t_min − F_z L/7.6)/2."""
    length = math.sqrt(0.9**2 + 1.4**2 + 1.9**2)
    mass, grav = 5.0, 9.81
    a_max = 4 * 1.9 * (T_MAX - T_MIN) / (length * mass) - grav
    accels = [0.0, 10.0, a_max - 1e-3, a_max + 1e-3, -grav - 1e-3 - 4 * 1.9 * 99 / (length * 5)]
    result_margins = []
    for az in accels:
        r = wrench_feasible_workspace(
            kntu,
            grid=np.zeros((1, 3)),
            t_min=T_MIN,
            t_max=T_MAX,
            accelerations=[[0, 0, az, 0, 0, 0]],
        )
        result_margins.append(float(r.margin[0, 0]))
    expected = [(T_MAX - T_MIN - abs(mass * (az + grav)) * length / 7.6) / 2 for az in accels]
    np.testing.assert_allclose(result_margins, expected, rtol=0, atol=HAND_TOL)
    assert [m >= 0 for m in result_margins] == [True, True, True, False, False]


# ---------------------------------------------------------------------------- physics


def _task_acceleration(robot: Robot) -> np.ndarray:
    model, data = robot.model, robot.data
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, jacr, model.site("platform_center").id)
    full = np.vstack([jacp, jacr]) @ data.qacc
    rows = {"planar": [0, 1, 5], "planar_translational": [0, 1], "spatial": list(range(6))}
    return full[rows[robot.task]]


def test_dynamic_wrench_gives_the_acceleration_in_mujoco(kntu: Robot) -> None:
    """Tensions for W t = M a − g at a workspace pose make MuJoCo's platform accelerate by a."""
    geometry = WorkspaceGeometry.from_robot(kntu)
    rpy = np.array([1.0, -0.5, 0.5])
    rotation = geometry.platform_rotation(rpy)
    position = np.array([0.1, -0.2, 0.3])
    accel = np.array([0.5, -0.4, 2.0, 0.5, -1.0, 0.5])
    workspace = wrench_feasible_workspace(
        kntu,
        grid=position[None],
        orientations=[rpy],
        t_min=T_MIN,
        t_max=T_MAX,
        accelerations=[accel],
    )
    assert workspace.margin[0, 0] > 1.0
    mass_matrix, g = geometry.task_dynamics(rotation)
    W, _ = structure_matrices(geometry, position[None], rotation)
    sol = solve_tensions(W[0], mass_matrix @ accel - g, T_MIN, T_MAX)
    kntu.set_task_state(position, orientation=_quat(rotation))
    kntu.set_command(sol.tensions)
    mujoco.mj_forward(kntu.model, kntu.data)
    np.testing.assert_allclose(_task_acceleration(kntu), accel, rtol=0, atol=ACC_TOL)
    kntu.reset()


def test_scara_dynamic_wrench_gives_the_acceleration(scara: Robot) -> None:
    """cddr_scara: M and g from MuJoCo include the passive SCARA; pulley torques
    τ = r(T − (J/r²) L̈) with L̈ = J_cable a (at rest) give MuJoCo the requested acceleration
    and the requested tensions."""
    accel = np.array([1.5, -2.0])
    point = np.array([0.1, 0.05])
    mass_matrix, g = task_dynamics_mujoco(scara, point)
    W = scara.structure_matrix()
    sol = solve_tensions(W, mass_matrix @ accel - g, 10.0, 2000.0)
    r = scara.winch_radius
    assert r is not None
    armature = scara.model.tendon_armature[
        [scara.model.tendon(f"cable_{i}").id for i in range(1, 5)]
    ]
    torques = r * (sol.tensions - armature * (scara.jacobian() @ accel))
    scara.set_command(torques)
    scara.forward()
    np.testing.assert_allclose(_task_acceleration(scara), accel, rtol=0, atol=ACC_TOL)
    np.testing.assert_allclose(scara.cable_tensions(), sol.tensions, rtol=0, atol=1e-6)
    scara.reset()


def test_scara_dynamic_workspace_shrinks(scara: Robot) -> None:
    """With rest (a = 0) in the acceleration set, the dynamic margin is the static one at most."""
    static = wrench_feasible_workspace(scara, grid=9, t_min=10.0, t_max=400.0)
    dynamic = wrench_feasible_workspace(
        scara, grid=9, t_min=10.0, t_max=400.0, accelerations=[[0, 0], [3.0, 0.0], [0.0, -3.0]]
    )
    assert np.all(dynamic.margin <= static.margin + HAND_TOL)
    assert dynamic.feasible.sum() < static.feasible.sum()


# ---------------------------------------------------------------------------- speed and output


def test_vectorised_path_settles_almost_every_pose(kntu: Robot) -> None:
    # Speed is measured in tools/bench_workspace.py, not here; this checks the structure that
    # makes it fast: the vectorised test settles all but the symmetric poses where a Helly subset
    # degenerates (here only the exact centre), and only those go to the LP.
    result = wrench_feasible_workspace(kntu, grid=21, t_min=T_MIN, t_max=T_MAX)
    assert result.n_poses == 21**3
    assert result.stats.lp_solves <= 0.01 * result.n_poses


def test_save_plot_and_cli(tmp_path, kntu: Robot, capsys) -> None:
    result = wrench_feasible_workspace(
        kntu, grid=5, orientations=[(0, 0, 0), (0, 0, 2)], t_min=0.0, t_max=T_MAX
    )
    data = np.load(result.save(tmp_path / "w.npz"))
    np.testing.assert_array_equal(data["feasible"], result.feasible)
    assert data["margin"].shape == (2, 125)
    png = result.plot(tmp_path / "w.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    code = main(
        [
            "planar_elastic",
            "--grid",
            "6",
            "--t-max",
            "900",
            "--orientation",
            "0,0,5",
            "--wrench",
            "10,0,0",
            "--accel=0,-1,0",
            "-o",
            str(tmp_path / "cli"),
        ]
    )
    assert code == 0
    assert (tmp_path / "cli" / "planar_elastic_workspace.npz").is_file()
    assert (tmp_path / "cli" / "planar_elastic_workspace.png").is_file()
    assert "poses feasible" in capsys.readouterr().out
    assert main(["no_such_robot", "-o", str(tmp_path)]) == 2
    assert main(["planar_elastic", "--accel", "1,2", "-o", str(tmp_path)]) == 2  # n = 3


def test_cablesim_cli_wiring(tmp_path) -> None:
    import argparse

    parser = argparse.ArgumentParser()
    add_cli_arguments(parser)
    args = parser.parse_args(["cddr_scara", "--grid", "4", "-o", str(tmp_path)])
    assert cli_main(args) == 0
    assert (tmp_path / "cddr_scara_workspace.npz").is_file()
