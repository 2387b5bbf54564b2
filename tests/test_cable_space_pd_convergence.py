"""Paper 000's set-point step (Khosravi & Taghirad 2011, §4) run on MuJoCo until it converges.

The step L2 [2, 1, 3, 4] → [5, 2, 6, 8] m with the paper's gains (Kp = 3000, Kv = 1500, Ks = 1000)
under ``CableSpacePD`` (eq. 18) on ``planar_elastic``: stable, all cables taut throughout, the
platform at rest (speed |(ẋ, ẏ)| < 1e-3 m/s) and |L2 − L2_d| ≤ 1 cm at the end.

The reference is the closed loop linearised at its fixed point, continuous and sampled (exact
zero-order-hold discretisation). Its platform modes decay at 0.0256 and 0.0337 1/s
(translation, at 2.17 and 2.45 rad/s) and 0.0035 1/s (rotation, at 3.43 rad/s). The rotation mode
is not purely rotational: its eigenvector moves the platform centre at 0.074 m/s per rad/s of
rotation rate, so after ~250 s it is the one that sets the platform speed. From the MuJoCo
state at 80 s the modal decomposition predicts the speed to fall below 1e-3 m/s for good at
~798 s — the translational modes alone would be there at ~290 s. The whole run is therefore
~850 s of simulated time; a control period of 10 ms (10 RK4 physics steps of 1 ms with the
command held) makes it affordable:

- the fastest closed-loop mode (the winch servo, 33 1/s) gives |λ|·T = 0.33 at T = 10 ms, and the
  sampled loop keeps the platform modes within 0.3% of the 1 ms loop's;
- over the violent first seconds (L2 moves by 4 m at up to 7.5 m/s) the 10 ms loop runs the same
  trajectory as the 1 ms loop, (T − T1)/2 = 4.5 ms ahead: the held command shortens the winch
  transient by about that much, and once the 1 ms run is shifted by it the two agree to < 1 mm.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import pytest
import scipy.linalg

from cablesim.analytic.khosravi2011 import (
    KhosraviModel,
    KhosraviParams,
    cable_jacobian,
    cable_lengths,
    static_equilibrium,
)
from cablesim.bridges.planar_elastic import params_from_robot
from cablesim.control.cable_space_pd import CableSpacePD
from cablesim.control.tension_distribution import solve_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.robot import Robot
from cablesim.state import RobotState

# Paper 000 §4: gains and the set-point step of the unstretched lengths L2 [m] (the scenario
# scenarios/khosravi2011_setpoint.toml); commanded tensions in [10, 1000] N.
PAPER_GAINS = {"kp": 3000.0, "kv": 1500.0, "ks": 1000.0}
L2_START = np.array([2.0, 1.0, 3.0, 4.0])  # the `home` keyframe's equilibrium
L2_TARGET = np.array([5.0, 2.0, 6.0, 8.0])
TENSION = TensionOptions(t_min=10.0, t_max=1000.0)

# Control periods [s]: the paper's experiment runs one per 1 ms physics step; the long run holds
# each command over 10 physics steps.
FINE_PERIOD = 1e-3
CONTROL_PERIOD = 1e-2
# Converged: platform speed |(ẋ, ẏ)| below this [m/s] from some time to the end.
SPEED_LIMIT = 1e-3
# The linear prediction starts from the MuJoCo state here [s] (the end of the paper's 80 s plot).
PREDICTION_START = 80.0
# Simulated duration of the long run [s]: the predicted convergence at ~799 s plus 50 s, in which
# the slowest mode's envelope falls by another e^(−0.0035·50) = 0.84. Costs ~26 s of CPU here.
CONVERGE_DURATION = 850.0
# "At the end": the speed stays below SPEED_LIMIT over this last stretch [s], several periods of
# every platform mode (≤ 2.9 s) so that no swing's peak is missed.
FINAL_WINDOW = 10.0
# Speed envelope: the maximum over consecutive windows of this length [s] — at least one period
# of each platform mode, so each window holds one peak of every mode.
ENVELOPE_WINDOW = 10.0
# The winch transient compared between the two control periods [s]: L2 moves by up to 4 m and the
# platform makes its first swings in the first 3 s.
COMPARE_DURATION = 3.0
# After this time [s] the fast winch transient (33 1/s) has decayed to e^(−33) and only the lead
# of the 10 ms loop remains between the two runs.
TRANSIENT_END = 1.0
# Late-stage decay fit [s]: from here on the translational modes are below e^(−0.0256·(500−80))
# = 2e-5 of their 80 s amplitude, ~0.2% of the rotation mode's share of the speed, so the
# envelope is a single mode.
LATE_FIT_START = 500.0

# --- tolerances -------------------------------------------------------------------------------
# Linearisation by central differences on states of O(1–40) [m, rad, m/s, rad/s]: the truncation
# error O(h²) is ~1e-12, the rounding error ~1e-16·|u|/h ~ 1e-7 of the Jacobian's O(1e3) entries.
FD_STEP = 1e-6
# Sampled vs 1 ms loop, platform modes' decay rates (relative): a 1% rate error moves the
# predicted convergence (~720 s of decay after 80 s) by ~7 s. Measured: 0.3% (rotation mode).
SAMPLED_RATE_TOL = 1e-2
# Platform modes' frequencies, sampled vs 1 ms loop (relative): the hold's phase lag at ≤ 3.4
# rad/s is ω·T/2 ≤ 0.017 rad, second order in the frequency. Measured: 4e-6.
SAMPLED_FREQUENCY_TOL = 1e-4
# The fastest mode against the control rate: the hold is a good approximation of the continuous
# law while |λ|·T ≪ 1 (a forward step of the fast mode; ZOH stays stable up to |λ|·T ≈ 2).
FAST_MODE_STEP_LIMIT = 0.5
# 10 ms vs 1 ms control, unshifted: if the 10 ms run is the 1 ms run advanced by δ = (T − T1)/2,
# they differ by at most δ·max|ż| for every recorded z (pose, L2, tension); 25% above covers the
# second-order remainder below. Measured: 1.02 δ·max|ż| (pose), 1.01 (L2), 1.01 (tension).
LEAD_BOUND_FACTOR = 1.25
# 10 ms vs the 1 ms run advanced by δ, after TRANSIENT_END: the remainder is second order (the
# change of the transient's shape), a few per cent of the unshifted difference. Measured: 4.5%
# (pose), 3.2% (L2), 5.9% (tension).
SHIFTED_FRACTION = 0.1
# Cables taut: the tensions are sampled at the control instants, so between samples a tension
# can dip by up to max|τ̇|·T/2 with τ̇ = K (L̇1 − L̇2) while taut; that bound is the tolerance
# (computed from the run). The commanded tensions meet t_min to the distribution's BOUND_TOL.
# Speed envelope against the sampled loop's modal prediction from the 80 s state (relative): the
# 80 s state still swings by ~0.1 m, so the nonlinear terms are O(1e-3) of the motion. Measured:
# ≤ 0.5% over [80, 850] s.
ENVELOPE_TOL = 2e-2
# Convergence time against its prediction [s]: the speed of the rotation mode peaks twice per
# cycle (every π/3.43 = 0.92 s) and each peak is 0.3% lower than the last, so a 0.3% amplitude
# error moves the crossing by one peak; 5 s allows a 1.7% error. Measured: 0.9 s.
CONVERGE_TIME_TOL = 5.0
# Late-stage decay rate against the slowest platform mode (relative): the residue of the
# translational modes (~0.2%) and the envelope's sampling (one peak per window, 10 ms samples of
# a 3.4 rad/s swing: (ωT)²/8 = 1.5e-4). Measured: 0.1%.
LATE_RATE_TOL = 1e-2
# Final |L2 − L2_d| [m] asked of the experiment; the fixed point itself is 1.3 mm off the target
# (the QP's internal force is not the target equilibrium's, tests/test_cable_space_pd.py).
FINAL_REST_LENGTH_TOL = 1e-2


@dataclass
class Run:
    """A closed loop sampled at its control instants (N samples, first to last)."""

    t: np.ndarray  # [s], (N,)
    y: np.ndarray  # analytic state [x, y, φ, q, ẋ, ẏ, φ̇, q̇], (N, 14)
    rest_length: np.ndarray  # L2 [m], (N, m)
    tension: np.ndarray  # the cables' tensions [N], (N, m)
    stretch_rate: np.ndarray  # L̇1 − L̇2 [m/s], (N, m)
    tension_command: np.ndarray  # the distribution's tensions [N], (N, m)
    feasible: bool

    @property
    def speed(self) -> np.ndarray:
        """Platform speed |(ẋ, ẏ)| [m/s], (N,)."""
        return np.hypot(self.y[:, 7], self.y[:, 8])


def _robot() -> Robot:
    return Robot.load("planar_elastic")


def _controller(params: KhosraviParams) -> CableSpacePD:
    g = PAPER_GAINS
    return CableSpacePD(
        params, g["kp"], g["kv"], g["ks"], target_rest_length=L2_TARGET, tension=TENSION
    )


def _vector(state: RobotState) -> np.ndarray:
    """The analytic model's state layout from a RobotState, shape (14,)."""
    return np.concatenate(
        [state.task_position, state.motor_angle, state.task_velocity, state.motor_velocity]
    )


def _run(period: float, duration: float) -> Run:
    """The paper step on MuJoCo (RK4, 1 ms), one command held over each control period."""
    robot = _robot()
    nstep = round(period / robot.timestep)
    assert abs(nstep * robot.timestep - period) < 1e-12, "period must be a multiple of the step"
    params = params_from_robot(robot)
    ctl = _controller(params)
    n = round(duration / period) + 1
    m = robot.n_cables
    t = np.empty(n)
    y = np.empty((n, 14))
    rest, tension, stretch, command = (np.empty((n, m)) for _ in range(4))
    feasible = True
    state = robot.state()
    ctl.reset(state)
    for k in range(n):
        out = ctl.compute(state.t, state, None)
        t[k], y[k] = state.t, _vector(state)
        rest[k], tension[k], command[k] = (
            state.cable_rest_length,
            state.tension,
            out.tension_command,
        )
        stretch[k] = state.cable_velocity - params.winch_radius * state.motor_velocity
        feasible &= out.feasible
        if k < n - 1:
            robot.step(out.command, nstep=nstep)
            state = robot.state()
    assert not robot.warning_counts(), robot.warning_counts()
    return Run(t, y, rest, tension, stretch, command, feasible)


@cache
def _linearisation() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The closed loop linearised at its fixed point y*.

    Returns y* (14,), the plant's A_p = ∂f/∂y (14, 14) and B = ∂f/∂u (14, 4) at (y*, u*), and the
    law's gain K_c = ∂u/∂y (4, 14) — all by central differences of the analytic plant
    (eqs. 13–14) and of the controller. The fixed point: the pose is the static equilibrium of
    L2_d, and L2 rests off L2_d by (τ_eq − t*)/(Kp/r² + K), with the distribution's tensions t*
    solved by clarabel (independently of the controller's DAQP path).
    """
    p = params_from_robot(_robot())
    plant = KhosraviModel(p)
    ctl = _controller(p)
    r, K = p.winch_radius, p.stiffness
    pose = static_equilibrium(L2_TARGET, p).pose
    tau_eq = K * (cable_lengths(pose, p) - L2_TARGET)
    W = -cable_jacobian(pose, p).T
    t_star = solve_tensions(
        W, -p.gravity_wrench, TENSION.t_min, TENSION.t_max, solver="clarabel"
    ).tensions
    rest = L2_TARGET + (tau_eq - t_star) / (PAPER_GAINS["kp"] / r**2 + K)
    y_star = np.concatenate([pose, (rest - p.L0) / r, np.zeros(7)])

    def law(y: np.ndarray) -> np.ndarray:
        plant.y = y.copy()
        return ctl.compute(0.0, plant.state(), None).command

    u_star = law(y_star)
    assert np.max(np.abs(plant.derivative(0.0, y_star, u_star))) < 1e-9, "not a fixed point"

    def jac(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray) -> np.ndarray:
        cols = [
            (fun(x + FD_STEP * e) - fun(x - FD_STEP * e)) / (2 * FD_STEP) for e in np.eye(x.size)
        ]
        return np.column_stack(cols)

    A_p = jac(lambda y: plant.derivative(0.0, y, u_star), y_star)
    B = jac(lambda u: plant.derivative(0.0, y_star, u), u_star)
    K_c = jac(law, y_star)
    return y_star, A_p, B, K_c


def _sampled_map(period: float) -> np.ndarray:
    """Ad (14, 14): the state one control period later under a held command, linearised.

    Exact zero-order hold: exp([[A_p, B], [0, 0]]·T) = [[Φ, Γ], [0, I]], Ad = Φ + Γ K_c.
    """
    _, A_p, B, K_c = _linearisation()
    n, m = B.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n], aug[:n, n:] = A_p, B
    E = scipy.linalg.expm(aug * period)
    return E[:n, :n] + E[:n, n:] @ K_c


def _rates(period: float | None) -> np.ndarray:
    """Continuous-time eigenvalues [1/s] of the loop (period None) or of its sampled map."""
    _, A_p, B, K_c = _linearisation()
    if period is None:
        return np.linalg.eigvals(A_p + B @ K_c)
    return np.log(np.linalg.eigvals(_sampled_map(period)).astype(complex)) / period


def _platform_modes(lam: np.ndarray) -> np.ndarray:
    """The three oscillatory (platform) modes, one of each pair, slowest decay first."""
    osc = lam[lam.imag > 1e-6]
    return osc[np.argsort(-osc.real)]


def _envelope(t: np.ndarray, v: np.ndarray, start: float, stop: float) -> tuple[np.ndarray, ...]:
    """Window centres [s] and the maximum of ``v`` over consecutive ENVELOPE_WINDOW windows."""
    edges = np.arange(start, stop - ENVELOPE_WINDOW + 1e-9, ENVELOPE_WINDOW)
    peaks = np.array([np.max(v[(t >= a) & (t < a + ENVELOPE_WINDOW)]) for a in edges])
    return edges + 0.5 * ENVELOPE_WINDOW, peaks


def _predicted_speed(y0: np.ndarray, samples: int, translational_only: bool = False) -> np.ndarray:
    """Platform speed [m/s] at the next ``samples`` control instants (0 = now) from state ``y0``,
    by the modal decomposition of the sampled loop: e_k = V diag(μ^k) V⁻¹ e_0.
    ``translational_only`` drops the slowest (rotation) mode pair."""
    y_star = _linearisation()[0]
    mu, V = np.linalg.eig(_sampled_map(CONTROL_PERIOD))
    c = np.linalg.solve(V, y0 - y_star)
    if translational_only:  # the pair of largest |μ|: the slowest decay
        c = np.where(np.abs(mu) < np.max(np.abs(mu)) - 1e-12, c, 0.0)
    k = np.arange(samples)
    velocity = (V[7:9] @ (c[:, None] * np.exp(np.log(mu.astype(complex))[:, None] * k))).real
    return np.hypot(velocity[0], velocity[1])


def _converge_time(t: np.ndarray, speed: np.ndarray) -> float:
    """The last sample time [s] at which the speed is ≥ SPEED_LIMIT."""
    above = np.nonzero(speed >= SPEED_LIMIT)[0]
    return float(t[above[-1]])


# --- the loop's eigenvalues -------------------------------------------------------------------
def test_sampled_loop_keeps_the_platform_modes() -> None:
    """Holding the command for 10 ms leaves the loop stable and its platform modes unchanged.

    Measured: continuous fastest mode −33.1 1/s (|λ|T = 0.33); platform modes −0.00351 ± 3.427j,
    −0.0256 ± 2.169j, −0.0337 ± 2.454j 1/s, at 10 ms −0.00352, −0.0256, −0.0337 (≤ 0.3%); the
    winch servo's fast modes become −40.7 1/s in the sampled loop (the hold adds effort early in
    each period) and its slow ones stay at −2.18 to −2.27 1/s.
    """
    continuous = _rates(None)
    assert np.max(continuous.real) < 0.0
    fastest = np.max(np.abs(continuous))
    assert fastest * CONTROL_PERIOD < FAST_MODE_STEP_LIMIT, fastest
    assert fastest > 20.0  # the winch servo, Kv/Im ≈ 37 1/s: the check compares the right mode

    fine, coarse = _platform_modes(_rates(FINE_PERIOD)), _platform_modes(_rates(CONTROL_PERIOD))
    assert coarse.size == 3
    assert np.max(np.abs(np.linalg.eigvals(_sampled_map(CONTROL_PERIOD)))) < 1.0
    np.testing.assert_allclose(coarse.real, fine.real, rtol=SAMPLED_RATE_TOL)
    np.testing.assert_allclose(coarse.imag, fine.imag, rtol=SAMPLED_FREQUENCY_TOL)
    # the 1 ms loop is the continuous one to the same accuracy
    np.testing.assert_allclose(fine.real, _platform_modes(continuous).real, rtol=SAMPLED_RATE_TOL)
    # the weak damping that makes the long run necessary: the slowest mode is the rotation's
    # (its angular share of the velocity), it decays 7× slower than the translational ones
    assert -coarse[0].real < 0.01 < -coarse[1].real


def test_1ms_and_10ms_control_loops_agree() -> None:
    """Over the winch transient the 10 ms loop runs the 1 ms loop's trajectory, δ = 4.5 ms ahead.

    Measured over 3 s: unshifted max differences 11.9 mm (pose), 33.8 mm (L2), 3.36 N (tension)
    — each within 2% of δ·max|ż|; after 1 s, against the 1 ms run advanced by δ: 0.53 mm,
    0.13 mm, 0.073 N.
    """
    fine, coarse = _run(FINE_PERIOD, COMPARE_DURATION), _run(CONTROL_PERIOD, COMPARE_DURATION)
    assert np.max(np.abs(coarse.rest_length[-1] - L2_START)) > 3.0  # the large motion
    lead = 0.5 * (CONTROL_PERIOD - FINE_PERIOD)
    late = coarse.t >= TRANSIENT_END
    for name, z_fine, z_coarse in (
        ("pose", fine.y[:, :3], coarse.y[:, :3]),
        ("L2", fine.rest_length, coarse.rest_length),
        ("tension", fine.tension, coarse.tension),
    ):
        rate = np.max(np.abs(np.diff(z_fine, axis=0))) / FINE_PERIOD
        same_time = np.column_stack(
            [np.interp(coarse.t, fine.t, z_fine[:, j]) for j in range(z_fine.shape[1])]
        )
        unshifted = np.max(np.abs(z_coarse - same_time))
        assert unshifted <= LEAD_BOUND_FACTOR * lead * rate, (name, unshifted, lead * rate)
        advanced = np.column_stack(
            [np.interp(coarse.t + lead, fine.t, z_fine[:, j]) for j in range(z_fine.shape[1])]
        )
        ok = late & (coarse.t + lead <= fine.t[-1])
        shifted = np.max(np.abs(z_coarse - advanced)[ok])
        unshifted_late = np.max(np.abs(z_coarse - same_time)[ok])
        assert shifted <= SHIFTED_FRACTION * unshifted_late, (name, shifted, unshifted_late)


# --- the long run -----------------------------------------------------------------------------
@pytest.mark.slow
def test_paper_step_converges_on_mujoco() -> None:
    """The full paper step to rest: taut, converged, on target, decaying as predicted.

    Measured (10 ms control): min tension 33.4 N (dip bound 3.8 N); speed below 1e-3 m/s from
    798.4 s on (predicted from the 80 s state: 797.5 s; translational modes alone: 292 s); speed
    envelope within 0.5% of the prediction; 8.6e-4 m/s over the last 10 s; late decay rate
    0.003516 1/s (slowest mode 0.003519 1/s); final max |L2 − L2_d| = 1.3 mm. The angular
    rate is then still ~0.013 rad/s: the rotation mode has ~14× more rotation than translation.
    """
    run = _run(CONTROL_PERIOD, CONVERGE_DURATION)
    speed = run.speed

    # all cables taut throughout, commanded and actual
    assert run.feasible
    assert np.min(run.tension_command) >= TENSION.t_min - BOUND_TOL
    K = params_from_robot(_robot()).stiffness
    dip = K * np.max(np.abs(run.stretch_rate)) * 0.5 * CONTROL_PERIOD
    assert np.min(run.tension) - dip >= TENSION.t_min, (np.min(run.tension), dip)

    # converged and on target at the end
    final = run.t >= run.t[-1] - FINAL_WINDOW
    assert np.max(speed[final]) < SPEED_LIMIT, np.max(speed[final])
    final_error = np.max(np.abs(run.rest_length[-1] - L2_TARGET))
    assert final_error <= FINAL_REST_LENGTH_TOL, final_error

    # the decay follows the sampled loop's modes from the 80 s state on
    k0 = int(np.argmin(np.abs(run.t - PREDICTION_START)))
    assert abs(run.t[k0] - PREDICTION_START) < 1e-6
    predicted = _predicted_speed(run.y[k0], run.t.size - k0)
    t_late = run.t[k0:]
    _, observed_env = _envelope(t_late, speed[k0:], PREDICTION_START, run.t[-1])
    _, predicted_env = _envelope(t_late, predicted, PREDICTION_START, run.t[-1])
    np.testing.assert_allclose(observed_env, predicted_env, rtol=ENVELOPE_TOL)
    converged_at = _converge_time(run.t, speed)
    predicted_at = _converge_time(t_late, predicted)
    assert abs(converged_at - predicted_at) <= CONVERGE_TIME_TOL, (converged_at, predicted_at)
    # the rotation mode sets the time: without it the speed would settle in well under half
    translational_at = _converge_time(t_late, _predicted_speed(run.y[k0], t_late.size, True))
    assert translational_at < 0.5 * converged_at, (translational_at, converged_at)

    # the late envelope is the slowest mode alone: its decay rate is that mode's
    centres, peaks = _envelope(run.t, speed, LATE_FIT_START, run.t[-1])
    rate = -np.polyfit(centres, np.log(peaks), 1)[0]
    slowest = -_platform_modes(_rates(CONTROL_PERIOD))[0].real
    assert abs(rate / slowest - 1.0) <= LATE_RATE_TOL, (rate, slowest)
