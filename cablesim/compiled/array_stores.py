"""numba's dead-code elimination kept from dropping stores into arrays that outlive the kernel.

numba removes an array store ``a[i] = v`` (and an in-place ``a += v``) where ``a`` is dead
afterwards and its alias analysis (``numba.core.ir_utils.find_potential_aliases``) does not tie
``a`` to an argument or to a live variable. That analysis follows views (``b = a[0]``, ``a.T``)
and the attributes of arguments, but not tuple unpacking (``rp, st = args``), calls that return
what they are given (:func:`cablesim.compiled.borrow.borrowed`), tuples built in the function or
iteration. So ``st.position[a] = x`` in a loop, into a field of a named tuple unpacked from an
argument, is dropped whenever numba runs that elimination on the function: after it inlines an
``inline="always"`` overload (:func:`cablesim.compiled.dispatch.call_drive_state` is one) or a
closure. numba 0.68 does this (its issue 10041 is the same bug for an attribute of a local
object); the compiled loop lost every state field but a few this way when the state reading was
inlined into it.

:func:`keep_array_stores` registers, for numba's ``remove_dead`` pass, that every such store is
live: a store into a truly local array that nothing reads is left to LLVM, which removes it.
"""

from __future__ import annotations

from typing import Any

from numba.core import ir, ir_utils

__all__ = ["keep_array_stores"]


def _keep_store(stmt: Any, lives: set[str], lives_n_aliases: set[str], *rest: Any) -> Any:
    # ``lives_n_aliases`` is the set numba tests the store's target (or an in-place operand)
    # against right after this call; naming it there keeps the statement
    if isinstance(stmt, ir.SetItem):
        lives_n_aliases.add(stmt.target.name)
    elif (
        isinstance(stmt, ir.Assign)
        and isinstance(stmt.value, ir.Expr)
        and stmt.value.op == "inplace_binop"
    ):
        lives_n_aliases.add(stmt.value.lhs.name)
    return stmt


def _chained(previous: Any) -> Any:
    def handler(stmt: Any, *args: Any) -> Any:
        stmt = _keep_store(stmt, *args)
        return previous(stmt, *args) if previous is not None else stmt

    handler.keeps_array_stores = True  # type: ignore[attr-defined]
    return handler


def keep_array_stores() -> None:
    """Register the rule with numba (once per process; before the kernels compile)."""
    for node in (ir.SetItem, ir.Assign):
        previous = ir_utils.remove_dead_extensions.get(node)
        if getattr(previous, "keeps_array_stores", False):
            continue
        ir_utils.remove_dead_extensions[node] = _chained(previous)
