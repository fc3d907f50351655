"""Overlay plots of many runs (``robustarm compare``): one panel per joint, one line per run.

The single-run plots (:mod:`robustarm.output.plots.run`) give each joint a colour and each run a
line
style, which reads well for two or three runs. A comparison of ten controllers needs the other
way round: colour (and, past eight runs, line style) = run, one panel per joint, one legend
entry per run beside the panels, and the runs' descriptions in the comparison's Markdown file
instead of a footnote. The error is drawn as |q̃| on a log scale, where errors that differ by
orders of magnitude — the point of comparing controllers — stay readable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from robustarm.output.plots.run import LINE_STYLES, OKABE_ITO, STYLE, Run, _units
from robustarm.result import Result
from robustarm.types import Array

COMPARE_PLOTS = ("error", "torque", "rho")
# The floor of the log-scale error axis [rad]: below an encoder count, |q̃| is noise.
ERROR_FLOOR = 1e-6


def _style(r: int) -> dict[str, object]:
    return {"color": OKABE_ITO[r % len(OKABE_ITO)], "ls": LINE_STYLES[r // len(OKABE_ITO) % 4]}


def _panels(
    runs: Sequence[Run],
    values: Callable[[Result], Array | None],
    ylabel: str,
    *,
    log: bool = False,
    title: str = "",
) -> Figure:
    """One panel per column of ``values(result)`` (T, m); runs without the series are left out."""
    shown = [(r, label, result, values(result)) for r, (label, result) in enumerate(runs)]
    shown = [s for s in shown if s[3] is not None]
    columns = max((data.shape[1] for *_, data in shown if data is not None), default=1)
    fig = Figure(figsize=(9, 1.2 + 2.4 * columns), layout="constrained")
    axes = np.atleast_1d(fig.subplots(columns, 1, sharex=True, squeeze=False)[:, 0])
    for r, label, result, data in shown:
        assert data is not None
        for i in range(data.shape[1]):
            y = np.maximum(np.abs(data[:, i]), ERROR_FLOOR) if log else data[:, i]
            axes[i].plot(result.t, y, lw=0.9, label=label if i == 0 else None, **_style(r))
    for i, ax in enumerate(axes):
        if log:
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
        ax.set_ylabel(ylabel if columns == 1 else f"joint {i + 1}: {ylabel}")
    axes[-1].set_xlabel("time t [s]")
    if title:
        fig.suptitle(title, fontsize=11)
    fig.legend(loc="outside right upper", fontsize=8)
    return fig


def comparison_figure(kind: str, runs: Sequence[Run], *, title: str = "") -> Figure:
    """The ``kind`` (one of :data:`COMPARE_PLOTS`) overlay of ``runs`` : (label, result)."""
    if kind not in COMPARE_PLOTS:
        raise ValueError(f"plot {kind!r}: expected one of {', '.join(COMPARE_PLOTS)}")
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        if kind == "error":
            unit = _units(runs, "rad", "m")
            return _panels(runs, lambda r: r.e, f"|q_d − q| [{unit}]", log=True, title=title)
        if kind == "torque":
            unit = _units(runs, "N·m", "N")
            return _panels(runs, lambda r: r.tau, f"applied torque u [{unit}]", title=title)

        def rho(result: Result) -> Array | None:
            value = result.signals.get("rho")
            return None if value is None else np.asarray(value).reshape(-1, 1)

        return _panels(runs, rho, "ρ [rad/s²]", title=title)
