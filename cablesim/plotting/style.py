"""Figure making shared by every figure set: the headless backend, sizes, colours per cable and
the :class:`NamedFigure` a figure builder returns.

Figures are built with :class:`matplotlib.figure.Figure` directly, never through ``pyplot``: no
global figure registry, so nothing leaks between logs and nothing needs closing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib

# headless: figures are written to files, a cable robot log may be plotted on a machine without a
# display (CI, a cluster node)
matplotlib.use("Agg")

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

__all__ = [
    "ANALYTIC_STYLE",
    "BOUND_STYLE",
    "COMMAND_STYLE",
    "DPI",
    "MAX_POINTS",
    "REFERENCE_STYLE",
    "NamedFigure",
    "cable_color",
    "decimate",
    "label_axes",
    "new_figure",
]

#: resolution of the written raster figures [dots per inch]
DPI = 120
#: width of a figure [in]; one column of subplots is this wide, more columns grow it
FIGURE_WIDTH = 8.0
#: height of one row of subplots [in]
ROW_HEIGHT = 2.6
#: a line carries at most this many points: denser logs are thinned (every k-th sample) so a
#: long run draws in a fraction of a second; 2e4 points are far more than a figure's pixels
MAX_POINTS = 20_000

#: the commanded reference (the papers draw it dashed)
REFERENCE_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.0}
#: the analytic plant of the same run, drawn over the simulated one
ANALYTIC_STYLE = {"linestyle": (0, (4, 3)), "linewidth": 1.3, "alpha": 0.9}
#: what the controller asked for, beside what the plant did
COMMAND_STYLE = {"linestyle": ":", "linewidth": 1.0}
#: tension and torque bounds
BOUND_STYLE = {"color": "tab:red", "linestyle": "-.", "linewidth": 1.0}

_CABLE_COLORS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:olive",
    "tab:cyan",
)


@dataclass
class NamedFigure:
    """A figure and the file stem it is written under (``<log stem>_<name>.<fmt>``)."""

    name: str
    figure: Figure


def new_figure(rows: int = 1, cols: int = 1, *, title: str, width: float | None = None) -> Figure:
    """An empty figure for a ``rows`` × ``cols`` grid, with the suptitle ``title``."""
    w = width if width is not None else FIGURE_WIDTH * (1.0 if cols == 1 else 0.65 * cols)
    fig = Figure(figsize=(w, ROW_HEIGHT * rows + 0.8), layout="constrained")
    fig.suptitle(title, fontsize=11)
    return fig


def cable_color(i: int) -> str:
    """Colour of cable i (0-based), the same in every figure."""
    return _CABLE_COLORS[i % len(_CABLE_COLORS)]


def decimate(n: int) -> slice:
    """Sample stride keeping at most :data:`MAX_POINTS` of n samples (first and every k-th)."""
    return slice(None, None, max(1, -(-n // MAX_POINTS)))


def label_axes(ax: Axes, xlabel: str, ylabel: str, *, title: str | None = None) -> None:
    """Axis labels (with units) and a legend when more than one artist is labelled."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title is not None:
        ax.set_title(title, fontsize=10)
    ax.grid(True, linewidth=0.4, alpha=0.5)
    _, labels = ax.get_legend_handles_labels()
    if len([label for label in labels if not label.startswith("_")]) > 1:
        ax.legend(fontsize=7, loc="best", ncol=2 if len(labels) > 4 else 1)


def plot_series(
    ax: Axes,
    t: np.ndarray,
    y: np.ndarray,
    *,
    labels: Sequence[str] | None = None,
    **style: object,
) -> None:
    """Plot the columns of ``y`` (shape (N,) or (N, k)) against ``t`` (shape (N,)), thinned."""
    s = decimate(len(t))
    y2 = y.reshape(len(y), -1)
    for j in range(y2.shape[1]):
        kwargs = dict(style)
        if labels is not None:
            kwargs["label"] = labels[j]
        ax.plot(t[s], y2[s, j], **kwargs)  # type: ignore[arg-type]
