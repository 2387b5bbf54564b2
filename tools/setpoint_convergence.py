"""How long paper 000's set-point step takes to come to rest on MuJoCo, against its linearisation.

Runs the step L2 [2, 1, 3, 4] → [5, 2, 6, 8] m under ``CableSpacePD`` (eq. 18, Kp = 3000,
Kv = 1500, Ks = 1000, QP tensions in [10, 1000] N) on ``planar_elastic`` (RK4, 1 ms), one command
held over each control period, and prints

- the closed loop's platform modes, linearised at its fixed point (continuous and sampled with a
  zero-order hold at the control period);
- the envelope of the platform speed |(ẋ, ẏ)| and of the angular rate |φ̇| (maximum per window),
  beside the envelope that the sampled loop's modes predict from the state at ``--from``;
- when the speed falls below ``--limit`` for good, observed and predicted, and the predictions
  of the translational modes alone and of the angular rate.

    python tools/setpoint_convergence.py [--period 0.01] [--duration 850] [--from 80]
        [--limit 1e-3] [--window 10] [--every 50] [--png speed.png]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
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
from cablesim.robot import Robot

# Paper 000 §4 (scenarios/khosravi2011_setpoint.toml)
KP, KV, KS = 3000.0, 1500.0, 1000.0
L2_TARGET = np.array([5.0, 2.0, 6.0, 8.0])  # [m]
TENSION = TensionOptions(t_min=10.0, t_max=1000.0)
# central-difference step of the linearisation, on states of O(1–40) [m, rad, m/s, rad/s]
FD_STEP = 1e-6

_VX, _VY, _WZ = 7, 8, 9  # ẋ, ẏ, φ̇ in the state [x, y, φ, q1..q4, ẋ, ẏ, φ̇, q̇1..q̇4]


def controller(params: KhosraviParams) -> CableSpacePD:
    """The paper's law with the scenario's tension bounds."""
    return CableSpacePD(params, KP, KV, KS, target_rest_length=L2_TARGET, tension=TENSION)


@dataclass
class Linearisation:
    """The loop at its fixed point y* (14,): plant A_p (14, 14), B (14, 4), law K_c (4, 14)."""

    y_star: np.ndarray
    A_p: np.ndarray
    B: np.ndarray
    K_c: np.ndarray

    def continuous(self) -> np.ndarray:
        """ẏ ≈ A (y − y*) with A = A_p + B K_c, shape (14, 14) [1/s]."""
        return self.A_p + self.B @ self.K_c

    def sampled(self, period: float) -> np.ndarray:
        """y(t + T) − y* ≈ Ad (y(t) − y*) under a held command (exact ZOH), shape (14, 14)."""
        n, m = self.B.shape
        aug = np.zeros((n + m, n + m))
        aug[:n, :n], aug[:n, n:] = self.A_p, self.B
        E = scipy.linalg.expm(aug * period)
        return E[:n, :n] + E[:n, n:] @ self.K_c


def _jacobian(fun: Callable[[np.ndarray], np.ndarray], x: np.ndarray) -> np.ndarray:
    cols = [(fun(x + FD_STEP * e) - fun(x - FD_STEP * e)) / (2 * FD_STEP) for e in np.eye(x.size)]
    return np.column_stack(cols)


def linearise(params: KhosraviParams) -> Linearisation:
    """Central differences of the analytic plant (eqs. 13–14) and of the law at the fixed point:
    the static equilibrium pose of L2_d, with L2 off L2_d by (τ_eq − t*)/(Kp/r² + K)."""
    plant = KhosraviModel(params)
    ctl = controller(params)
    r, K = params.winch_radius, params.stiffness
    pose = static_equilibrium(L2_TARGET, params).pose
    tau_eq = K * (cable_lengths(pose, params) - L2_TARGET)
    W = -cable_jacobian(pose, params).T
    t_star = solve_tensions(W, -params.gravity_wrench, TENSION.t_min, TENSION.t_max).tensions
    rest = L2_TARGET + (tau_eq - t_star) / (KP / r**2 + K)
    y_star = np.concatenate([pose, (rest - params.L0) / r, np.zeros(7)])

    def law(y: np.ndarray) -> np.ndarray:
        plant.y = y.copy()
        return ctl.compute(0.0, plant.state(), None).command

    u_star = law(y_star)
    return Linearisation(
        y_star,
        _jacobian(lambda y: plant.derivative(0.0, y, u_star), y_star),
        _jacobian(lambda u: plant.derivative(0.0, y_star, u), u_star),
        _jacobian(law, y_star),
    )


def platform_modes(eigenvalues: np.ndarray) -> np.ndarray:
    """The oscillatory modes (one of each pair), slowest decay first [1/s]."""
    osc = eigenvalues[eigenvalues.imag > 1e-6]
    return osc[np.argsort(-osc.real)]


def simulate(period: float, duration: float) -> tuple[np.ndarray, np.ndarray, float]:
    """The step on MuJoCo. Returns the control instants t [s] (N,), the states y (N, 14) in the
    analytic layout and the smallest cable tension seen [N]."""
    robot = Robot.load("planar_elastic")
    nstep = round(period / robot.timestep)
    ctl = controller(params_from_robot(robot))
    n = round(duration / (nstep * robot.timestep)) + 1
    t, y = np.empty(n), np.empty((n, 14))
    t_min = np.inf
    state = robot.state()
    ctl.reset(state)
    for k in range(n):
        t[k] = state.t
        y[k] = np.concatenate(
            [state.task_position, state.motor_angle, state.task_velocity, state.motor_velocity]
        )
        t_min = min(t_min, float(np.min(state.tension)))
        if k < n - 1:
            robot.step(ctl.compute(state.t, state, None).command, nstep=nstep)
            state = robot.state()
    return t, y, t_min


def modal_prediction(
    Ad: np.ndarray, y_star: np.ndarray, y0: np.ndarray, samples: int, keep: np.ndarray | None = None
) -> np.ndarray:
    """States (samples, 14) at the next control instants from y0 by e_k = V diag(μ^k) V⁻¹ e_0;
    ``keep`` (bool, (14,)) drops the other modes."""
    mu, V = np.linalg.eig(Ad)
    c = np.linalg.solve(V, y0 - y_star)
    if keep is not None:
        c = np.where(keep, c, 0.0)
    k = np.arange(samples)
    return y_star + (V @ (c[:, None] * np.exp(np.log(mu.astype(complex))[:, None] * k))).real.T


def envelope(t: np.ndarray, v: np.ndarray, window: float) -> tuple[np.ndarray, np.ndarray]:
    """Window starts [s] and the maximum of |v| over consecutive windows of ``window`` [s]."""
    starts = np.arange(t[0], t[-1] - window + 1e-9, window)
    return starts, np.array([np.max(np.abs(v[(t >= a) & (t < a + window)])) for a in starts])


def settle_time(t: np.ndarray, v: np.ndarray, limit: float) -> float:
    """The last time [s] at which |v| ≥ limit (NaN if it never falls below within ``t``)."""
    above = np.nonzero(np.abs(v) >= limit)[0]
    if above.size == 0:
        return float(t[0])
    return float("nan") if above[-1] == t.size - 1 else float(t[above[-1]])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--period", type=float, default=0.01, help="control period [s]")
    parser.add_argument("--duration", type=float, default=850.0, help="simulated time [s]")
    parser.add_argument(
        "--from", dest="start", type=float, default=80.0, help="prediction start [s]"
    )
    parser.add_argument("--limit", type=float, default=1e-3, help="speed at rest [m/s]")
    parser.add_argument("--window", type=float, default=10.0, help="envelope window [s]")
    parser.add_argument("--every", type=float, default=50.0, help="table row spacing [s]")
    parser.add_argument("--png", type=Path, default=None, help="write speed vs time here")
    args = parser.parse_args()

    params = params_from_robot(Robot.load("planar_elastic"))
    lin = linearise(params)
    Ad = lin.sampled(args.period)
    continuous = np.linalg.eigvals(lin.continuous())
    sampled = np.log(np.linalg.eigvals(Ad).astype(complex)) / args.period
    print("platform modes of the linearised loop [1/s]: decay rate, frequency [rad/s]")
    for a, b in zip(platform_modes(continuous), platform_modes(sampled), strict=True):
        print(
            f"  continuous {-a.real:.5f} @ {a.imag:.4f}   "
            f"sampled at {args.period * 1e3:g} ms {-b.real:.5f} @ {b.imag:.4f}"
        )
    print(
        f"  fastest mode {np.max(np.abs(continuous)):.1f} 1/s (|λ|·T = "
        f"{np.max(np.abs(continuous)) * args.period:.2f})"
    )

    wall = time.perf_counter()
    t, y, t_min = simulate(args.period, args.duration)
    wall = time.perf_counter() - wall
    speed = np.hypot(y[:, _VX], y[:, _VY])
    k0 = int(np.argmin(np.abs(t - args.start)))
    tp = t[k0:]
    pred = modal_prediction(Ad, lin.y_star, y[k0], tp.size)
    pred_speed = np.hypot(pred[:, _VX], pred[:, _VY])
    # the translational modes alone: every mode but the slowest platform pair
    mu, _ = np.linalg.eig(Ad)
    slowest = np.max(np.abs(mu[np.abs(mu.imag) > 1e-9]))
    trans = modal_prediction(Ad, lin.y_star, y[k0], tp.size, keep=np.abs(mu) < slowest - 1e-12)

    print(
        f"\nMuJoCo, control period {args.period * 1e3:g} ms: {args.duration:g} s simulated "
        f"in {wall:.1f} s; smallest cable tension {t_min:.1f} N"
    )
    print(f"envelopes over {args.window:g} s windows (prediction from the state at {tp[0]:g} s)")
    print(f"  {'t [s]':>7} {'speed [m/s]':>12} {'predicted':>10} {'|φ̇| [rad/s]':>12}")
    starts, speed_env = envelope(t, speed, args.window)
    _, rate_env = envelope(t, y[:, _WZ], args.window)
    pstarts, pred_env = envelope(tp, pred_speed, args.window)
    for a, s, w in zip(starts, speed_env, rate_env, strict=True):
        if abs(a / args.every - round(a / args.every)) > 1e-9:
            continue
        j = np.nonzero(np.abs(pstarts - a) < 1e-9)[0]
        p = f"{pred_env[j[0]]:10.3e}" if j.size else f"{'':10}"
        print(f"  {a:7.0f} {s:12.3e} {p} {w:12.3e}")

    observed = settle_time(t, speed, args.limit)
    predicted = settle_time(tp, pred_speed, args.limit)
    translational = settle_time(tp, np.hypot(trans[:, _VX], trans[:, _VY]), args.limit)
    print(
        f"\nspeed below {args.limit:g} m/s for good from: observed {observed:.1f} s, "
        f"predicted {predicted:.1f} s (translational modes alone: {translational:.1f} s)"
    )
    # the angular rate needs longer than the run: extend the prediction to 2000 s beyond the end
    samples = tp.size + round(2000.0 / args.period)
    rate_pred = modal_prediction(Ad, lin.y_star, y[k0], samples)[:, _WZ]
    t_rate = tp[0] + args.period * np.arange(samples)
    print(
        f"angular rate below {args.limit:g} rad/s for good from: predicted "
        f"{settle_time(t_rate, rate_pred, args.limit):.1f} s; at the end of the run "
        f"|φ̇| = {rate_env[-1]:.2e} rad/s"
    )

    if args.png is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
        ax.semilogy(t, np.maximum(speed, 1e-7), lw=0.3, color="0.6", label="speed |(ẋ, ẏ)|")
        ax.semilogy(starts + 0.5 * args.window, speed_env, lw=1.5, label="envelope (MuJoCo)")
        ax.semilogy(
            pstarts + 0.5 * args.window,
            pred_env,
            "--",
            lw=1.2,
            label=f"linearised loop from {tp[0]:g} s",
        )
        ax.axhline(args.limit, color="k", lw=0.8, ls=":")
        if np.isfinite(observed):
            ax.axvline(observed, color="k", lw=0.8, ls=":")
        ax.set(
            xlabel="t [s]",
            ylabel="platform speed [m/s]",
            ylim=(1e-4, None),
            title="Paper 000 set-point step, Kp = 3000, Kv = 1500, Ks = 1000",
        )
        ax.legend(loc="upper right")
        fig.savefig(args.png, dpi=120)
        print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
