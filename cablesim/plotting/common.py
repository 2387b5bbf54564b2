"""Figures every log gets (cable tensions with their bounds, the tension solver's status) and the
generic set for robots without a paper of their own (platform position, tracking error, motor
torques)."""

from __future__ import annotations

import numpy as np
from matplotlib.axes import Axes

from cablesim.plotting.source import PlotSource, is_flagged
from cablesim.plotting.style import (
    ANALYTIC_STYLE,
    BOUND_STYLE,
    COMMAND_STYLE,
    REFERENCE_STYLE,
    NamedFigure,
    cable_color,
    decimate,
    label_axes,
    new_figure,
    plot_series,
)

__all__ = [
    "draw_bounds",
    "draw_per_cable",
    "generic_figures",
    "position_figure",
    "solver_status_figure",
    "tension_figure",
    "torque_figure",
]

TIME_LABEL = "time [s]"


def draw_bounds(ax: Axes, bounds: tuple[float | None, float | None], unit: str) -> None:
    """Horizontal lines at the known bounds, labelled with their values."""
    for value, which in zip(bounds, ("min", "max"), strict=True):
        if value is not None:
            ax.axhline(value, label=f"{which} {value:g} {unit}", **BOUND_STYLE)  # type: ignore[arg-type]


def draw_per_cable(
    ax: Axes,
    t: np.ndarray,
    values: np.ndarray,
    *,
    symbol: str,
    analytic: tuple[np.ndarray, np.ndarray] | None = None,
    command: np.ndarray | None = None,
) -> None:
    """One line per cable (colour per cable); the analytic plant dashed, the command dotted."""
    s = decimate(len(t))
    for i in range(values.shape[1]):
        ax.plot(t[s], values[s, i], color=cable_color(i), linewidth=1.2, label=f"{symbol}{i + 1}")
        if command is not None:
            ax.plot(t[s], command[s, i], color=cable_color(i), **COMMAND_STYLE)  # type: ignore[arg-type]
        if analytic is not None:
            ta, va = analytic
            sa = decimate(len(ta))
            ax.plot(ta[sa], va[sa, i], color=cable_color(i), **ANALYTIC_STYLE)  # type: ignore[arg-type]


def _legend_note(src: PlotSource, command: bool) -> str:
    parts = []
    if command:
        parts.append("dotted: commanded")
    if src.analytic is not None:
        parts.append("dashed: analytic model")
    return f" ({', '.join(parts)})" if parts else ""


def tension_figure(src: PlotSource, title: str | None = None) -> NamedFigure:
    """Cable tensions [N] against time with the distribution's commands and the bounds."""
    t = src.t
    tension = src.log["tension"]
    command = src.log["tension_command"] if src.has("tension_command") else None
    analytic = (src.analytic.t, src.analytic["tension"]) if src.analytic is not None else None
    fig = new_figure(title=title or f"{src.robot or 'robot'}: cable tensions")
    ax = fig.add_subplot()
    draw_per_cable(ax, t, tension, symbol="t", analytic=analytic, command=command)
    draw_bounds(ax, src.tension_bounds(), "N")
    flags = src.solver_flags()
    if flags.any():
        ax.plot(
            t[flags],
            np.nanmax(tension[flags], axis=1),
            "x",
            color="red",
            markersize=4,
            label=f"flagged by the solver ({int(flags.sum())})",
        )
    label_axes(
        ax, TIME_LABEL, "tension [N]", title="tensions" + _legend_note(src, command is not None)
    )
    return NamedFigure("tensions", fig)


def torque_figure(src: PlotSource, title: str | None = None) -> NamedFigure | None:
    """Motor torques [N·m] with the torque limit; ``None`` for force-controlled cables."""
    if not src.has("motor_torque"):
        return None
    analytic = None
    if src.analytic is not None and src.analytic.fields.get("motor_torque") is not None:
        analytic = (src.analytic.t, src.analytic["motor_torque"])
    fig = new_figure(title=title or f"{src.robot or 'robot'}: motor torques")
    ax = fig.add_subplot()
    draw_per_cable(ax, src.t, src.log["motor_torque"], symbol="τ", analytic=analytic)
    draw_bounds(ax, src.torque_limit(), "N·m")
    label_axes(ax, TIME_LABEL, "motor torque [N·m]", title="torques" + _legend_note(src, False))
    return NamedFigure("torques", fig)


def solver_status_figure(src: PlotSource) -> NamedFigure:
    """The tension solver's status at every record; flagged (infeasible, fallback, clamped)
    records in red, with a count per status."""
    t = src.t
    status = (
        src.log["solver_status"].astype(str)
        if "solver_status" in src.log.fields
        else np.full(len(t), "")
    )
    names = list(dict.fromkeys(status.tolist()))
    index = {name: k for k, name in enumerate(names)}
    y = np.array([index[s] for s in status], dtype=float)
    flags = np.array([is_flagged(s) for s in status], dtype=bool)
    n_flag = int(flags.sum())
    fig = new_figure(
        title=f"{src.robot or 'robot'}: tension solver status "
        f"({n_flag} of {len(t)} records flagged)"
    )
    ax = fig.add_subplot()
    ok = ~flags
    ax.plot(t[ok], y[ok], "|", color="tab:green", markersize=10, label="met the wrench")
    if n_flag:
        ax.plot(t[flags], y[flags], "|", color="red", markersize=14, label="flagged")
        for t_flag in t[flags][:: max(1, n_flag // 200)]:
            ax.axvline(t_flag, color="red", alpha=0.15, linewidth=0.8)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(
        [f"{name or '(none)'}: {int(np.sum(status == name))}" for name in names], fontsize=8
    )
    ax.set_ylim(-0.6, len(names) - 0.4)
    if len(t):
        ax.set_xlim(float(t[0]), float(t[-1]) if t[-1] > t[0] else float(t[0]) + 1.0)
    label_axes(ax, TIME_LABEL, "status: records [-]", title="solver status per record")
    return NamedFigure("solver_status", fig)


def position_figure(src: PlotSource, title: str | None = None) -> NamedFigure:
    """Platform position x, y, z [m] against the reference (and the analytic plant)."""
    fig = new_figure(3, 1, title=title or f"{src.robot or 'robot'}: platform position")
    pos, ref = src.log["position"], src.log["reference_position"]
    for k, axis in enumerate("xyz"):
        ax = fig.add_subplot(3, 1, k + 1)
        plot_series(ax, src.t, pos[:, k], labels=[axis], color="tab:blue", linewidth=1.3)
        plot_series(ax, src.t, ref[:, k], labels=[f"{axis} reference"], **REFERENCE_STYLE)
        if src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                src.analytic["position"][:, k],
                labels=[f"{axis} analytic"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{axis} [m]")
    return NamedFigure("position", fig)


def error_figure(src: PlotSource, title: str | None = None) -> NamedFigure:
    """Tracking error: position per axis [mm] and the orientation error angle [deg]."""
    fig = new_figure(2, 1, title=title or f"{src.robot or 'robot'}: tracking error")
    err = src.position_error() * 1e3
    ax = fig.add_subplot(2, 1, 1)
    plot_series(ax, src.t, err, labels=["x", "y", "z"], linewidth=1.2)
    label_axes(ax, TIME_LABEL, "position error [mm]")
    ax = fig.add_subplot(2, 1, 2)
    angle = np.linalg.norm(src.orientation_error(), axis=1)
    plot_series(ax, src.t, angle, labels=["|rotation|"], color="tab:purple", linewidth=1.2)
    label_axes(ax, TIME_LABEL, "orientation error [deg]")
    return NamedFigure("error", fig)


def generic_figures(src: PlotSource) -> list[NamedFigure]:
    """Position, error and (winch robots) torques: the set for a robot without a paper."""
    figures = [position_figure(src), error_figure(src)]
    torques = torque_figure(src)
    if torques is not None:
        figures.append(torques)
    return figures
