"""Which figures a log gets, chosen by the robot named in its metadata, and writing them.

=====================  ==========================================================================
robot                  figures
=====================  ==========================================================================
``cddr_scara*``        Trevisani et al. 2006 figs. 6–13: X/Y responses and errors, torques and
                       tensions, the motion to scale with the SCARA links
``planar_elastic*``    Khosravi & Taghirad 2011 figs. 2–4: L2 desired/actual, x, y, φ, phase
                       portrait of (ẋ, ẏ, φ̇)
``kntu_cdrpm*``        paper 002 fig. 6 (open loop) or figs. 8, 9 (closed loop)
any other              generic: position, tracking error, motor torques (winch robots)
=====================  ==========================================================================

Every log also gets the cable tensions with their bounds and the tension solver's status.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

from cablesim.plotting.common import generic_figures, solver_status_figure, tension_figure
from cablesim.plotting.khosravi2011 import khosravi_figures
from cablesim.plotting.kntu import kntu_figures
from cablesim.plotting.source import PlotSource, load_source
from cablesim.plotting.style import DPI, NamedFigure
from cablesim.plotting.trevisani2006 import trevisani_figures

__all__ = ["FIGURE_SETS", "FORMATS", "build_figures", "figure_set", "plot_log"]

FigureSet = Callable[[PlotSource], list[NamedFigure]]

#: robot name prefix → the paper's figure set (first match wins)
FIGURE_SETS: dict[str, tuple[str, FigureSet]] = {
    "cddr_scara": ("trevisani2006", trevisani_figures),
    "planar_elastic": ("khosravi2011", khosravi_figures),
    "kntu_cdrpm": ("kntu", kntu_figures),
}
#: file formats matplotlib writes without extra dependencies
FORMATS = ("png", "pdf", "svg")


def figure_set(robot: str) -> tuple[str, FigureSet]:
    """(name, builder) of the figure set for ``robot``: a paper's, else ``("generic", ...)``."""
    for prefix, entry in FIGURE_SETS.items():
        if robot.startswith(prefix):
            return entry
    return ("generic", generic_figures)


def build_figures(source: PlotSource) -> list[NamedFigure]:
    """Every figure for one log: the robot's set, then tensions and solver status."""
    _, builder = figure_set(source.robot)
    return [*builder(source), tension_figure(source), solver_status_figure(source)]


def plot_log(
    mcap_path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    fmt: str = "png",
    dpi: int = DPI,
) -> list[Path]:
    """Write the figures of an MCAP log to ``out_dir/<log stem>_<figure>.<fmt>``.

    Args:
        mcap_path: a log written by ``cablesim run`` (or :class:`cablesim.recording.Recorder`).
        out_dir: output folder, created if missing.
        fmt: ``"png"``, ``"pdf"`` or ``"svg"``.
        dpi: resolution of raster output [dots per inch].

    Returns:
        the files written, in figure order.

    Raises:
        ValueError: unknown ``fmt``.
        RecordingError: the log cannot be read or has no ``/cablesim/state`` topic.
        OSError: ``out_dir`` cannot be written.
    """
    if fmt not in FORMATS:
        raise ValueError(f"unknown figure format {fmt!r} (choose from {', '.join(FORMATS)})")
    source = load_source(mcap_path)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = Path(mcap_path).stem
    written = []
    for named in build_figures(source):
        path = out / f"{stem}_{named.name}.{fmt}"
        named.figure.savefig(path, format=fmt, dpi=dpi)
        written.append(path)
    return written
