"""Tension-distribution methods as plug-ins: the registry, a method of one's own in a real run,
the unknown-name error and the entry-point group of installed packages.

The method of one's own is the improved closed form with weights: the tensions

    t_F = t_ref + D_F⁻¹ W_Fᵀ (W_F D_F⁻¹ W_Fᵀ)⁻¹ (w − W_H t_H − W_F t_ref),   D = diag(d),

of the free cables F (the minimiser of ½ Σ_F d_i (t_i − t_ref)² over W t = w with the held
cables H at their bounds), holding the worst cable outside its bounds at that bound until all
fit. It is checked against that equality-constrained minimisation's KKT system solved as one
dense linear system (another computation than the normal equations it uses), and against the
exact QP over the bounds (DAQP), whose optimum it can only match or exceed.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

from cablesim.control import BOUND_TOL, RESIDUAL_TOL, TensionOptions, TensionSolution
from cablesim.control.decentralized_pd import DecentralizedPD
from cablesim.control.tension_distribution import solve_tensions
from cablesim.control.tension_problem import build_tension_qp
from cablesim.plugins import (
    PluginError,
    TensionMethodUnavailable,
    register_tension_method,
    tension_methods,
)
from cablesim.recording import read_mcap
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import parse_scenario
from cablesim.tension import make_distribution
from cablesim.tension.lp import LPTensions
from cablesim.tension.method import TensionMethod, checked_tensions
from cablesim.tension.pinv import PseudoInverseTensions
from cablesim.tension.qp import QPTensions

REPO = Path(__file__).resolve().parents[1]
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: a subprocess imports MuJoCo, numpy and numba (and may compile kernels on first use)
CLI_TIMEOUT = 300.0  # [s]
#: the method's normal equations against the KKT solve: both exact up to the conditioning of
#: the KKT matrix (~1e3 on the KNTU frame with these weights) times the rounding of ~100 N
#: tensions (1e-14 N)
TENSION_TOL = 1e-9  # [N]
#: ‖W t − w‖ of an exact solve: the rounding of W t with ~100 N tensions and |W| ≤ 1 (~1e-13),
#: far inside the distribution's own acceptance RESIDUAL_TOL = 1e-6
WRENCH_TOL = 1e-9  # [N, N·m]
#: the exact QP's optimum may only be lower than the closed form's: DAQP meets it to ~1e-12
#: relative on objectives of ~1e3 N² (its dual active set is exact up to rounding)
OBJECTIVE_TOL = 1e-6  # [N²]
#: per-cable weights of the test's method (any positive numbers; unequal, so that the weighting
#: shows in the tensions)
WEIGHTS = np.array([1.0, 2.0, 1.0, 2.0, 1.5, 1.0, 3.0, 1.0])
#: the bounds of the run [N]: the KNTU platform (5 kg) held near home around 100 N per cable
T_MIN, T_MAX, T_REF = 10.0, 500.0, 100.0

SCENARIO = textwrap.dedent(
    f"""\
    duration = 0.05
    [robot]
    name = "kntu_cdrpm"
    [robot.overrides]
    gravity = true
    [physics]
    timestep = 0.001
    [initial]
    keyframe = "home"
    position = [0.0, 0.0, 0.0]
    [trajectory]
    type = "lspb"
    start = [0.0, 0.0, 0.0]
    end = [0.02, 0.0, 0.01]
    duration = 0.05
    blend_time = 0.01
    [controller]
    type = "decentralized_pd"
    [controller.tension]
    t_min = {T_MIN}
    t_max = {T_MAX}
    t_ref = {T_REF}
    """
)


def _with_method(name: str) -> str:
    """:data:`SCENARIO` with ``[controller.tension] method = name`` (on the table's last line)."""
    return SCENARIO + f'method = "{name}"\n'


def _cli(*args: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [*CABLESIM, *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=env or {**os.environ, "PYTHONPATH": str(REPO)},
        timeout=CLI_TIMEOUT,
        check=False,
    )


class WeightedClosedForm(TensionMethod):
    """The improved closed form with the weights :data:`WEIGHTS` (module docstring); every
    solve is kept in ``calls`` as (W, w, t, free cables)."""

    calls: ClassVar[list[tuple[np.ndarray, ...]]] = []

    def solve(self, W: np.ndarray, w: np.ndarray, t_min=None, t_max=None) -> TensionSolution:
        lo, hi = self.bounds(t_min, t_max)
        ref = self.t_ref if self.t_ref is not None else 0.5 * (lo + hi)
        n, m = W.shape
        t = ref.copy()
        free = np.ones(m, dtype=bool)
        while True:
            Wf = W[:, free]
            DWt = Wf.T / WEIGHTS[free, None]
            rhs = w - W[:, ~free] @ t[~free] - Wf @ ref[free]
            t[free] = ref[free] + DWt @ np.linalg.solve(Wf @ DWt, rhs)
            outside = np.where(free, np.maximum(lo - t, t - hi), -np.inf)
            worst = int(np.argmax(outside))
            if outside[worst] <= 0.0 or free.sum() == n:
                break
            t[worst] = np.clip(t[worst], lo[worst], hi[worst])
            free[worst] = False
        self.calls.append((W.copy(), np.array(w, dtype=float), t.copy(), free))
        return checked_tensions(t, W, w, lo, hi, "weighted_closed_form")


def kkt_reference(W: np.ndarray, w: np.ndarray, t_ref: float, held: np.ndarray, t: np.ndarray):
    """The minimiser of ½ Σ_free d_i (t_i − t_ref)² over W t = w and t_i = t[i] for the
    ``held`` cables, from its KKT system [H Aᵀ; A 0] [t; λ] = [H t_ref; b], A = [W; E_held]."""
    m = W.shape[1]
    E = np.eye(m)[held]
    A = np.vstack((W, E))
    H = np.diag(np.where(held, 0.0, WEIGHTS))
    k = A.shape[0]
    K = np.block([[H, A.T], [A, np.zeros((k, k))]])
    rhs = np.concatenate((H @ np.full(m, t_ref), w, t[held]))
    return np.linalg.solve(K, rhs)[:m]


@pytest.fixture
def weighted_closed_form() -> Iterator[None]:
    register_tension_method("weighted_closed_form", factory=WeightedClosedForm, family="qp")
    WeightedClosedForm.calls = []
    yield
    tension_methods.remove("weighted_closed_form")


def test_builtin_methods_are_registered() -> None:
    """qp, lp and pinv are registry entries, each with its family and its solver class."""
    assert list(tension_methods) == ["lp", "pinv", "qp"]
    options = TensionOptions()
    for name, family, cls in (
        ("qp", "qp", QPTensions),
        ("lp", "lp", LPTensions),
        ("pinv", "pinv", PseudoInverseTensions),
    ):
        assert tension_methods.get(name).family == family
        method = make_distribution(TensionOptions(method=name), 8, 6)
        assert type(method) is cls and method.family == family
    assert options.method == "qp"


def test_bounded_methods_keep_the_bounds_and_meet_the_wrench() -> None:
    """The registry's qp and lp on a random 8-cable frame: W t = w, t within the bounds, and
    the QP's tensions closer to t_ref than the LP's, the LP's cheaper than the QP's (each is
    the optimum of its own objective over the same feasible set)."""
    rng = np.random.default_rng(3)
    W = rng.normal(size=(6, 8))
    w = W @ rng.uniform(20.0, 80.0, size=8)  # reachable by construction
    options = {"t_min": 5.0, "t_max": 200.0, "t_ref": 50.0}
    qp = make_distribution(TensionOptions(method="qp", **options), 8, 6).solve(W, w)
    lp = make_distribution(TensionOptions(method="lp", **options), 8, 6).solve(W, w)
    for sol in (qp, lp):
        assert sol.feasible
        assert np.linalg.norm(W @ sol.tensions - w) <= WRENCH_TOL
        assert np.all(sol.tensions >= 5.0 - 1e-6) and np.all(sol.tensions <= 200.0 + 1e-6)
    assert np.sum((qp.tensions - 50.0) ** 2) <= np.sum((lp.tensions - 50.0) ** 2)
    assert lp.tensions.sum() <= qp.tensions.sum() + WRENCH_TOL


def test_a_method_of_ones_own_in_a_real_run(tmp_path: Path, weighted_closed_form: None) -> None:
    """A registered method drives paper 002's controller on the KNTU robot in MuJoCo: each
    step's tensions equal the KKT reference, meet the requested wrench, stay within the bounds,
    cost no less than the exact QP's, and are what the log records; the run takes the Python
    loop (the method has no kernel)."""
    scenario = parse_scenario(SCENARIO)
    robot, *_ = prepare_run(scenario)
    tension = {"method": "weighted_closed_form", "t_min": T_MIN, "t_max": T_MAX, "t_ref": T_REF}
    controller = DecentralizedPD.from_config({"tension": tension}, robot)
    result = run_scenario(scenario, out_dir=tmp_path, quiet=True, controller=controller)
    assert result.status == "completed", result.message
    calls = WeightedClosedForm.calls
    assert len(calls) >= 50  # one solve per control period of the 0.05 s run
    held_somewhere = False
    for W, w, t, free in calls:
        held = ~free
        held_somewhere |= bool(held.any())
        np.testing.assert_allclose(t, kkt_reference(W, w, T_REF, held, t), rtol=0, atol=TENSION_TOL)
        assert np.linalg.norm(W @ t - w) <= WRENCH_TOL
        assert np.all(t >= T_MIN) and np.all(t <= T_MAX)
        exact = solve_tensions(
            build_tension_qp(W, w, T_MIN, T_MAX, t_ref=T_REF, weights=WEIGHTS)
        ).tensions
        cost = 0.5 * WEIGHTS @ (t - T_REF) ** 2
        assert 0.5 * WEIGHTS @ (exact - T_REF) ** 2 <= cost + OBJECTIVE_TOL
    assert held_somewhere  # the bounds were active: the clamp was exercised
    log = read_mcap(result.path)
    loop = log.metadata["control_loop"]
    assert loop.startswith("python (") and "no compiled kernel" in loop
    assert set(log.fields["solver_status"]) == {"optimal"}  # every step feasible
    logged = log.fields["tension_command"]
    solved = np.array([t for _, _, t, _ in calls])
    # the log holds the method's solves in order (and the state after the last period, which
    # carries the last command)
    assert len(logged) == len(solved) + 1
    np.testing.assert_array_equal(logged[: len(solved)], solved)
    np.testing.assert_array_equal(logged[-1], solved[-1])


def test_unknown_method_lists_the_registered_ones() -> None:
    """A name nobody registered is refused with the list of those that are."""
    with pytest.raises(ValueError, match=r"unknown tension method 'x'; registered: lp, pinv, qp"):
        TensionOptions(method="x")
    with pytest.raises(TensionMethodUnavailable, match="registered: lp, pinv, qp"):
        tension_methods.get("x")


def test_registration_is_checked() -> None:
    """A bad family or a taken name is refused at registration."""
    with pytest.raises(PluginError, match="family must be one of"):
        register_tension_method("bad_family", factory=WeightedClosedForm, family="simplex")
    with pytest.raises(PluginError, match="registered already"):
        register_tension_method("qp", factory=WeightedClosedForm, family="qp")
    assert "bad_family" not in tension_methods


def test_entry_point_group_of_an_installed_package(tmp_path: Path) -> None:
    """An installed package's ``[project.entry-points."cablesim.tension_methods"]`` adds its
    method without any flag (a real distribution on sys.path, read by importlib.metadata)."""
    site = tmp_path / "site"
    info = site / "cable_tensions-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: cable-tensions\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[cablesim.tension_methods]\nmidpoint = cable_tensions\n"
    )
    (site / "cable_tensions.py").write_text(
        textwrap.dedent(
            """\
            from cablesim import register_tension_method
            from cablesim.tension.pinv import PseudoInverseTensions

            register_tension_method("midpoint", factory=PseudoInverseTensions, family="pinv")
            """
        )
    )
    path = tmp_path / "s.toml"
    path.write_text(_with_method("midpoint"))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), str(site)])}
    proc = _cli("run", str(path), "--quiet", "--out", str(tmp_path), cwd=tmp_path, env=env)
    assert proc.returncode == 0, proc.stderr
    log = read_mcap(tmp_path / "s.mcap")
    assert "no compiled kernel" in log.metadata["control_loop"]
    # the minimum-norm tensions, as paper 002's controller treats them (clamped to the
    # actuators' range [0, t_max] where they leave it, the step flagged)
    assert set(log.fields["solver_status"]) <= {"pseudo_inverse", "pseudo_inverse:clamped"}
    applied = log.fields["tension"]
    assert np.all(applied >= 0.0) and np.all(applied <= T_MAX)


#: the documented example of docs/extending.md, "Add a tension method"
CLOSED_FORM_PLUGIN = """\
from cablesim import register_tension_method
from cablesim.control import closed_form_tensions
from cablesim.tension.method import TensionMethod


class ClosedForm(TensionMethod):
    def solve(self, W, w, t_min=None, t_max=None):
        lo, hi = self.bounds(t_min, t_max)
        return closed_form_tensions(W, w, lo, hi, self.t_ref)


register_tension_method("closed_form", factory=ClosedForm, family="qp")
"""


@pytest.fixture
def closed_form_plugin(tmp_path: Path) -> Iterator[Path]:
    path = tmp_path / "my_tension.py"
    path.write_text(CLOSED_FORM_PLUGIN)
    yield path
    tension_methods.remove("closed_form")


def test_the_documented_plugin_file(closed_form_plugin: Path) -> None:
    """The file of docs/extending.md loaded as ``--plugin`` loads it: where no bound is active
    its tensions are the exact QP's (DAQP), as the closed form is then the QP's optimum."""
    from cablesim.plugins import load_plugin

    load_plugin(closed_form_plugin)
    rng = np.random.default_rng(0)
    W = rng.normal(size=(6, 8))
    w = W @ rng.uniform(40.0, 60.0, size=8)  # reachable near t_ref = 50 N
    options = TensionOptions(method="closed_form", t_min=10.0, t_max=90.0, t_ref=50.0)
    sol = make_distribution(options, 8, 6).solve(W, w)
    assert sol.feasible and sol.solver == "closed_form"
    assert np.linalg.norm(W @ sol.tensions - w) <= WRENCH_TOL
    exact = solve_tensions(build_tension_qp(W, w, 10.0, 90.0, t_ref=50.0)).tensions
    np.testing.assert_allclose(sol.tensions, exact, rtol=0, atol=TENSION_TOL)


def test_cablesim_run_with_the_plugin(tmp_path: Path, closed_form_plugin: Path) -> None:
    """``cablesim run --plugin my_tension.py`` on a scenario naming the method: it runs (in the
    Python loop), every command within the bounds and the wrench met (status "optimal" is what
    paper 002's controller reports for a feasible distribution); without the flag the file is
    refused at the method's line, exit 2."""
    path = tmp_path / "s.toml"
    text = _with_method("closed_form")
    path.write_text(text)
    args = ("run", str(path), "--quiet", "--out", str(tmp_path))
    proc = _cli(*args, "--plugin", str(closed_form_plugin), cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    log = read_mcap(tmp_path / "s.mcap")
    assert "no compiled kernel" in log.metadata["control_loop"]
    assert set(log.fields["solver_status"]) == {"optimal"}
    command = log.fields["tension_command"]
    assert np.all(command >= T_MIN - BOUND_TOL) and np.all(command <= T_MAX + BOUND_TOL)
    proc = _cli(*args, cwd=tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    line = text.splitlines().index('method = "closed_form"') + 1
    assert proc.stderr.startswith(
        f"{path}:{line}: controller.tension.method: unknown tension method 'closed_form'; "
        "registered: lp, pinv, qp"
    ), proc.stderr


#: clarabel (interior point, run at 1e-10 gap and feasibility tolerances by solve_tensions)
#: against DAQP's exact active set: ~3e-10 N apart on these tensions of up to ~1e3 N
BACKEND_TOL = 1e-6  # [N]


class ClarabelQP(TensionMethod):
    """The tension QP solved by clarabel through qpsolvers; every solve is kept in ``calls``
    as (W, w, this step's bounds lo, hi, t)."""

    calls: ClassVar[list[tuple[np.ndarray, ...]]] = []

    def solve(self, W: np.ndarray, w: np.ndarray, t_min=None, t_max=None) -> TensionSolution:
        lo, hi = self.bounds(t_min, t_max)
        problem = build_tension_qp(W, w, lo, hi, t_ref=self.t_ref)
        sol = solve_tensions(problem, solver="clarabel", fallback=self.options.fallback)
        self.calls.append((W.copy(), np.array(w, dtype=float), lo, hi, sol.tensions.copy()))
        return sol


@pytest.fixture
def clarabel_qp() -> Iterator[None]:
    register_tension_method("clarabel_qp", factory=ClarabelQP, family="qp")
    ClarabelQP.calls = []
    yield
    tension_methods.remove("clarabel_qp")


def test_a_method_of_ones_own_takes_the_per_step_bounds(tmp_path: Path, clarabel_qp: None) -> None:
    """Paper 001's computed-torque law on the CDDR gives its method new bounds every period
    (the torque limit less the pulleys' own inertia and friction): a registered method gets
    them, keeps them, and its tensions are DAQP's QP optimum for them (a different solver)."""
    text = (REPO / "scenarios" / "trevisani2006_line.toml").read_text()
    # no upper tension limit: the torque limit sets the upper bounds; a target inside the
    # bounds (an interior-point solver meets an active bound only to ~1e-6 N)
    text = text.replace('method = "lp"', 'method = "clarabel_qp"')
    text = text.replace("t_min = 0.0 ", "t_min = 5.0\nt_ref = 50.0 ")
    result = run_scenario(parse_scenario(text), out_dir=tmp_path, quiet=True, duration=0.1)
    assert result.status == "completed", result.message
    calls = ClarabelQP.calls
    assert len(calls) == 100  # one solve per control period
    uppers = np.array([hi for _, _, _, hi, _ in calls])
    assert np.ptp(uppers, axis=0).max() > 0.0  # the bounds moved from step to step
    for W, w, lo, hi, t in calls:
        assert np.all(t >= lo - BOUND_TOL) and np.all(t <= hi + BOUND_TOL)
        assert np.linalg.norm(W @ t - w) <= RESIDUAL_TOL
        exact = solve_tensions(build_tension_qp(W, w, lo, hi, t_ref=50.0)).tensions
        np.testing.assert_allclose(t, exact, rtol=0, atol=BACKEND_TOL)
    log = read_mcap(result.path)
    assert "no compiled kernel" in log.metadata["control_loop"]
    assert set(log.fields["solver_status"]) == {"optimal"}
