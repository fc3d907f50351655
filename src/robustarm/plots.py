"""Plots of a run, in one style: SI units on every axis, joint names in legends, colour-blind-safe
colours (Okabe–Ito), readable at 100 % on a laptop screen.

Figures are built with matplotlib's object API (no pyplot), so no display or backend choice is
needed and the user's pyplot state is never touched."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from cycler import cycler
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from robustarm.models.base import Array
from robustarm.result import Result

OKABE_ITO = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
# Applied per figure (plt.rc_context), never to the user's global matplotlib settings.
STYLE: dict[str, Any] = {"axes.prop_cycle": cycler(color=OKABE_ITO), "font.size": 10}


def _joint_names(result: Result) -> list[str]:
    return [f"joint {i + 1}" for i in range(result.q.shape[1])]


def plot_error(result: Result, ax: Axes) -> None:
    """Position error q̃ = q_d − q per joint [rad]."""
    for i, name in enumerate(_joint_names(result)):
        ax.plot(result.t, result.e[:, i], label=f"$\\tilde q_{i + 1}$ ({name})")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlabel="time t [s]", ylabel="position error $q_d - q$ [rad]")
    ax.legend()


def plot_torque(result: Result, ax: Axes) -> None:
    """Control torque u per joint [N·m]."""
    for i, name in enumerate(_joint_names(result)):
        ax.plot(result.t, result.tau[:, i], lw=0.8, label=f"$u_{i + 1}$ ({name})")
    ax.set(xlabel="time t [s]", ylabel="control torque u [N·m]")
    ax.legend()


def plot_rho(result: Result, ax: Axes) -> None:
    """ρ(t) of the robust term [rad/s²]."""
    ax.plot(result.t, result.signals["rho"], color=OKABE_ITO[2], label="ρ")
    ax.set(xlabel="time t [s]", ylabel="ρ [rad/s²]")
    ax.legend()


def plot_vdot(result: Result, ax: Axes) -> None:
    """V̇(t) of the Lyapunov function V = ξᵀQξ [rad²/s³ in the units of ξᵀQξ per second]."""
    ax.plot(result.t, result.signals["Vdot"], lw=0.8, color=OKABE_ITO[3], label="$\\dot V$")
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set(xlabel="time t [s]", ylabel="$\\dot V$ [1/s]")
    ax.legend()


def plot_phase(result: Result, ax: Axes, Q: Array | None = None) -> None:
    """Phase portrait q̃–q̃̇ per joint with the sliding line z_i = 0 where Q decouples the joints
    (diagonal gains; the analogue of the seed's Figs 3.8–3.9)."""
    n = result.q.shape[1]
    for i, name in enumerate(_joint_names(result)):
        color = OKABE_ITO[i % len(OKABE_ITO)]
        ax.plot(result.e[:, i], result.de[:, i], lw=0.8, color=color, label=name)
        if Q is not None:
            row = Q[n + i]
            others = np.delete(row, [i, n + i])
            if np.allclose(others, 0.0) and row[n + i] != 0:
                span = np.linspace(result.e[:, i].min(), result.e[:, i].max(), 2)
                ax.plot(
                    span,
                    -row[i] / row[n + i] * span,
                    ls="--",
                    color=color,
                    label=f"sliding line $z_{i + 1} = 0$",
                )
    ax.set(
        xlabel="position error $\\tilde q$ [rad]",
        ylabel="velocity error $\\dot{\\tilde q}$ [rad/s]",
    )
    ax.legend()


PLOTS: dict[str, Callable[..., None]] = {
    "error": plot_error,
    "torque": plot_torque,
    "rho": plot_rho,
    "vdot": plot_vdot,
    "phase": plot_phase,
}


def available_plots(result: Result) -> list[str]:
    """The plot kinds this run has data for."""
    kinds = ["error", "torque", "phase"]
    kinds += [k for k, s in (("rho", "rho"), ("vdot", "Vdot")) if s in result.signals]
    return kinds


def figure(
    kind: str, result: Result, *, title: str = "", notes: str = "", Q: Array | None = None
) -> Figure:
    """One plot of a run as a figure with a title (e.g. the seed's caption) and a footnote.

    kind : one of :data:`PLOTS`; Q : the robust law's Lyapunov matrix, for the sliding lines
    of the phase portrait.
    """
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        return _draw(kind, result, title, notes, Q)


def _draw(kind: str, result: Result, title: str, notes: str, Q: Array | None) -> Figure:
    if kind == "torque":
        # The first samples after a large initial error dwarf the chattering: a second panel
        # zooms on the last half second, where the switching (or its absence) is visible.
        fig = Figure(figsize=(8, 6.4), layout="constrained")
        ax, zoom = fig.subplots(2, 1)
        plot_torque(result, ax)
        late = result.t >= result.t[-1] - 0.5
        for i in range(result.tau.shape[1]):
            zoom.plot(result.t[late], result.tau[late, i], lw=0.8)
        zoom.set(xlabel="time t [s]", ylabel="u [N·m]", title="zoom: the last 0.5 s")
        zoom.grid(True, alpha=0.3)
    else:
        fig = Figure(figsize=(8, 4.8), layout="constrained")
        ax = fig.subplots()
        if kind == "phase":
            plot_phase(result, ax, Q)
        else:
            PLOTS[kind](result, ax)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=11)
    if result.diverged:
        ax.text(0.5, 0.5, result.message, transform=ax.transAxes, ha="center", color="red")
    if notes:
        fig.text(0.01, 0.005, notes, fontsize=7, va="bottom", ha="left", wrap=True, color="0.25")
        fig.get_layout_engine().set(rect=(0, 0.09, 1, 0.91))  # type: ignore[call-arg, union-attr]
    return fig


def save_plots(
    result: Result, folder: Path, *, title: str = "", notes: str = "", Q: Array | None = None
) -> list[Path]:
    """Write every available plot of a run as ``<kind>.png`` into ``folder``."""
    paths = []
    for kind in available_plots(result):
        fig = figure(kind, result, title=title, notes=notes, Q=Q)
        path = folder / f"{kind}.png"
        fig.savefig(path, dpi=110)
        paths.append(path)
    return paths
