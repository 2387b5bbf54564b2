"""Tension-distribution methods: the ways a controller turns a wrench into cable tensions.

Each method is a plug-in registered by name (``[controller.tension] method``): the built-ins
``qp`` (:mod:`cablesim.tension.qp`), ``lp`` (:mod:`cablesim.tension.lp`) and ``pinv``
(:mod:`cablesim.tension.pinv`), and any registered with
:func:`cablesim.register_tension_method` (``docs/extending.md``, "Add a tension method"). What a
method is, and the base classes to write one: :mod:`cablesim.tension.method`.

This package's own import is light (no numpy or solver), so checking a method's name is too.
"""

from cablesim.tension.registry import (
    TensionMethodUnavailable,
    kernel_method_code,
    make_distribution,
    method_entry,
)

__all__ = [
    "TensionMethodUnavailable",
    "kernel_method_code",
    "make_distribution",
    "method_entry",
]
