"""Borrowed arrays: the compiled loop's parameter tuples without reference counting.

Every numpy array a numba kernel holds carries a pointer to its owner's reference count, and
numba counts each use: unpacking a tuple, reading a named-tuple field, passing an array to a
kernel that is not inlined. A control period of the compiled loop reads a few hundred arrays
out of its parameter tuples (the robot's ~60, the controller's, the state's); as atomic adds on
the shared counters those counts were 40–50 % of a controller kernel's time on this machine,
and even on a null owner each is a call of numba's ``NRT_incref``/``NRT_decref`` (a few hundred
a period), which also keeps the optimiser from holding the arrays' fields in registers across
it.

:func:`borrowed` gives the same values with each array of type :class:`BorrowedArray`: numba's
array (same data model, data, shapes and strides, every array operation), with a null owner and
a data model that holds no reference count, so numba emits no counting code for it at all. That
is safe exactly where the arrays' owners outlive every use, as the arguments of one call of a
block kernel do: the caller (Python) holds them for the call. A borrowed array must not be
stored anywhere that outlives the call, nor returned to Python. A view of a borrowed array
(``a[i]``, ``a.T``) is numba's own array type again, with the null owner (counted as a no-op).
The kernels a borrowed tuple is passed to are compiled once more for the borrowed types.
"""

from __future__ import annotations

from typing import Any

from numba import types
from numba.core import cgutils
from numba.core.datamodel import models
from numba.core.imputils import lower_cast
from numba.extending import intrinsic, overload, register_model

__all__ = ["BorrowedArray", "borrowed"]


class BorrowedArray(types.Array):
    """numba's array type for an array whose owner outlives the kernel: no reference counting
    (its data model holds no meminfo numba would count). Views of it are plain arrays."""

    def __init__(
        self, dtype: Any, ndim: int, layout: Any, readonly: bool = False, aligned: bool = True
    ) -> None:
        plain = types.Array(dtype, ndim, layout, readonly=readonly, aligned=aligned)
        super().__init__(
            dtype, ndim, layout, readonly=readonly, name=f"borrowed {plain.name}", aligned=aligned
        )

    def unify(self, typingctx: Any, other: Any) -> Any:
        unified = super().unify(typingctx, other)
        if isinstance(other, BorrowedArray) and isinstance(unified, types.Array):
            return BorrowedArray(
                unified.dtype, unified.ndim, unified.layout, not unified.mutable, unified.aligned
            )
        return unified


@register_model(BorrowedArray)
class _BorrowedArrayModel(models.ArrayModel):
    # numba's array struct with the meminfo field left out of the counting: numba increfs and
    # decrefs what ``traverse`` yields and what ``has_nrt_meminfo`` says is counted
    def traverse(self, builder: Any) -> list[Any]:
        return []

    def inner_models(self) -> list[Any]:
        return []

    def has_nrt_meminfo(self) -> bool:
        return False


def borrowed(value: Any) -> Any:
    """``value`` with every array in it (in tuples and named tuples, nested) not reference
    counted; other values unchanged. Compiled code only (in Python it returns ``value``)."""
    return value


@lower_cast(BorrowedArray, types.Array)
def _to_array(context: Any, builder: Any, fromty: Any, toty: Any, value: Any) -> Any:
    # where a borrowed array and an owned one meet (a variable given either), numba's array:
    # the same struct, with the null owner counted as a no-op
    return value


@intrinsic
def _unowned(typingctx: Any, array: Any) -> Any:
    """The array ``array`` as a :class:`BorrowedArray` with a null owner (meminfo): same
    data, shape and strides."""
    if not isinstance(array, types.Array):
        return None
    borrowed_type = BorrowedArray(
        array.dtype, array.ndim, array.layout, not array.mutable, array.aligned
    )

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        # numba's array value is a struct (meminfo, parent, nitems, itemsize, data, shape,
        # strides): the same value with a null meminfo field
        (value,) = args
        field = context.data_model_manager[signature.args[0]].get_field_position("meminfo")
        null = cgutils.get_null_value(value.type.elements[field])
        return builder.insert_value(value, null, field)

    return borrowed_type(array), codegen


def _rebuild(count: int, constructor: Any) -> Any:
    """A function of a tuple of ``count`` items that builds them, each :func:`borrowed`, with
    ``constructor`` (a named tuple's class, or ``None`` for a plain tuple)."""
    items = ", ".join(f"borrowed(value[{i}])" for i in range(count))
    if constructor is None:
        body = f"({items},)" if count else "value"
    else:
        body = f"constructor({items})"
    namespace: dict[str, Any] = {"borrowed": borrowed, "constructor": constructor}
    exec(f"def rebuilt(value):\n    return {body}\n", namespace)
    return namespace["rebuilt"]


@overload(borrowed)
def _borrowed(value):  # (unannotated: numba matches it to the implementations' parameters)
    if isinstance(value, types.Array):
        return lambda value: _unowned(value)  # type: ignore[call-arg]
    if isinstance(value, types.BaseNamedTuple):
        return _rebuild(len(value), value.instance_class)  # type: ignore[attr-defined]
    if isinstance(value, types.BaseTuple):
        return _rebuild(len(value), None)
    return lambda value: value
