"""Summary plots of a campaign, in robustarm's style (:mod:`robustarm.output.plots.run`: Okabe–Ito
colours, matplotlib's object API, no pyplot).

late_error.png : the late-error distribution per grid point (box plots, log scale);
success_vs_uncertainty.png : the success rate against the swept scale of a distribution, or
against the sampled uncertainty level in bins (from 10 samples per point);
heatmap_<variant>.png : the median late error where a variant's points vary in exactly two
axes. The worst run's re-simulation is :mod:`robustarm.workflows.campaign.summary`'s.
"""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import matplotlib
import numpy as np
import pyarrow as pa  # type: ignore[import-untyped]
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from robustarm.output.plots.run import LINE_STYLES, OKABE_ITO, STYLE
from robustarm.workflows.campaign.grid import DISTRIBUTION_AXIS
from robustarm.workflows.campaign.resolved import Campaign, Cell
from robustarm.workflows.campaign.statistics import column, late_errors, point_stats, run_levels

DPI = 110
# Binning runs by their sampled level needs a few runs per bin to say anything: with fewer
# samples per point the plot is noise, and is not drawn.
MIN_SAMPLES_TO_BIN = 10


def _cell_text(cell: Cell) -> str:
    return f"{cell:g}" if isinstance(cell, float) else str(cell)


def late_error_figure(groups: list[tuple[str, np.ndarray]], tolerance: float, title: str) -> Figure:
    """Box plots of each grid point's late errors (label, errors (B,) [rad]; inf = diverged)."""
    fig = Figure(figsize=(max(6.0, 0.9 * len(groups) + 2), 4.8), layout="constrained")
    ax = fig.subplots()
    finite = [e[np.isfinite(e)] for _, e in groups]
    positions = [i for i, e in enumerate(finite) if e.size]
    if positions:
        ax.boxplot(
            [finite[i] for i in positions],
            positions=positions,
            widths=0.6,
            patch_artist=True,
            boxprops={"facecolor": OKABE_ITO[5], "alpha": 0.6},
            medianprops={"color": OKABE_ITO[1]},
            flierprops={"marker": ".", "markeredgecolor": "0.3"},
        )
    for i, (_, e) in enumerate(groups):
        lost = int((~np.isfinite(e)).sum())
        if lost:
            ax.annotate(
                f"{lost} diverged",
                (i, 1.0),
                xycoords=("data", "axes fraction"),
                ha="center",
                va="top",
                color=OKABE_ITO[1],
                fontsize=8,
            )
    ax.axhline(tolerance, color="0.3", ls="--", lw=1, label=f"tolerance {tolerance:g} rad")
    ax.set_xticks(range(len(groups)), [label for label, _ in groups], rotation=30, ha="right")
    ax.set(yscale="log", ylabel="late RMS error, worst joint [rad]", title=title)
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    return fig


def success_figure(
    lines: list[tuple[str, np.ndarray, np.ndarray]], xlabel: str, title: str
) -> Figure:
    """Success rate [%] against an uncertainty level: (label, x (k,), success fraction (k,))."""
    fig = Figure(figsize=(8, 4.8), layout="constrained")
    ax = fig.subplots()
    for i, (label, x, y) in enumerate(lines):
        ax.plot(
            x,
            100 * y,
            marker="o",
            color=OKABE_ITO[i % len(OKABE_ITO)],
            ls=LINE_STYLES[(i // len(OKABE_ITO)) % len(LINE_STYLES)],
            label=label,
        )
    ax.set(xlabel=xlabel, ylabel="success rate [%]", ylim=(-5, 105), title=title)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return fig


def heatmap_figure(
    xs: list[str],
    ys: list[str],
    median: np.ndarray,
    success: np.ndarray,
    names: tuple[str, str],
    title: str,
) -> Figure:
    """Median late error (colour, log) and success rate per cell : (len(ys), len(xs))."""
    fig = Figure(figsize=(1.4 * len(xs) + 3, 1.0 * len(ys) + 2), layout="constrained")
    ax = fig.subplots()
    shown = np.where(np.isfinite(median), median, np.nan)
    image = ax.imshow(shown, cmap="cividis", origin="lower", aspect="auto", norm=LogNorm())
    fig.colorbar(image, ax=ax, label="median late error [rad]")
    for r in range(len(ys)):
        for c in range(len(xs)):
            text = "diverged" if np.isinf(median[r, c]) else f"{median[r, c]:.2e}"
            if not np.isnan(success[r, c]):
                text += f"\n{100 * success[r, c]:.0f} % ok"
            ax.text(
                c,
                r,
                text,
                ha="center",
                va="center",
                fontsize=8,
                color=OKABE_ITO[7],
                bbox={"facecolor": "white", "alpha": 0.6, "lw": 0},
            )
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set(xlabel=names[0], ylabel=names[1], title=title)
    return fig


def _swept_scale_lines(
    campaign: Campaign, success: dict[int, float]
) -> tuple[list[tuple[str, np.ndarray, np.ndarray]], str] | None:
    """One line per combination of the other axes, along a swept distribution field."""
    axis = next((a for a in campaign.axes if a.startswith(DISTRIBUTION_AXIS)), None)
    if axis is None:
        return None
    groups: dict[str, list[tuple[float, float]]] = defaultdict(list)
    for p in campaign.points:
        x = dict(p.columns)[axis]
        if not isinstance(x, float):
            continue
        others = [p.variant] + [
            f"{k.rsplit('.', 1)[-1]}={_cell_text(v)}"
            for k, v in p.columns
            if k != axis and v is not None
        ]
        groups[", ".join(o for o in others if o) or "all"].append((x, success[p.index]))
    lines = []
    for label, pairs in groups.items():
        pairs.sort()
        lines.append((label, np.array([x for x, _ in pairs]), np.array([y for _, y in pairs])))
    return lines, axis


def _binned_lines(
    table: pa.Table, campaign: Campaign, ok: np.ndarray
) -> tuple[list[tuple[str, np.ndarray, np.ndarray]], str] | None:
    """Success rate per grid point in bins of each run's sampled uncertainty level."""
    levels = run_levels(table, campaign)
    if levels is None or campaign.samples < MIN_SAMPLES_TO_BIN:
        return None
    x = levels.values
    finite = np.isfinite(x)
    if not finite.any() or np.nanmin(x) == np.nanmax(x):
        return None
    bins = int(np.clip(campaign.samples // 5, 2, 10))
    edges = np.linspace(np.nanmin(x), np.nanmax(x), bins + 1)
    which = np.clip(np.digitize(x, edges[1:-1]), 0, bins - 1)
    centres = (edges[:-1] + edges[1:]) / 2
    points = column(table, "point")
    lines = []
    for p in campaign.points:
        mine = (points == p.index) & finite
        rates = np.array(
            [
                ok[mine & (which == b)].mean() if (mine & (which == b)).any() else np.nan
                for b in range(bins)
            ]
        )
        lines.append((p.label, centres, rates))
    return lines, f"{levels.label}, {bins} bins"


def _heatmaps(
    campaign: Campaign, medians: dict[int, float], success: dict[int, float]
) -> list[tuple[str, Figure]]:
    out = []
    by_variant: dict[str, list[int]] = defaultdict(list)
    for p in campaign.points:
        by_variant[p.variant].append(p.index)
    for variant, indices in by_variant.items():
        pts = [campaign.points[i] for i in indices]
        varying = [
            a
            for a in campaign.axes
            if len({dict(p.columns)[a] for p in pts if dict(p.columns)[a] is not None}) > 1
        ]
        if len(varying) != 2:
            continue
        x_axis, y_axis = varying
        xs = list(dict.fromkeys(dict(p.columns)[x_axis] for p in pts))
        ys = list(dict.fromkeys(dict(p.columns)[y_axis] for p in pts))
        median = np.full((len(ys), len(xs)), np.nan)
        rate = np.full((len(ys), len(xs)), np.nan)
        for p in pts:
            cells = dict(p.columns)
            r, c = ys.index(cells[y_axis]), xs.index(cells[x_axis])
            median[r, c], rate[r, c] = medians[p.index], success[p.index]
        title = f"{campaign.name}{': ' + variant if variant else ''} — median late error"
        fig = heatmap_figure(
            [_cell_text(v) for v in xs],
            [_cell_text(v) for v in ys],
            median,
            rate,
            (x_axis, y_axis),
            title,
        )
        out.append((variant or "grid", fig))
    return out


def write_plots(out: Path, table: pa.Table, campaign: Campaign, tolerance: float) -> list[Path]:
    """Write every summary plot that the campaign has data for into ``out``."""
    stats = point_stats(table, campaign, tolerance)
    errors = late_errors(table)
    points = column(table, "point")
    success = {s.point: s.success for s in stats}
    medians = {s.point: s.median for s in stats}
    figures: list[tuple[str, Figure]] = []
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        groups = [(p.label, errors[points == p.index]) for p in campaign.points]
        figures.append(
            ("late_error", late_error_figure(groups, tolerance, f"{campaign.name}: late error"))
        )
        lines = _swept_scale_lines(campaign, success) or _binned_lines(
            table, campaign, errors <= tolerance
        )
        if lines is not None:
            title = f"{campaign.name}: runs within {tolerance:g} rad"
            figures.append(("success_vs_uncertainty", success_figure(lines[0], lines[1], title)))
        figures += [(f"heatmap_{name}", fig) for name, fig in _heatmaps(campaign, medians, success)]
        paths = []
        for name, fig in figures:
            path = out / f"{name}.png"
            fig.savefig(path, dpi=DPI)
            paths.append(path)
    return paths
