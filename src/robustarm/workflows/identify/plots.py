"""Measured against predicted torque on the held-out data, one panel per joint."""

from __future__ import annotations

from pathlib import Path

import matplotlib
from matplotlib.figure import Figure

from robustarm.output.plots.layout import fix_layout
from robustarm.output.plots.run import STYLE
from robustarm.types import Array


def save_validation_plot(
    path: Path, t: Array, measured: Array, predictions: dict[str, Array], units: tuple[str, ...]
) -> None:
    """``path``: τ measured (grey) and each prediction per joint over the held-out time."""
    n = measured.shape[1]
    with matplotlib.rc_context(STYLE):  # type: ignore[arg-type]
        fig = Figure(figsize=(8, 1.9 * n + 0.6))
        axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
        for i, ax in enumerate(axes):
            ax.plot(t, measured[:, i], color="0.6", lw=1.2, label="measured")
            for label, tau in predictions.items():
                ax.plot(t, tau[:, i], lw=0.9, label=label)
            unit = "N" if units[i] == "m" else "N·m"
            ax.set_ylabel(f"τ{i + 1} [{unit}]")
            ax.grid(alpha=0.3)
        axes[0].legend(loc="upper right", fontsize=8, ncol=len(predictions) + 1)
        axes[-1].set_xlabel("t [s] (held-out data)")
        axes[0].set_title("Held-out torque: measured and predicted", fontsize=11)
        # A fixed layout: constrained layout measured every text in a draw of its own (1 of
        # the 2 s this plot took for the Gen3's 7 panels)
        fix_layout(fig, list(axes), title=True, note_lines=0, shared_x=True)
        fig.savefig(path, dpi=110)
