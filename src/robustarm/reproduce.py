"""``robustarm reproduce``: the seed's figures, one folder each, and a table of their metrics."""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from robustarm.build import Experiment
from robustarm.config import load_experiment
from robustarm.experiments import FIGURES, bundled_experiments
from robustarm.plots import figure
from robustarm.result import Result
from robustarm.runs import atomic_folder, describe, lyapunov_of, run_experiment, write_run


@contextlib.contextmanager
def progress_bar(label: str) -> Iterator[Callable[[int, int], None]]:
    """A tqdm bar over simulated samples (shown on terminals only), as a progress callback."""
    with tqdm(desc=label, unit="sample", unit_scale=True, disable=None, leave=False) as bar:

        def update(done: int, total: int) -> None:
            bar.total = total
            bar.update(done - bar.n)

        yield update


def reproduce(names: Sequence[str], out: Path) -> list[dict[str, Any]]:
    """Make the named figures under ``out``; each experiment is simulated once and shared."""
    runs: dict[str, tuple[Experiment, Result]] = {}
    rows = []
    for name in tqdm(names, desc="figures", unit="figure", disable=None):
        fig_spec = FIGURES[name]
        if fig_spec.experiment not in runs:
            config = load_experiment(bundled_experiments()[fig_spec.experiment])
            with progress_bar(fig_spec.experiment) as progress:
                runs[fig_spec.experiment] = run_experiment(config, progress=progress)
        experiment, result = runs[fig_spec.experiment]
        with atomic_folder(out / name) as folder:
            notes = describe(experiment) + ". " + experiment.config.notes
            fig = figure(
                fig_spec.plot,
                result,
                title=fig_spec.caption,
                notes=notes,
                Q=lyapunov_of(experiment),
            )
            fig.savefig(folder / f"{name}.png", dpi=110)
            (folder / "NOTES.md").write_text(
                f"# {fig_spec.caption}\n\nMade by `robustarm reproduce {name}` from the bundled "
                f"experiment `{fig_spec.experiment}` (its resolved file is "
                f"`{fig_spec.experiment}/config.toml`).\n\n{experiment.config.notes}\n\n"
                f"Parameters: {describe(experiment)}.\n",
                encoding="utf-8",
            )
            run_folder = folder / fig_spec.experiment
            run_folder.mkdir()
            write_run(run_folder, experiment, result, title=fig_spec.caption)
        rows.append({"figure": name, "experiment": fig_spec.experiment, **result.metrics()})
    return rows


def metrics_table(rows: list[dict[str, Any]]) -> str:
    """A plain-text table: late-window RMS and max error per joint, peak torque, chattering."""

    def joints(values: Any, fmt: str) -> str:
        return " ".join(format(v, fmt) for v in np.atleast_1d(values))

    header = (
        f"{'figure':8s} {'experiment':28s} {'late RMS e [rad]':>18s} "
        f"{'late max |e| [rad]':>19s} {'max |u| [N·m]':>16s} {'TV(u) [N·m]':>20s} "
        f"{'rho_final':>9s}"
    )
    lines = [header, "-" * len(header)]
    for row in rows:
        rho = f"{row['rho_final']:9.4g}" if "rho_final" in row else f"{'-':>9s}"
        flag = "  DIVERGED" if row["diverged"] else ""
        lines.append(
            f"{row['figure']:8s} {row['experiment']:28s} "
            f"{joints(row['late_rms_error'], '8.2e'):>18s} "
            f"{joints(row['late_max_error'], '8.2e'):>19s} "
            f"{joints(row['max_torque'], '7.1f'):>16s} "
            f"{joints(row['torque_total_variation'], '9.3g'):>20s} {rho}{flag}"
        )
    return "\n".join(lines)
