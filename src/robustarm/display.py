"""How results show themselves in a notebook (``_repr_html_``): a metrics table and a plot.

:class:`~robustarm.result.Result`, :class:`~robustarm.fast.batch.BatchResult` and a campaign's
:class:`~robustarm.workflows.campaign.summary.CampaignSummary` build their HTML from these
pieces, so the three look alike. The plot is a PNG embedded as base64 (no file, no network);
matplotlib is imported only when a notebook asks for the HTML.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from robustarm.types import Array

DPI = 72  # inline figures: small enough that a notebook of them stays light


def _format(value: Any) -> str:
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, str):
        return html.escape(value) or "–"
    array = np.atleast_1d(np.asarray(value, dtype=float))
    return ", ".join("–" if np.isnan(v) else f"{v:.3g}" for v in array.ravel())


def metrics_table(rows: Mapping[str, Any], *, header: Sequence[str] = ("metric", "value")) -> str:
    """An HTML table of name → value (a number, a per-joint array, a flag or a string)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join(
        f"<tr><td>{html.escape(name)}</td><td>{_format(value)}</td></tr>"
        for name, value in rows.items()
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def png_tag(data: bytes, alt: str) -> str:
    """An <img> with the PNG inline."""
    encoded = base64.b64encode(data).decode("ascii")
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{encoded}"/>'


def error_plot(t: Array, errors: Array, *, title: str, units: Sequence[str] = ()) -> str:
    """q̃ = q_d − q against t, one panel per joint; errors (T, n), or (R, T, n) for R runs."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure  # not pyplot: nothing is shown twice in Jupyter

    e = np.asarray(errors, dtype=float)
    runs = e if e.ndim == 3 else e[None]
    n = runs.shape[-1]
    fig = Figure(figsize=(6.0, 1.6 + 1.1 * n))
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    alpha = 1.0 if runs.shape[0] == 1 else max(0.15, 1.0 / np.sqrt(runs.shape[0]))
    for i, ax in enumerate(axes):
        for run in runs:
            ax.plot(t, run[:, i], lw=0.8, alpha=alpha, color="C0")
        unit = units[i] if i < len(units) else "rad"
        ax.set_ylabel(f"q̃{i + 1} [{unit}]")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title, fontsize=10)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return png_tag(buffer.getvalue(), title)


def histogram(values: Array, *, title: str, unit: str) -> str:
    """A histogram of one number per run (NaN, a diverged run's, left out)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.figure import Figure

    finite = np.asarray(values, dtype=float)
    finite = finite[np.isfinite(finite)]
    fig = Figure(figsize=(5.0, 3.0))
    ax = fig.subplots()
    ax.hist(finite, bins=min(30, max(5, finite.size // 5)), color="C0")
    ax.set_xlabel(f"[{unit}]")
    ax.set_ylabel("runs")
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return png_tag(buffer.getvalue(), title)


def card(title: str, *parts: str) -> str:
    """The parts side by side under a title."""
    cells = "".join(f'<div style="margin-right:1.5em">{p}</div>' for p in parts)
    return (
        f"<div><strong>{html.escape(title)}</strong>"
        f'<div style="display:flex;flex-wrap:wrap;align-items:flex-start">{cells}</div></div>'
    )
