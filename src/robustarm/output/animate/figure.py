"""The animation's figure: the arm as a stick figure, the desired pose as a translucent ghost,
the tip's path trailing behind and a time readout; in the arm's plane for a planar robot, in
3-D (mpl_toolkits.mplot3d) otherwise.

Built with matplotlib's object API and the style of :mod:`robustarm.output.plots.run` (Okabe–Ito
colours,
SI units on every axis); :meth:`ArmFigure.show` moves the artists to one frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import matplotlib
import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Text
from mpl_toolkits.mplot3d.art3d import Line3D  # type: ignore[import-untyped]

from robustarm.output.animate.paths import ArmPaths
from robustarm.output.plots.run import OKABE_ITO, STYLE
from robustarm.types import Array

# 640 × 560 pixels at DPI: even sides, as H.264 (yuv420p) needs for MP4.
FIGSIZE = (6.4, 5.6)
DPI = 100
ARM_COLOUR, GHOST_COLOUR = OKABE_ITO[0], OKABE_ITO[1]
GHOST_ALPHA = 0.35
# Blank space around the arm's reach, as a fraction of the largest extent.
MARGIN = 0.08
NO_LAYOUT: dict[str, Any] = {"figure.autolayout": False, "figure.constrained_layout.use": False}


def _place(line: Line2D, points: Array) -> None:
    """Move a line (2-D or 3-D) to the vertices ``points : (m, 3)``."""
    if isinstance(line, Line3D):
        line.set_data_3d(points[:, 0], points[:, 1], points[:, 2])
    else:
        line.set_data(points[:, 0], points[:, 1])


@dataclass(frozen=True)
class ArmFigure:
    """A figure whose artists :meth:`show` moves to frame k of ``paths``."""

    figure: Figure
    paths: ArmPaths
    arm: Line2D
    ghost: Line2D
    trail: Line2D
    readout: Text
    warning: Text
    speedup: float
    message: str
    decimals: int

    @property
    def frames(self) -> int:
        return int(self.paths.t.size)

    def show(self, k: int) -> None:
        p = self.paths
        _place(self.arm, p.arm[k])
        _place(self.ghost, p.ghost[k])
        _place(self.trail, p.tip[: p.trail_length(k)])
        self.readout.set_text(
            f"t = {p.t[k]:.{self.decimals}f} s   (playback {self.speedup:g}× real time)"
        )
        self.warning.set_text(self.message if k == self.frames - 1 else "")


def _decimals(paths: ArmPaths) -> int:
    """Digits of the time readout: enough that consecutive frames differ (a GIF merges
    identical consecutive frames)."""
    step = float(np.diff(paths.t).min()) if paths.t.size > 1 else 1.0
    return max(2, math.ceil(-math.log10(step))) if step > 0 else 3


def _limits(paths: ArmPaths) -> tuple[Array, Array]:
    lo, hi = paths.bounds()
    centre, half = (lo + hi) / 2, (hi - lo).max() / 2
    half = (half if half > 0 else 0.5) * (1 + MARGIN)
    return centre - half, centre + half


def _planar_axes(fig: Figure, paths: ArmPaths) -> Axes:
    ax = fig.add_subplot()
    lo, hi = _limits(paths)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x [m]", ylabel="y [m]")
    ax.set_aspect("equal")
    ax.grid(True, alpha=0.3)
    ax.plot([0.0], [0.0], marker="^", ms=10, color="0.3", ls="none", label="base (joint 1)")
    return ax


def _spatial_axes(fig: Figure, paths: ArmPaths) -> Axes:
    ax = fig.add_subplot(projection="3d")
    lo, hi = _limits(paths)
    ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.set_box_aspect((1.0, 1.0, 1.0))
    ax.plot([0.0], [0.0], [0.0], marker="^", ms=10, color="0.3", ls="none", label="base")
    return ax


def _line(
    ax: Axes,
    points: Array,
    planar: bool,
    *,
    color: str,
    lw: float,
    label: str,
    ls: str = "-",
    alpha: float = 1.0,
    marker: str = "",
    ms: float = 0.0,
    mfc: str | None = None,
) -> Line2D:
    """A line through ``points : (K, 3)`` on a 2-D or a 3-D axes."""
    coords = (points[:, 0], points[:, 1]) if planar else (points[:, 0], points[:, 1], points[:, 2])
    (line,) = ax.plot(
        *coords,
        color=color,
        lw=lw,
        ls=ls,
        alpha=alpha,
        marker=marker,
        ms=ms,
        mfc=mfc,
        solid_capstyle="round",
        label=label,
    )
    return line


def arm_figure(paths: ArmPaths, *, title: str, speedup: float, message: str = "") -> ArmFigure:
    """The figure of frame 0, ready for :meth:`ArmFigure.show`.

    message : shown in a box at the bottom on the last frame (e.g. why the run diverged).
    """
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        fig = Figure(figsize=FIGSIZE, dpi=DPI, layout="constrained")
        FigureCanvasAgg(fig)  # a canvas of our own: no pyplot, no display
        planar = paths.planar
        ax = _planar_axes(fig, paths) if planar else _spatial_axes(fig, paths)
        _line(ax, paths.tip_ref, planar, color="0.55", lw=1.0, ls=":", label="desired tip path")
        trail = _line(ax, paths.tip[:1], planar, color=ARM_COLOUR, lw=1.0, label="tip path")
        ghost = _line(
            ax,
            paths.ghost[0],
            planar,
            color=GHOST_COLOUR,
            lw=10,  # wider than the arm: a halo around it when tracking is tight
            alpha=GHOST_ALPHA,
            marker="o",
            ms=7,
            label="desired pose $q_d$",
        )
        arm = _line(
            ax,
            paths.arm[0],
            planar,
            color=ARM_COLOUR,
            lw=4,
            marker="o",
            ms=6,
            mfc="white",
            label="arm (plant's $q$)",
        )
        ax.legend(loc="upper right", fontsize=8)
        if title:
            fig.suptitle(title, fontsize=10)
        # The axes' own title line: it has room reserved by the layout, so it never covers
        # the arm or the legend.
        readout = ax.set_title(" ", loc="left", family="monospace", fontsize=9)
    # An empty text draws nothing, its box included; the message fills it on the last frame.
    warning = fig.text(
        0.5,
        0.0,
        "",
        ha="center",
        va="bottom",
        fontsize=9,
        bbox={"facecolor": "white", "alpha": 0.9},
    )
    figure = ArmFigure(
        fig, paths, arm, ghost, trail, readout, warning, speedup, message, _decimals(paths)
    )
    figure.show(0)
    # Lay the figure out once, then freeze it: the constrained layout would otherwise run (and
    # draw the figure an extra time) on every frame, tripling the render time, and the axes
    # would shift as the readout's width changes.
    fig.canvas.draw()
    # None (not "none", which leaves a placeholder engine that savefig still lays out with);
    # the rc settings make None mean "no engine" whatever the user's matplotlibrc says.
    with matplotlib.rc_context(NO_LAYOUT):  # type: ignore[arg-type]
        fig.set_layout_engine(None)
    box = ax.get_position()
    warning.set_position(((box.x0 + box.x1) / 2, box.y0 + 0.015))  # inside the axes' bottom
    return figure
