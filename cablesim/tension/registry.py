"""Tension-distribution methods by name, as ``[controller.tension] method`` names them.

The built-in methods' entries are here, one :func:`~cablesim.plugins.register_tension_method`
call each, with ``"module:attribute"`` references (a method's module is imported when a
controller asks for it); plug-ins add theirs the same way (:mod:`cablesim.plugins`).
"""

from __future__ import annotations

from typing import Any

from cablesim.plugins import (
    TensionMethodEntry,
    TensionMethodUnavailable,
    register_tension_method,
    tension_methods,
)

__all__ = [
    "TensionMethodUnavailable",
    "kernel_method_code",
    "make_distribution",
    "method_entry",
    "method_kernel",
]

# in the order of the names, as the registry lists them
register_tension_method(
    "lp",
    factory="cablesim.tension.lp:LPTensions",
    family="lp",
    kernel="cablesim.tension.lp:lp_kernel_code",
    summary="least costly tensions within the bounds (paper 001's min Σ τ)",
)
register_tension_method(
    "pinv",
    factory="cablesim.tension.pinv:PseudoInverseTensions",
    family="pinv",
    kernel="cablesim.tension.pinv:pinv_kernel_code",
    summary="minimum-norm tensions W⁺ w without bounds (paper 002)",
)
register_tension_method(
    "qp",
    factory="cablesim.tension.qp:QPTensions",
    family="qp",
    kernel="cablesim.tension.qp:qp_kernel_code",
    summary="tensions closest to the reference within the bounds (DAQP)",
)


def method_entry(name: str) -> TensionMethodEntry:
    """The registered method ``name``.

    Raises:
        TensionMethodUnavailable: unknown name (the message lists the registered ones).
    """
    return tension_methods.get(name)


def make_distribution(options: Any, n_cables: int, n_dof: int, **targets: Any) -> Any:
    """The tension method ``options.method`` (a :class:`TensionMethod`-like solver) for
    ``n_cables`` cables and ``n_dof`` task DOF; ``targets`` are ``t_min``, ``t_max``, ``t_ref``
    [N] and ``cost`` (see :class:`~cablesim.tension.method.TensionMethod`)."""
    return method_entry(options.method).make(options, n_cables, n_dof, **targets)


def kernel_method_code(options: Any) -> int | None:
    """The compiled distribution's code for ``options`` (its method and backend), or ``None``
    where the compiled loop has no kernel for them."""
    return method_entry(options.method).kernel_code(options)


def method_kernel(options: Any) -> Any:
    """The own ``@numba.njit`` kernel of the method ``options.method`` names (a plug-in's,
    :meth:`~cablesim.plugins.TensionMethodEntry.own_kernel`), or ``None``."""
    return method_entry(options.method).own_kernel()
