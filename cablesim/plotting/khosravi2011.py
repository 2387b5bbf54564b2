"""Figures of seed paper 000 (Khosravi & Taghirad 2011, planar robot with elastic cables, §4):
desired and actual unstretched lengths L2 = r·q + L0 per cable (fig. 2), the platform's x, y, φ
against time (fig. 3) and the 3-D phase portrait of (ẋ, ẏ, φ̇) (fig. 4)."""

from __future__ import annotations

import numpy as np

from cablesim.plotting.common import TIME_LABEL
from cablesim.plotting.source import PlotSource
from cablesim.plotting.style import (
    ANALYTIC_STYLE,
    REFERENCE_STYLE,
    NamedFigure,
    cable_color,
    label_axes,
    new_figure,
    plot_series,
)

__all__ = ["PAPER", "khosravi_figures"]

PAPER = "Khosravi & Taghirad 2011"


def _target(src: PlotSource) -> np.ndarray | None:
    """the controller's set-point of L2 [m], shape (m,), when the scenario gives one"""
    target = src.controller_table.get("target_rest_length")
    if not isinstance(target, list) or len(target) != src.n_cables:
        return None
    return np.array(target, dtype=float)


def rest_length_figure(src: PlotSource) -> NamedFigure:
    """Fig. 2: desired and actual L2 = r q + L0 [m], one panel per cable."""
    m = src.n_cables
    # the logged unstretched length is L0 + s with the spool pay-out s = r q: the paper's
    # L2 = r q + L0 at full precision (the model.xml attachment keeps L0 to 6 digits only)
    l2 = src.log["cable_rest_length"]
    target = _target(src)
    cols = 2 if m > 1 else 1
    rows = -(-m // cols)
    fig = new_figure(rows, cols, title=f"{PAPER}, fig. 2: desired and actual L2 = r q + L0")
    for i in range(m):
        ax = fig.add_subplot(rows, cols, i + 1)
        plot_series(
            ax, src.t, l2[:, i], labels=[f"L2,{i + 1} actual"], color=cable_color(i), linewidth=1.4
        )
        if target is not None:
            ax.axhline(target[i], label=f"L2,{i + 1} desired = {target[i]:g} m", **REFERENCE_STYLE)  # type: ignore[arg-type]
        if src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                src.analytic["cable_rest_length"][:, i],
                labels=[f"L2,{i + 1} analytic model"],
                color="black",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"L2,{i + 1} [m]", title=f"cable {i + 1}")
    return NamedFigure("fig2_rest_lengths", fig)


def _task(src: PlotSource, log_name: str = "log") -> np.ndarray:
    """x [m], y [m], φ [rad] per record, shape (N, 3): the planar task coordinates where logged,
    else the platform point and the yaw of its quaternion."""
    log = src.log if log_name == "log" else src.analytic
    assert log is not None
    task = log.fields.get("task_position")
    if task is not None and task.ndim == 2 and task.shape[1] == 3:
        return task
    q = log["orientation"]
    yaw = 2.0 * np.arctan2(
        q[:, 3], q[:, 0]
    )  # a rotation about z only: q = (cos φ/2, 0, 0, sin φ/2)
    return np.column_stack([log["position"][:, :2], yaw])


def task_figure(src: PlotSource) -> NamedFigure:
    """Fig. 3: platform x [m], y [m] and φ [rad] against time."""
    fig = new_figure(3, 1, title=f"{PAPER}, fig. 3: position and orientation of the end-effector")
    task = _task(src)
    ref = src.log.fields.get("task_reference")
    analytic = _task(src, "analytic") if src.analytic is not None else None
    for k, (name, unit) in enumerate((("x", "m"), ("y", "m"), ("φ", "rad"))):
        ax = fig.add_subplot(3, 1, k + 1)
        plot_series(ax, src.t, task[:, k], labels=[name], color="tab:blue", linewidth=1.4)
        # paper 000's controller tracks cable lengths: without a [trajectory] the logged task
        # reference is only the held start pose, which the platform is not meant to keep
        if src.trajectory_type and ref is not None and ref.ndim == 2 and ref.shape[1] == 3:
            plot_series(ax, src.t, ref[:, k], labels=[f"{name} reference"], **REFERENCE_STYLE)
        if analytic is not None and src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                analytic[:, k],
                labels=[f"{name} analytic model"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{name} [{unit}]")
    return NamedFigure("fig3_task_space", fig)


def phase_portrait_figure(src: PlotSource) -> NamedFigure:
    """Fig. 4: the trajectory of (ẋ [m/s], ẏ [m/s], φ̇ [rad/s]), start and end marked."""
    v = src.log["linear_velocity"]
    w = src.log["angular_velocity"][:, 2]
    fig = new_figure(title=f"{PAPER}, fig. 4: phase portrait of the system in task space")
    fig.set_figheight(6.0)
    ax = fig.add_subplot(projection="3d")
    ax.plot(
        v[:, 0],
        v[:, 1],
        w,
        color="tab:blue",
        linewidth=0.9,
        label=r"$(\dot x, \dot y, \dot\varphi)$",
    )
    ax.scatter([v[0, 0]], [v[0, 1]], [w[0]], color="tab:green", s=25, label=f"t = {src.t[0]:g} s")
    ax.scatter([v[-1, 0]], [v[-1, 1]], [w[-1]], color="tab:red", s=25, label=f"t = {src.t[-1]:g} s")
    ax.set_zlabel(r"$\dot\varphi$ [rad/s]")
    label_axes(ax, r"$\dot x$ [m/s]", r"$\dot y$ [m/s]")
    return NamedFigure("fig4_phase_portrait", fig)


def khosravi_figures(src: PlotSource) -> list[NamedFigure]:
    """Figs. 2–4 of paper 000."""
    return [rest_length_figure(src), task_figure(src), phase_portrait_figure(src)]
