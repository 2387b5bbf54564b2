"""Analytic reference models of the seed papers, independent of MuJoCo (numpy/scipy only).

- :mod:`cablesim.analytic.khosravi2011` — planar robot with elastic cables and winches (paper 000).
- :mod:`cablesim.analytic.trevisani2006` — planar CDDR with a passive SCARA (paper 001).
- :mod:`cablesim.analytic.kntu` — spatial 8-cable robot, rod model of cable inertia (paper 002).
"""

from cablesim.analytic.base import ATOL, RTOL, AnalyticModel
from cablesim.analytic.khosravi2011 import KhosraviModel, KhosraviParams
from cablesim.analytic.kntu import KntuModel, KntuParams
from cablesim.analytic.trevisani2006 import TrevisaniModel, TrevisaniParams

__all__ = [
    "ATOL",
    "RTOL",
    "AnalyticModel",
    "KhosraviModel",
    "KhosraviParams",
    "KntuModel",
    "KntuParams",
    "TrevisaniModel",
    "TrevisaniParams",
]
