"""Figures of seed paper 002 (KNTU CDRPM, spatial robot with 8 cables): the open-loop z response
(fig. 6), the closed-loop position and orientation against the reference (fig. 8) and their
errors in mm and degrees (fig. 9).

An open-loop run (controller ``open_loop``: free fall, equal tensions) gets fig. 6; a closed-loop
run figs. 8 and 9.
"""

from __future__ import annotations

import numpy as np

from cablesim.plotting.common import TIME_LABEL
from cablesim.plotting.source import PlotSource
from cablesim.plotting.style import (
    ANALYTIC_STYLE,
    REFERENCE_STYLE,
    NamedFigure,
    label_axes,
    new_figure,
    plot_series,
)

__all__ = ["PAPER", "kntu_figures"]

PAPER = "KNTU CDRPM (paper 002)"
_ANGLES = ("roll (about x)", "pitch (about y)", "yaw (about z)")


def open_loop_figure(src: PlotSource) -> NamedFigure:
    """Fig. 6: platform height z [m] against time under the open-loop cable tensions. When no
    cable pulls (free fall), a second panel shows how far the platform lags a free body [mm]."""
    z = src.log["position"][:, 2]
    free = _free_fall(src)
    fig = new_figure(
        1 if free is None else 2, 1, title=f"{PAPER}, fig. 6: response of the open-loop excitation"
    )
    ax = fig.add_subplot(1 if free is None else 2, 1, 1)
    plot_series(ax, src.t, z, labels=["z"], color="tab:blue", linewidth=1.4)
    if src.analytic is not None:
        plot_series(
            ax,
            src.analytic.t,
            src.analytic["position"][:, 2],
            labels=["z analytic model"],
            color="tab:orange",
            **ANALYTIC_STYLE,
        )
    if free is not None:
        plot_series(
            ax,
            src.t,
            free,
            labels=["free body, z0 + v0 t − g t²/2"],
            color="black",
            linestyle=":",
            linewidth=1.2,
        )
    label_axes(ax, TIME_LABEL, "z [m]", title="platform height")
    if free is not None:
        ax = fig.add_subplot(2, 1, 2)
        plot_series(
            ax, src.t, (z - free) * 1e3, labels=["z − z free body"], color="tab:blue", linewidth=1.4
        )
        label_axes(
            ax, TIME_LABEL, "z − z_free [mm]", title="lag behind a free body (the cables' inertia)"
        )
    return NamedFigure("fig6_open_loop_z", fig)


def _free_fall(src: PlotSource) -> np.ndarray | None:
    """z of a free body from the platform's initial height and rate under the model's gravity
    [m], shape (N,); ``None`` unless every commanded tension is zero and gravity is on: paper
    002's check is that the platform falls slower than that, since it drags the cables along."""
    g = _gravity_z(src)
    command = src.log.fields.get("tension_command")
    if g >= 0.0 or command is None or not np.all(command == 0.0):
        return None
    t = src.t - src.t[0]
    z0, vz0 = src.log["position"][0, 2], src.log["linear_velocity"][0, 2]
    return np.asarray(z0 + vz0 * t + 0.5 * g * t**2)


def _gravity_z(src: PlotSource) -> float:
    """z component of the model's gravity [m/s²]; 0 without a model"""
    return float(src.model.opt.gravity[2]) if src.model is not None else 0.0


def tracking_figure(src: PlotSource) -> NamedFigure:
    """Fig. 8: x, y, z [m] and roll, pitch, yaw [deg] against the reference."""
    fig = new_figure(2, 3, title=f"{PAPER}, fig. 8: closed-loop performance")
    pos, ref = src.log["position"], src.log["reference_position"]
    ang = src.orientation_angles()
    ang_ref = src.orientation_angles(field="reference_orientation")
    a_pos = src.analytic["position"] if src.analytic is not None else None
    a_ang = src.orientation_angles(src.analytic) if src.analytic is not None else None
    for k, axis in enumerate("xyz"):
        ax = fig.add_subplot(2, 3, k + 1)
        plot_series(ax, src.t, pos[:, k], labels=[axis], color="tab:blue", linewidth=1.4)
        plot_series(ax, src.t, ref[:, k], labels=[f"{axis} reference"], **REFERENCE_STYLE)
        if a_pos is not None and src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                a_pos[:, k],
                labels=[f"{axis} analytic"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{axis} [m]", title=f"position {axis}")
    for k, name in enumerate(_ANGLES):
        ax = fig.add_subplot(2, 3, k + 4)
        short = name.split()[0]
        plot_series(ax, src.t, ang[:, k], labels=[short], color="tab:purple", linewidth=1.4)
        plot_series(ax, src.t, ang_ref[:, k], labels=[f"{short} reference"], **REFERENCE_STYLE)
        if a_ang is not None and src.analytic is not None:
            plot_series(
                ax,
                src.analytic.t,
                a_ang[:, k],
                labels=[f"{short} analytic"],
                color="tab:orange",
                **ANALYTIC_STYLE,
            )
        label_axes(ax, TIME_LABEL, f"{short} [deg]", title=name)
    return NamedFigure("fig8_closed_loop", fig)


def error_figure(src: PlotSource) -> NamedFigure:
    """Fig. 9: position error [mm] per axis and orientation error [deg] per axis (rotation vector
    of R·R_refᵀ); paper 002 reports below 0.1 mm and 0.05°."""
    fig = new_figure(
        2, 1, title=f"{PAPER}, fig. 9: error of position and orientation in closed loop"
    )
    err = src.position_error() * 1e3
    rot = src.orientation_error()
    ax = fig.add_subplot(2, 1, 1)
    for k, axis in enumerate("xyz"):
        plot_series(ax, src.t, err[:, k], labels=[f"e_{axis}"], color=f"C{k}", linewidth=1.2)
    if src.analytic is not None:
        e_a = src.position_error(src.analytic) * 1e3
        for k, axis in enumerate("xyz"):
            plot_series(
                ax,
                src.analytic.t,
                e_a[:, k],
                labels=[f"e_{axis} analytic"],
                color=f"C{k}",
                **ANALYTIC_STYLE,
            )
    label_axes(ax, TIME_LABEL, "position error [mm]", title=f"max |e| = {_max_norm(err):.3g} mm")
    ax = fig.add_subplot(2, 1, 2)
    for k, axis in enumerate("xyz"):
        plot_series(ax, src.t, rot[:, k], labels=[f"about {axis}"], color=f"C{k}", linewidth=1.2)
    if src.analytic is not None:
        r_a = src.orientation_error(src.analytic)
        for k, axis in enumerate("xyz"):
            plot_series(
                ax,
                src.analytic.t,
                r_a[:, k],
                labels=[f"about {axis}, analytic"],
                color=f"C{k}",
                **ANALYTIC_STYLE,
            )
    label_axes(
        ax, TIME_LABEL, "orientation error [deg]", title=f"max |rotation| = {_max_norm(rot):.3g}°"
    )
    return NamedFigure("fig9_errors", fig)


def _max_norm(v: np.ndarray) -> float:
    n = np.linalg.norm(v, axis=1)
    return float(np.nanmax(n)) if n.size else float("nan")


def kntu_figures(src: PlotSource) -> list[NamedFigure]:
    """Fig. 6 for an open-loop run, figs. 8 and 9 for a closed-loop one."""
    if src.controller == "open_loop":
        return [open_loop_figure(src)]
    return [tracking_figure(src), error_figure(src)]
