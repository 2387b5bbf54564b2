"""The wrench-feasible workspace of a robot on a grid, with its data file and its plot."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from cablesim.workspace.feasibility import FeasibilityStats

__all__ = ["WorkspaceResult"]

#: most z-levels drawn per orientation slice of a spatial workspace
MAX_Z_LEVELS = 5


@dataclass
class WorkspaceResult:
    """Feasibility and tension margin of every grid pose, per orientation slice.

    Shapes: S orientation slices, P grid points, d = 2 (planar) or 3 (spatial) grid coordinates,
    n task DOF, m cables.
    """

    robot: str
    task: str
    points: np.ndarray
    """grid points (x, y) or (x, y, z) of ``platform_center`` [m], shape (P, d)"""
    axes: tuple[np.ndarray, ...] | None
    """the grid axes [m] (``points`` is their product, last axis fastest), or None for a list of
    points"""
    orientations: np.ndarray
    """orientation slices (rx, ry, rz) [deg], shape (S, 3): R = Rz·Ry·Rx (fixed axes)"""
    feasible: np.ndarray
    """bool, shape (S, P): the pose sustains every wrench of the set within the bounds"""
    margin: np.ndarray
    """signed tension margin [N], shape (S, P): the largest s such that tensions within
    [t_min + s, t_max − s] produce every wrench of the set; < 0 outside (−inf: degenerate or
    unreachable pose)"""
    t_min: np.ndarray
    """lower tension bounds [N], shape (m,)"""
    t_max: np.ndarray
    """upper tension bounds [N], shape (m,) (may be inf)"""
    anchors: np.ndarray
    """cable anchors A_i [m], shape (m, 3)"""
    gravity: bool
    """whether the platform's weight was included"""
    accelerations: np.ndarray
    """task accelerations the platform must reach [m/s², rad/s²], shape (J, n) (J may be 0)"""
    external_wrenches: np.ndarray
    """wrenches applied to the platform by its surroundings [N, N·m], shape (K, n)"""
    timing: dict[str, float] = field(default_factory=dict)
    """seconds spent: "structure_matrices", "dynamics", "feasibility", "total"; and
    "us_per_pose" (total / poses)"""
    stats: FeasibilityStats = field(default_factory=FeasibilityStats)

    @property
    def n_poses(self) -> int:
        """S·P poses evaluated."""
        return int(self.feasible.size)

    @property
    def feasible_fraction(self) -> float:
        """Share of feasible poses over all slices."""
        return float(self.feasible.mean()) if self.feasible.size else 0.0

    @property
    def grid_shape(self) -> tuple[int, ...] | None:
        """(len(ax) for ax in axes), or None for a list of points."""
        return None if self.axes is None else tuple(len(a) for a in self.axes)

    def summary(self) -> str:
        """One line per slice: feasible share and largest margin."""
        lines = []
        for s, rpy in enumerate(self.orientations):
            best = float(np.max(self.margin[s])) if self.margin.shape[1] else float("nan")
            lines.append(
                f"{self.robot} orientation {tuple(float(v) for v in rpy)} deg: "
                f"{int(self.feasible[s].sum())}/{self.feasible.shape[1]} poses feasible "
                f"({100 * self.feasible[s].mean():.1f} %), largest margin {best:.4g} N"
            )
        if "us_per_pose" in self.timing:
            lines.append(
                f"{self.timing['us_per_pose']:.2f} µs per pose for structure matrices and "
                f"feasibility ({self.n_poses} poses; {self.timing['total']:.2f} s in all)"
            )
        return "\n".join(lines)

    # ------------------------------------------------------------------ output
    def save(self, path: str | Path) -> Path:
        """Write every array to an ``.npz`` file (``numpy.load`` reads it back)."""
        path = Path(path)
        arrays: dict[str, Any] = {
            "robot": np.array(self.robot),
            "task": np.array(self.task),
            "points": self.points,
            "orientations": self.orientations,
            "feasible": self.feasible,
            "margin": self.margin,
            "t_min": self.t_min,
            "t_max": self.t_max,
            "anchors": self.anchors,
            "gravity": np.array(self.gravity),
            "accelerations": self.accelerations,
            "external_wrenches": self.external_wrenches,
        }
        if self.axes is not None:
            for k, ax in enumerate(self.axes):
                arrays[f"axis_{'xyz'[k]}"] = ax
        np.savez_compressed(path, **arrays)
        return path

    def plot(self, path: str | Path) -> Path:
        """Draw the feasible region (coloured by margin) over the frame with the anchors, one
        panel per orientation slice (and per z-level for spatial robots); writes a PNG."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        path = Path(path)
        spatial = self.points.shape[1] == 3
        levels: list[int] = [0]
        if spatial and self.axes is not None:
            nz = len(self.axes[2])
            levels = sorted(set(np.linspace(0, nz - 1, min(nz, MAX_Z_LEVELS)).round().astype(int)))
        n_rows, n_cols = len(self.orientations), len(levels)
        fig, axs = plt.subplots(
            n_rows,
            n_cols,
            figsize=(3.4 * n_cols + 1.2, 3.4 * n_rows + 0.4),
            squeeze=False,
            layout="constrained",
        )
        finite = self.margin[np.isfinite(self.margin) & self.feasible]
        vmax = float(finite.max()) if finite.size else 1.0
        image = None
        for s, rpy in enumerate(self.orientations):
            for c, level in enumerate(levels):
                ax = axs[s, c]
                image = self._draw_slice(ax, s, level, spatial, vmax) or image
                ax.plot(self.anchors[:, 0], self.anchors[:, 1], "o", color="tab:red", ms=5)
                if self.task == "planar":
                    title = f"φ = {float(rpy[2]):g}°"
                elif self.task == "spatial":
                    title = f"rot {tuple(round(float(v), 1) for v in rpy)}°"
                else:
                    title = "translational platform"
                if spatial and self.axes is not None:
                    title += f", z = {self.axes[2][level]:.2f} m"
                ax.set_title(title, fontsize=9)
                ax.set_xlabel("x [m]")
                ax.set_ylabel("y [m]")
                ax.set_aspect("equal")
        if image is not None:
            fig.colorbar(image, ax=axs, shrink=0.8, label="tension margin [N]")
        fig.suptitle(
            f"{self.robot}: wrench-feasible workspace "
            f"({100 * self.feasible_fraction:.1f} % of {self.n_poses} poses)",
            fontsize=10,
        )
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return path

    def _draw_slice(self, ax: Any, s: int, level: int, spatial: bool, vmax: float) -> Any:
        margin = np.where(self.feasible[s], self.margin[s], np.nan)
        if self.axes is None:
            pts = self.points
            ax.scatter(pts[:, 0], pts[:, 1], s=4, c="0.85")
            return ax.scatter(
                pts[:, 0], pts[:, 1], s=6, c=margin, cmap="viridis", vmin=0.0, vmax=vmax
            )
        shape = self.grid_shape
        assert shape is not None
        grid = margin.reshape(shape)
        mask = self.feasible[s].reshape(shape)
        if spatial:
            grid, mask = grid[:, :, level], mask[:, :, level]
        xs, ys = self.axes[0], self.axes[1]
        dx = (xs[1] - xs[0]) / 2 if len(xs) > 1 else 0.5
        dy = (ys[1] - ys[0]) / 2 if len(ys) > 1 else 0.5
        extent = (xs[0] - dx, xs[-1] + dx, ys[0] - dy, ys[-1] + dy)
        ax.imshow(
            np.where(mask, np.nan, 1.0).T,
            origin="lower",
            extent=extent,
            cmap="Greys",
            vmin=0.0,
            vmax=5.0,
        )
        return ax.imshow(grid.T, origin="lower", extent=extent, cmap="viridis", vmin=0.0, vmax=vmax)
