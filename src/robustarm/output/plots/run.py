"""Plots of runs, in one style: SI units on every axis, joint names in legends, colour-blind-safe
colours (Okabe–Ito; colour = joint, line style = run), readable at 100 % on a laptop screen.

Figures are built with matplotlib's object API (no pyplot), so no display or backend choice is
needed and the user's pyplot state is never touched. Every plot takes a list of labelled runs,
so one function draws a single run and a comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from cycler import cycler
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from robustarm.output.plots.layout import add_footnote, fix_layout
from robustarm.result import Result
from robustarm.types import Array

OKABE_ITO = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
LINE_STYLES = ("-", "--", ":", "-.")
# Applied per figure (matplotlib.rc_context), never to the user's global matplotlib settings.
STYLE: dict[str, Any] = {"axes.prop_cycle": cycler(color=OKABE_ITO), "font.size": 10}

DPI = 110
Run = tuple[str, Result]  # (label, result); the label is "" for a lone run


def _series_label(label: str, what: str) -> str:
    return f"{label}: {what}" if label else what


def _units(runs: Sequence[Run], revolute: str, prismatic: str) -> str:
    """The axis unit: ``revolute``, or both where a prismatic joint is plotted too."""
    units = {u for _, result in runs for u in result.joint_units}
    return f"{revolute}; {prismatic} for prismatic joints" if "m" in units else revolute


def _joint(result: Result, i: int) -> str:
    units = result.joint_units
    return f"joint {i + 1}, prismatic" if i < len(units) and units[i] == "m" else f"joint {i + 1}"


def _per_joint(
    ax: Axes, runs: Sequence[Run], values: Callable[[Result], Array], symbol: str, lw: float = 1.2
) -> None:
    for r, (label, result) in enumerate(runs):
        data = values(result)
        for i in range(data.shape[1]):
            ax.plot(
                result.t,
                data[:, i],
                lw=lw,
                color=OKABE_ITO[i % len(OKABE_ITO)],
                ls=LINE_STYLES[r % len(LINE_STYLES)],
                label=_series_label(label, f"${symbol}_{i + 1}$ ({_joint(result, i)})"),
            )


def plot_tracking(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """The joint positions q (solid) against the desired q_d (dashed, the same colour) [rad]:
    what tracking looks like, where the error plot shows only the difference."""
    for r, (label, result) in enumerate(runs):
        for i in range(result.q.shape[1]):
            color = OKABE_ITO[i % len(OKABE_ITO)]
            if r == 0:  # the reference is the same for every run of a comparison
                ax.plot(result.t, result.q_ref[:, i], lw=1.0, ls="--", color=color, alpha=0.7,
                        label=f"$q_{{d,{i + 1}}}$ (desired)")  # fmt: skip
            ax.plot(
                result.t,
                result.q[:, i],
                lw=1.2,
                color=color,
                ls=LINE_STYLES[r % len(LINE_STYLES)] if r else "-",
                label=_series_label(label, f"$q_{i + 1}$ ({_joint(result, i)})"),
            )
    ax.set(xlabel="time t [s]", ylabel=f"joint position q [{_units(runs, 'rad', 'm')}]")


def plot_error(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """Position error q̃ = q_d − q per joint [rad]."""
    _per_joint(ax, runs, lambda r: r.e, "\\tilde q")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set(xlabel="time t [s]", ylabel=f"position error $q_d - q$ [{_units(runs, 'rad', 'm')}]")


def plot_torque(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """Control torque u per joint [N·m]: the applied torque, and faintly behind it the
    controller's command where the run logged one (actuator limits or a delay changed it)."""
    for r, (label, result) in enumerate(runs):
        command = result.signals.get("tau_command")
        for i in range(0 if command is None else command.shape[1]):
            assert command is not None
            ax.plot(
                result.t,
                command[:, i],
                lw=0.6,
                alpha=0.45,
                color=OKABE_ITO[i % len(OKABE_ITO)],
                ls=LINE_STYLES[(r + 2) % len(LINE_STYLES)],
                label=_series_label(label, f"commanded $u_{i + 1}$"),
            )
    _per_joint(ax, runs, lambda r: r.tau, "u", lw=0.8)
    ax.set(xlabel="time t [s]", ylabel=f"control torque u [{_units(runs, 'N·m', 'N')}]")


def plot_rho(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """ρ(t) of the robust term [rad/s²]."""
    for r, (label, result) in enumerate(runs):
        if "rho" in result.signals:
            ax.plot(
                result.t,
                result.signals["rho"],
                color=OKABE_ITO[2],
                ls=LINE_STYLES[r % len(LINE_STYLES)],
                label=_series_label(label, "ρ"),
            )
    ax.set(xlabel="time t [s]", ylabel="ρ [rad/s²]")


def plot_vdot(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """V̇(t) of the Lyapunov function V = ξᵀQξ [1/s in the units of V]."""
    for r, (label, result) in enumerate(runs):
        if "Vdot" in result.signals:
            ax.plot(
                result.t,
                result.signals["Vdot"],
                lw=0.8,
                color=OKABE_ITO[3],
                ls=LINE_STYLES[r % len(LINE_STYLES)],
                label=_series_label(label, "$\\dot V$"),
            )
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.set(xlabel="time t [s]", ylabel="$\\dot V$ [1/s]")


def plot_gains(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """The diagonal PD+ gains K_p,ii [N·m/rad] (solid) and K_d,ii [N·m·s/rad] (dashed)."""
    for label, result in runs:
        if "Kp" not in result.signals:
            continue
        for key, ls in (("Kp", "-"), ("Kd", "--")):
            diag = np.diagonal(result.signals[key], axis1=-2, axis2=-1)
            for i in range(diag.shape[1]):
                sub = "p" if key == "Kp" else "d"
                ax.plot(
                    result.t,
                    diag[:, i],
                    ls=ls,
                    color=OKABE_ITO[i % len(OKABE_ITO)],
                    label=_series_label(label, f"$K_{{{sub},{i + 1}{i + 1}}}$ (joint {i + 1})"),
                )
    ax.set(xlabel="time t [s]", ylabel="gain [N·m/rad], [N·m·s/rad]", yscale="log")


def plot_phase(ax: Axes, runs: Sequence[Run], Q: Array | None = None) -> None:
    """Phase portrait q̃–q̃̇ per joint with the sliding line z_i = 0 where Q decouples the joints
    (diagonal gains; the analogue of the seed's Figs 3.8–3.9)."""
    for r, (label, result) in enumerate(runs):
        n = result.q.shape[1]
        for i in range(n):
            color = OKABE_ITO[i % len(OKABE_ITO)]
            ax.plot(
                result.e[:, i],
                result.de[:, i],
                lw=0.8,
                color=color,
                ls=LINE_STYLES[r % len(LINE_STYLES)],
                label=_series_label(label, f"joint {i + 1}"),
            )
            if Q is None:
                continue
            row = Q[n + i]
            if np.allclose(np.delete(row, [i, n + i]), 0.0) and row[n + i] != 0:
                span = np.linspace(result.e[:, i].min(), result.e[:, i].max(), 2)
                ax.plot(
                    span,
                    -row[i] / row[n + i] * span,
                    ls="--",
                    color=color,
                    label=f"sliding line $z_{i + 1} = 0$",
                )
    ax.set(
        xlabel=f"position error $\\tilde q$ [{_units(runs, 'rad', 'm')}]",
        ylabel=f"velocity error $\\dot{{\\tilde q}}$ [{_units(runs, 'rad/s', 'm/s')}]",
    )


PLOTS: dict[str, Callable[[Axes, Sequence[Run], Array | None], None]] = {
    "tracking": plot_tracking,
    "error": plot_error,
    "torque": plot_torque,
    "rho": plot_rho,
    "vdot": plot_vdot,
    "gains": plot_gains,
    "phase": plot_phase,
}


def figure(
    kind: str, runs: Sequence[Run], *, title: str = "", notes: str = "", Q: Array | None = None
) -> Figure:
    """One plot of one or more runs, with a title (e.g. the seed's caption) and a footnote.

    kind : one of :data:`PLOTS`; Q : the robust law's Lyapunov matrix, for the sliding lines
    of the phase portrait.
    """
    if kind not in PLOTS:
        raise ValueError(f"plot {kind!r}: expected one of {', '.join(PLOTS)}")
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        return _draw(kind, runs, title, notes, Q)


def _draw(kind: str, runs: Sequence[Run], title: str, notes: str, Q: Array | None) -> Figure:
    if kind == "torque":
        # The first samples after a large initial error dwarf the chattering: a second panel
        # zooms on the last half second, where the switching (or its absence) is visible.
        fig = Figure(figsize=(8, 6.4))
        ax, zoom = fig.subplots(2, 1)
        plot_torque(ax, runs)
        late = [(label, _tail(result, 0.5)) for label, result in runs]
        plot_torque(zoom, late)
        zoom.set(title="zoom: the last 0.5 s")
        zoom.grid(True, alpha=0.3)
        panels = [ax, zoom]
    else:
        fig = Figure(figsize=(8, 4.8))
        ax = fig.subplots()
        PLOTS[kind](ax, runs, Q)
        panels = [ax]
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title, fontsize=11)
    diverged = [f"{label or 'run'}: {r.message}" for label, r in runs if r.diverged]
    if diverged:
        ax.text(0.5, 0.5, "\n".join(diverged), transform=ax.transAxes, ha="center", color="red")
    fix_layout(fig, panels, title=bool(title), note_lines=add_footnote(fig, notes))
    return fig


def _tail(result: Result, seconds: float) -> Result:
    """The run restricted to its last ``seconds`` (for zoomed panels)."""
    keep = result.t >= result.t[-1] - seconds
    return Result(
        t=result.t[keep],
        q=result.q[keep],
        dq=result.dq[keep],
        q_ref=result.q_ref[keep],
        dq_ref=result.dq_ref[keep],
        ddq_ref=result.ddq_ref[keep],
        tau=result.tau[keep],
        signals={key: value[keep] for key, value in result.signals.items()},
        joint_units=result.joint_units,
    )


def save_plot(
    kind: str,
    result: Result,
    path: Path,
    *,
    title: str = "",
    notes: str = "",
    Q: Array | None = None,
) -> None:
    """Draw one plot of a run into the PNG file ``path``."""
    fig = figure(kind, [("", result)], title=title, notes=notes, Q=Q)
    # zlib level 1: these mostly white images compress nearly as well, in a third of the time
    fig.savefig(path, dpi=DPI, pil_kwargs={"compress_level": 1})
