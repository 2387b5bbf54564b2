"""Analytic plants whose integration runs in compiled code: the Python models of
:mod:`cablesim.analytic` with :meth:`~cablesim.analytic.base.AnalyticModel.advance` replaced by
the compiled DOP853 (:mod:`cablesim.compiled.plant_dop853`) on a derivative kernel. Same steps,
same tolerances, no MuJoCo; everything but ``advance`` (the state, the geometry) stays the
Python model's.

:func:`compiled_plant` gives the compiled twin of a plant, or ``None`` where there is none.

Adopting it for another analytic plant (``FooModel``):

1. a derivative kernel ``foo_derivative(t, y, u, params, dy)`` (numba, ``cache=True``;
   ``params`` a tuple of arrays and scalars, ``dy`` written in place), in a module of this
   package (so that the kernel cache's stamp covers it), with a function that builds ``params``
   from a ``FooModel``;
2. one entry ``foo_derivative: <next code>`` in
   :data:`cablesim.compiled.plant_dop853.DERIVATIVE_KINDS`;
3. here: an ``advance`` kernel calling ``plant_dop853.advance(<code>, params, y, u, t0, T,
   rtol, atol)`` and then doing the model's ``post_step``, a ``CompiledFooModel(FooModel)``
   overriding ``advance`` as :class:`CompiledKntuModel` does, and a line in :data:`_TWINS`;
4. for the comparison in the compiled loop (:mod:`cablesim.compiled.compare`): a state kernel
   ``foo_state(params, y, u, t, st)`` that fills a :class:`~cablesim.compiled.buffers.KState`
   as ``FooModel.state()`` does, and a line in :data:`PLANT_KINDS` (the model's class → (code,
   advance kernel, state kernel, params builder)).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit, types
from numba.extending import overload

from cablesim.analytic.base import ATOL, RTOL
from cablesim.analytic.kntu import KntuModel
from cablesim.compiled.decentralized_pd import kntu_geometry
from cablesim.compiled.plant_dop853 import ADVANCE_OK, DERIVATIVE_KINDS, advance
from cablesim.compiled.plant_kntu import kntu_derivative, kntu_plant_params

__all__ = [
    "PLANT_KINDS",
    "CompiledKntuModel",
    "call_plant_advance",
    "call_plant_state",
    "compiled_plant",
    "kntu_advance",
    "kntu_state",
    "plant_kernel_params",
]

_KNTU = DERIVATIVE_KINDS[kntu_derivative]


@njit(cache=True)
def kntu_advance(
    params: Any, y: np.ndarray, u: np.ndarray, t0: float, duration: float, rtol: float, atol: float
) -> int:
    """:meth:`KntuModel.advance` in place in ``y`` (13,): DOP853 over ``duration`` [s] with the
    tensions ``u`` [N] held, then the quaternion renormalised. Returns the integrator's status
    (:data:`cablesim.compiled.plant_dop853.ADVANCE_OK` on success)."""
    status = advance(_KNTU, params, y, u, t0, duration, rtol, atol)
    n = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6])
    for i in range(3, 7):
        y[i] /= n
    return status


class CompiledKntuModel(KntuModel):
    """:class:`~cablesim.analytic.kntu.KntuModel` with :meth:`advance` in compiled code (same
    steps, same tolerances); everything else is the Python model's."""

    @classmethod
    def of(cls, model: KntuModel) -> CompiledKntuModel:
        """A compiled twin of ``model``: its parameters, cable flags, time, state and input."""
        twin = cls(model.params, cable_inertia=model.cable_inertia, cable_weight=model.cable_weight)
        twin.t = model.t
        twin.y = np.array(model.y, dtype=float)
        twin.u = np.array(model.u, dtype=float)
        return twin

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] with the tensions ``u`` [N] held (zero-order hold)."""
        self.u = np.array(u, dtype=float)
        if not hasattr(self, "_kernel_params"):
            self._kernel_params = kntu_plant_params(self)
        y = np.ascontiguousarray(self.y, dtype=float)
        status = kntu_advance(self._kernel_params, y, self.u, self.t, float(duration), rtol, atol)
        if status != ADVANCE_OK:
            from cablesim.exceptions import SimulationDiverged

            raise SimulationDiverged(
                f"analytic model integration failed at t={self.t}: the step size fell below "
                "the spacing of floating-point numbers"
            )
        self.y = y
        self.t = self.t + float(duration)


# Python plant class → its compiled twin's class
_TWINS: dict[type, Any] = {KntuModel: CompiledKntuModel}


def compiled_plant(plant: Any) -> Any:
    """The compiled twin of the analytic plant ``plant`` (its parameters and current state), or
    ``None`` where its class has none."""
    twin = _TWINS.get(type(plant))
    return twin.of(plant) if twin is not None else None


@njit(cache=True)
def kntu_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the KNTU
    state ``y`` (13,) and the last tensions ``u`` [N], as :meth:`KntuModel.state` does."""
    anchors, attachments = params[4], params[5]
    m = anchors.shape[0]
    R = np.empty((3, 3))
    arm = np.empty((m, 3))
    attach = np.empty((m, 3))
    unit = np.empty((m, 3))
    kntu_geometry(
        anchors, attachments, y[0:3], y[3:7], R, arm, attach, st.cable_length, unit, st.jacobian
    )
    st.t[0] = t
    for j in range(3):
        st.task_position[j] = y[j]
        st.position[j] = y[j]
        st.linear_velocity[j] = y[7 + j]
        st.angular_velocity[j] = y[10 + j]
    for j in range(4):
        st.orientation[j] = y[3 + j]
    for j in range(6):
        st.task_velocity[j] = y[7 + j]
    for c in range(m):
        s = 0.0
        for j in range(6):
            s += st.jacobian[c, j] * y[7 + j]
        st.cable_velocity[c] = s
        st.cable_rest_length[c] = st.cable_length[c]
        st.tension[c] = u[c]


#: analytic model class → (kind code, advance kernel, state kernel, params builder)
PLANT_KINDS: dict[type, tuple[int, Any, Any, Any]] = {
    KntuModel: (0, kntu_advance, kntu_state, kntu_plant_params),
}
_ADVANCE = {code: adv for code, adv, _, _ in PLANT_KINDS.values()}
_STATE = {code: st for code, _, st, _ in PLANT_KINDS.values()}


def plant_kernel_params(plant: Any) -> tuple[int, tuple[Any, ...]] | None:
    """(kind code, kernel parameters) of the analytic plant ``plant``, or ``None`` where its
    class has no kernels."""
    entry = PLANT_KINDS.get(type(plant))
    if entry is None:
        return None
    return entry[0], entry[3](plant)


def call_plant_advance(
    kind: int, params: Any, y: Any, u: Any, t0: float, duration: float, rtol: float, atol: float
) -> int:
    """The advance kernel of plant ``kind`` (compiled code only)."""
    raise NotImplementedError("call_plant_advance runs in compiled code only")


def call_plant_state(kind: int, params: Any, y: Any, u: Any, t: float, st: Any) -> None:
    """The state kernel of plant ``kind`` (compiled code only)."""
    raise NotImplementedError("call_plant_state runs in compiled code only")


@overload(call_plant_advance, prefer_literal=True)
def _call_plant_advance(
    kind: Any, params: Any, y: Any, u: Any, t0: Any, duration: Any, rtol: Any, atol: Any
) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _ADVANCE[kind.literal_value]

    def call(
        kind: Any, params: Any, y: Any, u: Any, t0: Any, duration: Any, rtol: Any, atol: Any
    ) -> int:
        return kernel(params, y, u, t0, duration, rtol, atol)

    return call


@overload(call_plant_state, prefer_literal=True)
def _call_plant_state(kind: Any, params: Any, y: Any, u: Any, t: Any, st: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _STATE[kind.literal_value]

    def call(kind: Any, params: Any, y: Any, u: Any, t: Any, st: Any) -> None:
        kernel(params, y, u, t, st)

    return call
