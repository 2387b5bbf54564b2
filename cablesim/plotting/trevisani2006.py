"""Figures of seed paper 001 (Trevisani, Gallina & Williams 2006, CDDR with passive SCARA, §6):
X and Y responses with the reference and the errors (figs. 6, 9, 12), actuator torques and cable
tensions (figs. 7, 10, 13) and the motion to scale with the SCARA links at several instants and
the cables dashed at the start and end (figs. 8, 11)."""

from __future__ import annotations

import numpy as np

from cablesim.plotting.common import TIME_LABEL, draw_bounds, draw_per_cable
from cablesim.plotting.scara import scara_poses
from cablesim.plotting.source import PlotSource
from cablesim.plotting.style import (
    ANALYTIC_STYLE,
    REFERENCE_STYLE,
    NamedFigure,
    label_axes,
    new_figure,
    plot_series,
)

__all__ = ["PAPER", "figure_numbers", "trevisani_figures"]

PAPER = "Trevisani et al. 2006"
#: SCARA poses drawn in the path figure (the paper draws about a dozen)
N_POSES = 10
# a path closes when it ends within this distance of its start [m] (the circle of §6 returns to
# its start to within the tracking error, < 0.1 mm); the paper then dashes the cables at the
# start and the midpoint, which is the far side of the circle
CLOSED_PATH = 1e-3

# the paper's figure numbers per test of §6: (response, torques and tensions, path to scale)
_FIGURES = {
    "step": (6, 7, None, "step responses"),
    "line": (9, 10, 8, "straight-line motion"),
    "circle": (12, 13, 11, "circular motion"),
}


def _test_of(src: PlotSource) -> str | None:
    kind = src.trajectory_type.lower()
    for test in _FIGURES:
        if test in kind:
            return test
    return None


def figure_numbers(src: PlotSource) -> tuple[int | None, int | None, int | None]:
    """The paper's (response, torques/tensions, path) figure numbers for this log's test (by the
    scenario's trajectory type), ``None`` where the paper has no such figure."""
    test = _test_of(src)
    if test is None:
        return (None, None, None)
    response, forces, path, _ = _FIGURES[test]
    return (response, forces, path)


def _title(number: int | None, what: str, src: PlotSource, like: str) -> str:
    test = _test_of(src)
    motion = f" for {_FIGURES[test][3]}" if test else ""
    fig = f"fig. {number}" if number is not None else f"as figs. {like}"
    return f"{PAPER}, {fig}: {what}{motion}"


def response_figure(src: PlotSource) -> NamedFigure:
    """X and Y against the reference [m] (top) and their errors [mm] (bottom)."""
    number, _, _ = figure_numbers(src)
    fig = new_figure(2, 2, title=_title(number, "X and Y responses and errors", src, "6, 9, 12"))
    pos, ref = src.log["position"], src.log["reference_position"]
    err = (pos - ref) * 1e3
    for k, axis in enumerate("XY"):
        ax = fig.add_subplot(2, 2, k + 1)
        plot_series(ax, src.t, pos[:, k], labels=[axis], color="tab:blue", linewidth=1.4)
        plot_series(ax, src.t, ref[:, k], labels=[f"{axis} reference"], **REFERENCE_STYLE)
        if src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                src.analytic["position"][:, k],
                labels=[f"{axis} analytic model"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{axis} [m]", title=f"{axis} response")
        ax = fig.add_subplot(2, 2, k + 3)
        plot_series(ax, src.t, err[:, k], labels=[f"{axis} error"], color="tab:red", linewidth=1.2)
        if src.analytic is not None:
            e_a = (src.analytic["position"] - src.analytic["reference_position"]) * 1e3
            plot_series(
                ax,
                src.analytic.t,
                e_a[:, k],
                labels=[f"{axis} error, analytic model"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{axis} error [mm]", title=f"{axis} error")
    return NamedFigure(f"fig{number}_xy_response" if number else "xy_response", fig)


def forces_figure(src: PlotSource) -> NamedFigure:
    """Actuator torques [N·m] with the ±20 N·m limit (left), cable tensions [N] (right); for a
    log without motor torques only the tensions."""
    _, number, _ = figure_numbers(src)
    has_torque = src.has("motor_torque")
    what = "actuator torques and cable tensions" if has_torque else "cable tensions"
    fig = new_figure(1, 2 if has_torque else 1, title=_title(number, what, src, "7, 10, 13"))
    col = 1
    if has_torque:
        ax = fig.add_subplot(1, 2, col)
        analytic = None
        if src.analytic is not None and src.analytic.fields.get("motor_torque") is not None:
            analytic = (src.analytic.t, src.analytic["motor_torque"])
        draw_per_cable(ax, src.t, src.log["motor_torque"], symbol="τ", analytic=analytic)
        draw_bounds(ax, src.torque_limit(), "N·m")
        label_axes(ax, TIME_LABEL, "torque [N·m]", title="actuator torques")
        col = 2
    ax = fig.add_subplot(1, 2 if has_torque else 1, col)
    analytic = (src.analytic.t, src.analytic["tension"]) if src.analytic is not None else None
    draw_per_cable(ax, src.t, src.log["tension"], symbol="t", analytic=analytic)
    draw_bounds(ax, src.tension_bounds(), "N")
    label_axes(ax, TIME_LABEL, "tension [N]", title="cable tensions")
    return NamedFigure(f"fig{number}_torques_tensions" if number else "torques_tensions", fig)


def path_figure(src: PlotSource) -> NamedFigure | None:
    """The motion to scale: end-effector path and reference, the SCARA links at
    :data:`N_POSES` instants, the cables dashed at the start and end (and at the midpoint of a
    closed path, as fig. 11 does, the far side of the circle); ``None`` without passive joint
    angles."""
    if not src.has("passive_joint_angle"):
        return None
    _, _, number = figure_numbers(src)
    t = src.t
    pos, ref = src.log["position"], src.log["reference_position"]
    closed = bool(np.linalg.norm(pos[-1, :2] - pos[0, :2]) < CLOSED_PATH)
    moving = _motion_span(pos)
    instants = np.unique(np.linspace(moving[0], moving[1], N_POSES).round().astype(int))
    cable_at = [0, (moving[0] + moving[1]) // 2] if closed else [0, len(t) - 1]
    poses = scara_poses(src.log["passive_joint_angle"][instants], src.model)
    cable_poses = scara_poses(src.log["passive_joint_angle"][cable_at], src.model)

    fig = new_figure(title=_title(number, "motion to scale", src, "8, 11"), width=8.0)
    fig.set_figheight(6.0)
    ax = fig.add_subplot()
    a = poses.anchors
    if len(a):
        ring = np.vstack([a, a[:1]])
        ax.plot(ring[:, 0], ring[:, 1], color="0.3", linewidth=1.0, label="base polygon")
        ax.plot(a[:, 0], a[:, 1], "s", color="tab:red", markersize=6, label="anchors A_i")
        for i, (x, y) in enumerate(a):
            ax.annotate(f"A{i + 1}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    for k in range(len(instants)):
        xs = [poses.base[k, 0], poses.elbow[k, 0], poses.end[k, 0]]
        ys = [poses.base[k, 1], poses.elbow[k, 1], poses.end[k, 1]]
        ax.plot(
            xs,
            ys,
            "-o",
            color="tab:gray",
            linewidth=1.6,
            markersize=3,
            alpha=0.8,
            label="SCARA links" if k == 0 else "_",
        )
    for k, when in enumerate(cable_at):
        for i in range(len(a)):
            ax.plot(
                [a[i, 0], cable_poses.end[k, 0]],
                [a[i, 1], cable_poses.end[k, 1]],
                "--",
                color="tab:orange" if k == 0 else "tab:green",
                linewidth=1.0,
                label=f"cables at t = {t[when]:.2f} s" if i == 0 else "_",
            )
    ax.plot(ref[:, 0], ref[:, 1], **REFERENCE_STYLE, label="reference path")  # type: ignore[arg-type]
    ax.plot(pos[:, 0], pos[:, 1], color="tab:blue", linewidth=1.6, label="end-effector path")
    ax.plot(pos[0, 0], pos[0, 1], "o", color="tab:blue", markersize=5, label="start")
    ax.set_aspect("equal", adjustable="datalim")
    label_axes(ax, "x [m]", "y [m]")
    # below the axes: inside, the legend would hide the base polygon's upper side
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=4)
    return NamedFigure(f"fig{number}_path" if number else "path", fig)


def _motion_span(pos: np.ndarray) -> tuple[int, int]:
    """First and last record of the motion (a step longer than 1e-6 of the path's extent): the
    poses are spread over the motion, not over the rest before and after it."""
    extent = float(np.ptp(pos[:, :2], axis=0).max()) if len(pos) else 0.0
    if extent == 0.0:
        return (0, len(pos) - 1)
    d = np.linalg.norm(np.diff(pos[:, :2], axis=0), axis=1)
    moving = np.nonzero(d > 1e-6 * extent)[0]
    if len(moving) == 0:
        return (0, len(pos) - 1)
    return (int(moving[0]), int(moving[-1]) + 1)


def trevisani_figures(src: PlotSource) -> list[NamedFigure]:
    """Figs. 6–13 of paper 001 that this log can give."""
    figures = [response_figure(src), forces_figure(src)]
    path = path_figure(src)
    if path is not None:
        figures.append(path)
    return figures
