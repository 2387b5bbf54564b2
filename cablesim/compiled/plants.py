"""Analytic plants whose integration runs in compiled code: the Python models of
:mod:`cablesim.analytic` with :meth:`~cablesim.analytic.base.AnalyticModel.advance` replaced by
the compiled DOP853 (:mod:`cablesim.compiled.plant_dop853`) on a derivative kernel. Same steps,
same tolerances, no MuJoCo; everything but ``advance`` (the state, the geometry) stays the
Python model's.

A plant with kernels declares them in :data:`PLANT_KINDS` (its model's class → a
:class:`PlantKernels`): the kind code, the advance and state kernels, the builder of their
parameters and the accessors of the input the model holds. :func:`compiled_plant` gives the
compiled twin of a plant (``None`` where its class declares no kernels), and the comparison in
the compiled loop (:mod:`cablesim.compiled.compare`) picks the kernels of the plant it is given
from the same table.

Adopting it for another analytic plant (``FooModel``):

1. a derivative kernel ``foo_derivative(t, y, u, params, dy)`` (numba, ``cache=True``;
   ``params`` a tuple of arrays and scalars, ``dy`` written in place) and a state kernel
   ``foo_state(params, y, u, t, st)`` that fills a :class:`~cablesim.compiled.buffers.KState`
   as ``FooModel.state()`` does, in a module of this package (so that the kernel cache's stamp
   covers it), with a function that builds ``params`` from a ``FooModel``;
2. one entry ``foo_derivative: <next code>`` in
   :data:`cablesim.compiled.plant_dop853.DERIVATIVE_KINDS`;
3. here: the advance kernel (``plant_dop853.advance`` itself, or a kernel that calls it with
   what the model's ``advance`` does around its integration: clipping the input,
   renormalising a quaternion), a twin ``CompiledFooModel(CompiledPlant, FooModel)``
   and a line in :data:`PLANT_KINDS` (with ``unsupported`` where only some models of the class
   have kernels).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, ClassVar, NamedTuple

import numpy as np
from numba import literally, njit, types
from numba.extending import overload

from cablesim.analytic.base import ATOL, RTOL
from cablesim.analytic.generic import GenericPlatformModel
from cablesim.analytic.khosravi2011 import KhosraviModel
from cablesim.analytic.kntu import KntuModel
from cablesim.analytic.trevisani2006 import TrevisaniModel
from cablesim.compiled.decentralized_pd import platform_geometry
from cablesim.compiled.plant_dop853 import ADVANCE_OK, DERIVATIVE_KINDS, advance, work_arrays
from cablesim.compiled.plant_generic import (
    generic_derivative,
    generic_plant_params,
    generic_state,
)
from cablesim.compiled.plant_khosravi import (
    khosravi_derivative,
    khosravi_plant_params,
    khosravi_state,
)
from cablesim.compiled.plant_kntu import kntu_derivative, kntu_plant_params
from cablesim.compiled.plant_trevisani import (
    trevisani_derivative,
    trevisani_plant_params,
    trevisani_saturate,
    trevisani_state,
)

__all__ = [
    "PLANT_KINDS",
    "CompiledGenericModel",
    "CompiledKhosraviModel",
    "CompiledKntuModel",
    "CompiledPlant",
    "CompiledTrevisaniModel",
    "PlantKernels",
    "advance_clipped_torques",
    "advance_unit_quaternion",
    "call_plant_advance",
    "call_plant_state",
    "compiled_plant",
    "kntu_state",
    "plant_kernel_params",
    "plant_kernels",
    "plant_unsupported",
]

_KNTU = DERIVATIVE_KINDS[kntu_derivative]
_KHOSRAVI = DERIVATIVE_KINDS[khosravi_derivative]
_TREVISANI = DERIVATIVE_KINDS[trevisani_derivative]
_GENERIC = DERIVATIVE_KINDS[generic_derivative]


class PlantKernels(NamedTuple):
    """What an analytic plant declares to run in compiled code."""

    code: int
    """the kind code of its kernels (a compile-time constant of the comparison's kernel)"""
    advance: Any
    """``advance(kind, params, y, u, t0, duration, rtol, atol, work) -> status``: the model's
    ``advance`` in place in ``y`` for the literal ``kind`` = :attr:`code` (``u`` may be
    rewritten: the input as the model holds it, e.g. clipped; ``work``: the integrator's
    :func:`~cablesim.compiled.plant_dop853.work_arrays`); :func:`~cablesim.compiled.
    plant_dop853.advance` itself where the model does nothing around the integration"""
    state: Any
    """``state(params, y, u, t, st)``: the model's ``state()`` into a kernel state"""
    params: Callable[[Any], tuple[Any, ...]]
    """the kernels' parameters of a model"""
    held_input: Callable[[Any], np.ndarray]
    """the input a model holds (what its reported state refers to), shape (m,)"""
    hold_input: Callable[[Any, np.ndarray], None]
    """give a model the input its kernels held last"""
    unsupported: Callable[[Any], str] = lambda model: ""
    """why a model of the class has no kernels after all (``""``: it has)"""


@njit(cache=True)
def advance_unit_quaternion(kind, params, y, u, t0, duration, rtol, atol, work):
    """The advance of a model whose state holds a quaternion at y[3:7] (:class:`KntuModel`,
    :class:`GenericPlatformModel`): DOP853 on the derivative kernel of ``kind`` over
    ``duration`` [s] with ``u`` held, then the quaternion renormalised (their ``post_step``).
    Returns the integrator's status (:data:`~cablesim.compiled.plant_dop853.ADVANCE_OK` on
    success)."""
    literally(kind)
    status = advance(kind, params, y, u, t0, duration, rtol, atol, work)
    n = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6])
    for i in range(3, 7):
        y[i] /= n
    return status


@njit(cache=True)
def advance_clipped_torques(kind, params, y, u, t0, duration, rtol, atol, work):
    """:meth:`TrevisaniModel.advance`: the pulley torques ``u`` [N·m] clipped to ±τ_max in
    place, then DOP853 on the derivative kernel of ``kind`` over ``duration`` [s] with them
    held. Returns the integrator's status."""
    literally(kind)
    trevisani_saturate(params, u)
    return advance(kind, params, y, u, t0, duration, rtol, atol, work)


class CompiledPlant:
    """Mixin of an analytic model's compiled twin: :meth:`advance` by the kernels of
    :attr:`kernels` (same steps, same tolerances); everything else is the Python model's."""

    kernels: ClassVar[PlantKernels]
    t: float
    y: np.ndarray

    @classmethod
    def of(cls, model: Any) -> Any:
        """A compiled twin of ``model``: its parameters, flags, time, state and held input."""
        twin = object.__new__(cls)
        twin.__dict__.update(model.__dict__)
        twin.y = np.array(model.y, dtype=float)
        cls.kernels.hold_input(twin, np.array(cls.kernels.held_input(model), dtype=float))
        return twin

    def _params(self) -> tuple[Any, ...]:
        if "_kernel_params" not in self.__dict__:
            self._kernel_params = self.kernels.params(self)
        return self._kernel_params

    def _entry(self, args: tuple[Any, ...]) -> Any:
        # the advance kernel's machine code for the literal kind code and these argument types,
        # looked up once: a call through numba's dispatcher would redo the literal dispatch
        if "_kernel_entry" not in self.__dict__:
            from numba import typeof

            from cablesim.compiled._cache import entry_point

            signature = (types.literal(args[0]), *(typeof(a) for a in args[1:]))
            self._kernel_entry, _ = entry_point(self.kernels.advance, signature, False)
        return self._kernel_entry

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] with the input ``u`` held (zero-order hold)."""
        kernels = self.kernels
        held = np.array(u, dtype=float)
        y = np.array(self.y, dtype=float)
        t0, span, rtol, atol = float(self.t), float(duration), float(rtol), float(atol)
        if "_kernel_work" not in self.__dict__:
            self._kernel_work = work_arrays(y.shape[0])
        args = (kernels.code, self._params(), y, held, t0, span, rtol, atol, self._kernel_work)
        status = self._entry(args)(*args)
        kernels.hold_input(self, held)
        if status != ADVANCE_OK:
            from cablesim.exceptions import SimulationDiverged

            raise SimulationDiverged(
                f"analytic model integration failed at t={self.t}: the step size fell below "
                "the spacing of floating-point numbers"
            )
        self.y = y
        self.t = self.t + float(duration)


def _input_u(model: Any) -> np.ndarray:
    return np.asarray(model.u, dtype=float)


def _hold_u(model: Any, u: np.ndarray) -> None:
    model.u = u


def _trevisani_input(model: Any) -> np.ndarray:
    return np.asarray(model.held_torque, dtype=float)


def _hold_trevisani_input(model: Any, u: np.ndarray) -> None:
    model.held_torque = u


def _no_input(model: Any) -> np.ndarray:
    # the elastic cables' tensions follow from the state: the model keeps no input
    return np.zeros(model.n_cables)


def _hold_nothing(model: Any, u: np.ndarray) -> None:
    return None


@njit(cache=True)
def kntu_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the KNTU
    state ``y`` (13,) and the last tensions ``u`` [N], as :meth:`KntuModel.state` does."""
    anchors, attachments, work = params[4], params[5], params[8]
    R, geometry = work[0], work[1]  # (the derivative's R: free between derivatives)
    arm, attach, unit = geometry[0], geometry[1], geometry[2]
    m = anchors.shape[0]
    platform_geometry(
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


#: analytic model class → its kernels
PLANT_KINDS: dict[type, PlantKernels] = {
    KntuModel: PlantKernels(
        _KNTU, advance_unit_quaternion, kntu_state, kntu_plant_params, _input_u, _hold_u
    ),
    KhosraviModel: PlantKernels(
        _KHOSRAVI, advance, khosravi_state, khosravi_plant_params, _no_input, _hold_nothing
    ),
    TrevisaniModel: PlantKernels(
        _TREVISANI,
        advance_clipped_torques,
        trevisani_state,
        trevisani_plant_params,
        _trevisani_input,
        _hold_trevisani_input,
    ),
    GenericPlatformModel: PlantKernels(
        _GENERIC,
        advance_unit_quaternion,
        generic_state,
        generic_plant_params,
        _input_u,
        _hold_u,
    ),
}
_ADVANCE = {k.code: k.advance for k in PLANT_KINDS.values()}
_STATE = {k.code: k.state for k in PLANT_KINDS.values()}


class CompiledKntuModel(CompiledPlant, KntuModel):
    """:class:`~cablesim.analytic.kntu.KntuModel` with :meth:`advance` in compiled code."""

    kernels = PLANT_KINDS[KntuModel]


class CompiledKhosraviModel(CompiledPlant, KhosraviModel):
    """:class:`~cablesim.analytic.khosravi2011.KhosraviModel` with :meth:`advance` in compiled
    code."""

    kernels = PLANT_KINDS[KhosraviModel]


class CompiledTrevisaniModel(CompiledPlant, TrevisaniModel):
    """:class:`~cablesim.analytic.trevisani2006.TrevisaniModel` with :meth:`advance` in compiled
    code (the torques clipped as the Python model clips them)."""

    kernels = PLANT_KINDS[TrevisaniModel]


class CompiledGenericModel(CompiledPlant, GenericPlatformModel):
    """:class:`~cablesim.analytic.generic.GenericPlatformModel` with :meth:`advance` in compiled
    code (every drive family, straight cables and swivels)."""

    kernels = PLANT_KINDS[GenericPlatformModel]


# Python plant class → its compiled twin's class
_TWINS: dict[type, Any] = {
    KntuModel: CompiledKntuModel,
    KhosraviModel: CompiledKhosraviModel,
    TrevisaniModel: CompiledTrevisaniModel,
    GenericPlatformModel: CompiledGenericModel,
}


def plant_unsupported(plant: Any) -> str:
    """Why the analytic plant ``plant`` has no compiled kernels (``""``: it has)."""
    entry = PLANT_KINDS.get(type(plant))
    if entry is None:
        return f"no compiled kernel for the analytic plant {type(plant).__name__}"
    return entry.unsupported(plant)


def plant_kernels(plant: Any) -> PlantKernels | None:
    """The kernels the analytic plant ``plant``'s class declares (``None``: none, or none for
    this plant, :func:`plant_unsupported` says why)."""
    return None if plant_unsupported(plant) else PLANT_KINDS[type(plant)]


def compiled_plant(plant: Any) -> Any:
    """The compiled twin of the analytic plant ``plant`` (its parameters and current state), or
    ``None`` where it has no kernels."""
    twin = _TWINS.get(type(plant))
    return twin.of(plant) if twin is not None and not plant_unsupported(plant) else None


def plant_kernel_params(plant: Any) -> tuple[int, tuple[Any, ...]] | None:
    """(kind code, kernel parameters) of the analytic plant ``plant``, or ``None`` where its
    class has no kernels."""
    entry = plant_kernels(plant)
    if entry is None:
        return None
    return entry.code, entry.params(plant)


def call_plant_advance(
    kind: int,
    params: Any,
    y: Any,
    u: Any,
    t0: float,
    duration: float,
    rtol: float,
    atol: float,
    work: Any,
) -> int:
    """The advance kernel of plant ``kind`` (compiled code only)."""
    raise NotImplementedError("call_plant_advance runs in compiled code only")


def call_plant_state(kind: int, params: Any, y: Any, u: Any, t: float, st: Any) -> None:
    """The state kernel of plant ``kind`` (compiled code only)."""
    raise NotImplementedError("call_plant_state runs in compiled code only")


@overload(call_plant_advance, prefer_literal=True)
def _call_plant_advance(kind, params, y, u, t0, duration, rtol, atol, work):
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _ADVANCE[kind.literal_value]

    code = kind.literal_value

    def call(kind, params, y, u, t0, duration, rtol, atol, work):
        return kernel(code, params, y, u, t0, duration, rtol, atol, work)

    return call


@overload(call_plant_state, prefer_literal=True)
def _call_plant_state(kind: Any, params: Any, y: Any, u: Any, t: Any, st: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _STATE[kind.literal_value]

    def call(kind: Any, params: Any, y: Any, u: Any, t: Any, st: Any) -> None:
        kernel(params, y, u, t, st)

    return call
