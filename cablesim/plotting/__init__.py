"""Paper-style figures of a cable robot log: ``cablesim plot FILE.mcap -o DIR``.

:func:`plot_log` reads an MCAP log, picks the figure set of the robot named in its metadata
(:mod:`cablesim.plotting.figure_sets`) and writes one file per figure. Where the log also holds
the analytic plant (``/cablesim/analytic/state``), it is drawn dashed over the simulated run.
"""

from cablesim.plotting.figure_sets import FIGURE_SETS, FORMATS, build_figures, figure_set, plot_log
from cablesim.plotting.source import PlotSource, is_flagged, load_source
from cablesim.plotting.style import NamedFigure

__all__ = [
    "FIGURE_SETS",
    "FORMATS",
    "NamedFigure",
    "PlotSource",
    "build_figures",
    "figure_set",
    "is_flagged",
    "load_source",
    "plot_log",
]
