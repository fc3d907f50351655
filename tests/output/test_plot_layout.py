"""The run plots' fixed layout: whatever the size of the numbers and of the footnote, every
label stays inside the figure and clear of the footnote."""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from robustarm.output.plots.run import figure
from robustarm.output.plots.workers import available_plots
from robustarm.result import Result


def _result(scale: float, n: int = 3) -> Result:
    t = np.linspace(0.0, 10.0, 2001)
    wave = np.sin(np.outer(t, np.arange(1, n + 1)))
    return Result(
        t=t,
        q=wave,
        dq=wave,
        q_ref=2 * wave,
        dq_ref=wave,
        ddq_ref=wave,
        tau=-scale * wave,
        signals={"rho": scale * t, "Vdot": -scale * wave[:, 0]},
        joint_units=("rad", "m", "rad"),
    )


@pytest.mark.parametrize(
    ("scale", "notes"), [(1e-3, ""), (1.0, "parameters " * 90), (7.5e5, "k=1e6, " * 60)]
)
def test_labels_stay_inside_the_figure_and_off_the_footnote(scale: float, notes: str) -> None:
    result = _result(scale)
    for kind in available_plots(result):
        fig = figure(kind, [("", result)], title="a caption", notes=notes)
        renderer = FigureCanvasAgg(fig).get_renderer()
        fig.draw(renderer)
        page = fig.bbox.padded(1.0)  # a pixel of rounding
        footnote = [t.get_window_extent(renderer) for t in fig.texts]
        assert len(footnote) == (1 if notes else 0)
        for ax in fig.axes:
            box = ax.get_tightbbox(renderer)
            assert page.containsx(box.x0) and page.containsx(box.x1), kind
            assert page.containsy(box.y0) and page.containsy(box.y1), kind
            assert not any(box.overlaps(f) for f in footnote), kind
        for f in footnote:
            assert page.containsx(f.x1) and page.containsy(f.y1), kind
