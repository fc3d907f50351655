"""``summary(folder)``: a campaign's statistics per grid point, its plots, and its worst run.

The statistics are :mod:`robustarm.workflows.campaign.statistics`'; the figures
:mod:`robustarm.workflows.campaign.plots`'; here the worst run is re-simulated with its full series
(worst_error.png and worst_run/).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa  # type: ignore[import-untyped]

from robustarm.output.folders import MARKER, atomic_folder, write_marker
from robustarm.output.plots.workers import plotting
from robustarm.workflows.campaign import storage
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.sampling import run_spec
from robustarm.workflows.campaign.statistics import (
    PointStats,
    column,
    format_stats,
    late_errors,
    point_stats,
)
from robustarm.workflows.run import describe, run_experiment, write_run


def _worst(out: Path, table: pa.Table, campaign: Campaign, errors: np.ndarray) -> list[Path]:
    """Re-simulate the run with the largest late error (a diverged one first)."""
    runs = column(table, "run").astype(int)
    worst = int(runs[int(np.argmax(np.where(np.isnan(errors), -np.inf, errors)))])
    spec = run_spec(campaign, worst)
    experiment, result = run_experiment(spec.config)
    title = f"{campaign.name}: worst run {worst} ({spec.point.label}, sample {spec.sample})"
    sampled = ", ".join(f"{k} = {v:.4g}" for k, v in spec.sampled)
    notes = (f"sampled: {sampled}; " if sampled else "") + describe(experiment)
    with atomic_folder(out / "worst_run", kind="run") as folder, plotting() as plotter:
        write_run(folder, experiment, result, title=title, plotter=plotter)
    path = out / "worst_error.png"
    from robustarm.output.plots.run import figure
    from robustarm.workflows.campaign.plots import DPI

    figure("error", [("worst", result)], title=title, notes=notes).savefig(path, dpi=DPI)
    return [path, out / "worst_run"]


@dataclass(frozen=True)
class CampaignSummary:
    """The text table, the statistics and the files written (summary/ in the folder)."""

    text: str
    stats: tuple[PointStats, ...]
    files: tuple[Path, ...]

    def _repr_html_(self) -> str:
        """In a notebook: the table per grid point and the summary's plots, inline."""
        import html

        from robustarm import display

        images = [
            display.png_tag(path.read_bytes(), path.stem)
            for path in self.files
            if path.suffix == ".png" and path.is_file()
        ]
        first, _, rest = self.text.partition("\n")
        return display.card(first, f"<pre>{html.escape(rest)}</pre>", *images)


def _adopt_unmarked(summary: Path) -> None:
    """A summary/ written before output folders carried markers holds only what the summary
    writes (summary.txt, PNGs, worst_run/): mark those as robustarm's, so that a new summary
    replaces them instead of refusing the folder. Anything else there leaves it foreign."""
    if not summary.is_dir() or (summary / MARKER).exists():
        return
    names = [p.relative_to(summary).as_posix() for p in summary.rglob("*") if p.is_file()]
    ours = all(
        n == "summary.txt" or (n.endswith(".png") and "/" not in n) or n.startswith("worst_run/")
        for n in names
    )
    if names and ours:
        write_marker(summary, names, "campaign summary")


def summarize(
    folder: Path, *, tolerance: float | None = None, resimulate_worst: bool = True
) -> CampaignSummary:
    """Statistics and plots of the campaign in ``folder``, into ``folder/summary``.

    tolerance [rad] : default the campaign's; resimulate_worst : re-run the worst run and
    write its full series and plots (one run's time).
    """
    from robustarm.workflows.campaign.plots import write_plots  # matplotlib only when plotting

    folder = Path(folder)
    campaign = storage.read_campaign(folder)
    tol = campaign.tolerance if tolerance is None else tolerance
    table = storage.read_results(folder)
    stats = point_stats(table, campaign, tol)
    done = table.num_rows
    text = (
        f"campaign {campaign.name}: {done} of {campaign.n_runs} runs "
        f"({len(campaign.points)} grid points × {campaign.samples} samples); "
        f"late error = max over joints of the late-window RMS error, success: ≤ {tol:g} rad\n"
        + format_stats(stats, tol)
    )
    final = folder / "summary"
    _adopt_unmarked(final)
    # Whole or not there: a full disk or a Ctrl-C leaves the previous summary as it was.
    with atomic_folder(final, kind="campaign summary") as out:
        (out / "summary.txt").write_text(text + "\n", encoding="utf-8")
        written = [out / "summary.txt"]
        if done:
            written += write_plots(out, table, campaign, tol)
            if resimulate_worst:
                written += _worst(out, table, campaign, late_errors(table))
    files = [final / path.relative_to(out) for path in written]
    return CampaignSummary(text, tuple(stats), tuple(files))


def summary(folder: Path, *, tolerance: float | None = None) -> CampaignSummary:
    """:func:`summarize`, printing the table."""
    result = summarize(folder, tolerance=tolerance)
    print(result.text)
    return result
