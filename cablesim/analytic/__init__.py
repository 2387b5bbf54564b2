"""Analytic reference models of the seed papers, independent of MuJoCo (numpy/scipy only)."""

from cablesim.analytic.base import ATOL, RTOL, AnalyticModel

__all__ = ["ATOL", "RTOL", "AnalyticModel"]
