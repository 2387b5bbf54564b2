"""The analytic plants' integrator in compiled code: the explicit Runge–Kutta pair DOP853 of
Hairer, Nørsett and Wanner (*Solving Ordinary Differential Equations I*, 2nd ed., Sec. II.5 and
II.10: order 8 with the 5th- and 3rd-order error estimators, 12 stages per step, the last stage
reused as the next step's first), with the step-size control scipy's ``solve_ivp(method="DOP853")``
uses (error norm ``|h| ‖e5‖² / sqrt(n (‖e5‖² + 0.01 ‖e3‖²))`` over the mixed scale
``atol + rtol max(|y|, |y_new|)``, safety 0.9, step factors 0.2 … 10 and the exponent −1/8, the
last step cut to end at ``t0 + T``), so that :func:`advance` takes the steps of
:meth:`cablesim.analytic.base.AnalyticModel.advance`, a fresh integration per control period.
One difference: scipy picks each period's first step by Hairer's rule (one more derivative
evaluation); :func:`advance` does so only where the step size its controller proposed at the
end of the period before (kept in its work arrays) is shorter than the period, and otherwise
tries the whole period at once. Wherever Hairer's rule gives a step that covers the period too
(every period of the seed scenarios but the first of Khosravi's, which starts from the rule) the
two take the same single step, bit for bit; elsewhere both steps are accepted by the same error
control, within the tolerances. A period of one step costs 13 evaluations instead of 14.

The method's coefficients are the published tableau; the numbers are taken from scipy's copy of it
(``scipy.integrate._ivp.dop853_coefficients``) and checked against the order conditions by the
tests. The right-hand side is chosen at compile time from a literal kind code, as the loop's
controllers are (:mod:`cablesim.compiled.dispatch`): :data:`DERIVATIVE_KINDS` maps each plant's
derivative kernel ``f(t, y, u, params, dy)`` to its code. A new analytic plant adopts the
integrator with a derivative kernel and one entry in that table (see
:mod:`cablesim.compiled.plant_kntu`, :mod:`~cablesim.compiled.plant_khosravi`,
:mod:`~cablesim.compiled.plant_trevisani` and :mod:`~cablesim.compiled.plant_generic`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import literally, njit, types
from numba.extending import overload
from scipy.integrate._ivp import dop853_coefficients as _tableau

from cablesim.compiled.plant_generic import generic_derivative
from cablesim.compiled.plant_khosravi import khosravi_derivative
from cablesim.compiled.plant_kntu import kntu_derivative
from cablesim.compiled.plant_trevisani import trevisani_derivative

__all__ = [
    "ADVANCE_FAILED",
    "ADVANCE_OK",
    "DERIVATIVE_KINDS",
    "TABLEAU",
    "advance",
    "call_derivative",
    "work_arrays",
]

ADVANCE_OK = 0
ADVANCE_FAILED = 1  # the step size fell below 10 ulp of t (a non-finite or too stiff derivative)

N_STAGES = int(_tableau.N_STAGES)
#: (A (12, 12), B (12,), C (12,), E3 (13,), E5 (13,)): the DOP853 tableau; E3/E5 weigh the 12
#: stages and the derivative at the new point
TABLEAU = (
    np.ascontiguousarray(_tableau.A[:N_STAGES, :N_STAGES], dtype=np.float64),
    np.ascontiguousarray(_tableau.B, dtype=np.float64),
    np.ascontiguousarray(_tableau.C[:N_STAGES], dtype=np.float64),
    np.ascontiguousarray(_tableau.E3, dtype=np.float64),
    np.ascontiguousarray(_tableau.E5, dtype=np.float64),
)
_A, _B, _C, _E3, _E5 = TABLEAU
_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0
_ERROR_EXPONENT = -1.0 / 8.0  # −1 / (error estimator order 7 + 1)

#: derivative kernel → kind code (the literal :func:`advance` is compiled for)
DERIVATIVE_KINDS = {
    kntu_derivative: 0,
    khosravi_derivative: 1,
    trevisani_derivative: 2,
    generic_derivative: 3,
}
_DERIVATIVES = {code: kernel for kernel, code in DERIVATIVE_KINDS.items()}


def call_derivative(kind: int, t: float, y: Any, u: Any, params: Any, dy: Any) -> None:
    """The derivative kernel of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_derivative runs in compiled code only")


@overload(call_derivative, prefer_literal=True)
def _call_derivative(kind: Any, t: Any, y: Any, u: Any, params: Any, dy: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _DERIVATIVES[kind.literal_value]

    def call(kind: Any, t: Any, y: Any, u: Any, params: Any, dy: Any) -> None:
        kernel(t, y, u, params, dy)

    return call


@njit(cache=True)
def _rms(x: np.ndarray, scale: np.ndarray) -> float:
    # scipy's norm(x / scale): the Euclidean norm over sqrt(n)
    s = 0.0
    for i in range(x.shape[0]):
        v = x[i] / scale[i]
        s += v * v
    return math.sqrt(s) / math.sqrt(x.shape[0])


@njit(cache=True)
def _combine(K: np.ndarray, weights: np.ndarray, stages: int, out: np.ndarray) -> None:
    # out ← Σ_{j < stages} weights[j] K[j], summed in the order of j for each entry
    for i in range(out.shape[0]):
        out[i] = 0.0
    for j in range(stages):
        w = weights[j]
        if w != 0.0:
            for i in range(out.shape[0]):
                out[i] += K[j, i] * w


@njit(cache=True)
def work_arrays(n: int) -> Any:
    """The integrator's work arrays for a state of ``n`` values: (K (13, n), f, y_new, stage,
    scale, the 5th- and 3rd-order error estimates (n,) each, the step size proposed after the
    last accepted step [s] (1,), 0 before the first); made once and passed to every
    :func:`advance` (the plant's block of periods allocates nothing per period, and each
    period starts from the step the one before it proposed)."""
    return (
        np.empty((N_STAGES + 1, n)),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.empty(n),
        np.zeros(1),
    )


@njit(cache=True)
def advance(
    kind: int,
    params: Any,
    y: np.ndarray,
    u: np.ndarray,
    t0: float,
    duration: float,
    rtol: float,
    atol: float,
    work: Any,
) -> int:
    """Integrate dy/dt = f(t, y, u) from ``t0`` over ``duration`` [s] with ``u`` held, in place
    in ``y`` (shape (n,)), ``f`` the derivative kernel of ``kind`` (:data:`DERIVATIVE_KINDS`;
    a compile-time constant); ``work`` from :func:`work_arrays` (n) (overwritten). Returns
    :data:`ADVANCE_OK` or :data:`ADVANCE_FAILED` (``y`` then holds the last accepted point)."""
    literally(kind)
    n = y.shape[0]
    t_bound = t0 + duration
    if duration <= 0.0:
        return ADVANCE_OK
    K, f, y_new, stage, scale, err5, err3, carry = work
    call_derivative(kind, t0, y, u, params, f)
    if carry[0] >= duration:
        # the step the last period's controller proposed covers this period: its one step, as
        # the initial step's rule gives it wherever that covers the period too
        h_abs = duration
    else:
        # initial step (Hairer, Nørsett & Wanner, Sec. II.4), as scipy's select_initial_step
        for i in range(n):
            scale[i] = atol + abs(y[i]) * rtol
        d0 = _rms(y, scale)
        d1 = _rms(f, scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, duration)
        for i in range(n):
            stage[i] = y[i] + h0 * f[i]
        call_derivative(kind, t0 + h0, stage, u, params, K[1])
        for i in range(n):
            K[1, i] = K[1, i] - f[i]
        d2 = _rms(K[1], scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
        h_abs = min(100.0 * h0, h1, duration)
    if not math.isfinite(h_abs):  # a non-finite state or derivative: no step to take
        return ADVANCE_FAILED

    t = t0
    while t != t_bound:
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs < min_step:
            h_abs = min_step
        if not math.isfinite(h_abs):
            return ADVANCE_FAILED
        rejected = False
        while True:
            if not h_abs >= min_step:  # too small, or NaN from a non-finite derivative
                return ADVANCE_FAILED
            t_new = t + h_abs
            if t_new - t_bound > 0.0:
                t_new = t_bound
            h = t_new - t
            h_abs = abs(h)
            # one DOP853 step: stages 1 … 11 from K[0] = f; the sums over the stages run in
            # their order for each entry (the tableau's zeros skipped: adding 0 · K changes no
            # finite sum), entry by entry inside, so that they vectorise
            for i in range(n):
                K[0, i] = f[i]
            for s in range(1, N_STAGES):
                _combine(K, _A[s], s, stage)
                for i in range(n):
                    stage[i] = y[i] + stage[i] * h
                call_derivative(kind, t + _C[s] * h, stage, u, params, K[s])
            _combine(K, _B, N_STAGES, y_new)
            for i in range(n):
                y_new[i] = y[i] + h * y_new[i]
            call_derivative(kind, t + h, y_new, u, params, K[N_STAGES])
            # error norm of the 5th- and 3rd-order estimators
            _combine(K, _E5, N_STAGES + 1, err5)
            _combine(K, _E3, N_STAGES + 1, err3)
            e5 = 0.0
            e3 = 0.0
            for i in range(n):
                sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                a5 = err5[i] / sc
                a3 = err3[i] / sc
                e5 += a5 * a5
                e3 += a3 * a3
            if e5 == 0.0 and e3 == 0.0:
                error_norm = 0.0
            else:
                error_norm = h_abs * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            if error_norm < 1.0:
                if error_norm == 0.0:
                    factor = _MAX_FACTOR
                else:
                    factor = min(_MAX_FACTOR, _SAFETY * error_norm**_ERROR_EXPONENT)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            if math.isfinite(error_norm):
                h_abs *= max(_MIN_FACTOR, _SAFETY * error_norm**_ERROR_EXPONENT)
            else:
                h_abs *= _MIN_FACTOR
            rejected = True
        t = t_new
        for i in range(n):
            y[i] = y_new[i]
            f[i] = K[N_STAGES, i]
        if t - t_bound >= 0.0:
            break
    carry[0] = h_abs  # the step size the controller proposes after the last accepted step
    return ADVANCE_OK
