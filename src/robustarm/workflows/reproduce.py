"""``robustarm reproduce``: the seed's figures, one folder each, and a table of their metrics."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from robustarm.config import load_experiment
from robustarm.config.builders import Experiment
from robustarm.experiments import FIGURES, bundled_experiments
from robustarm.metrics import SETTLING_TOLERANCE
from robustarm.output.folders import atomic_folder, prepare_output_root
from robustarm.output.plots.run import figure
from robustarm.output.plots.workers import plotting
from robustarm.output.progress import bar, progress_bar
from robustarm.output.report import write_index, write_report
from robustarm.result import Result
from robustarm.workflows.run import describe, lyapunov_of, run_experiment, write_run

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _simulate_once(
    name: str, runs: dict[str, tuple[Experiment, Result]]
) -> tuple[Experiment, Result]:
    if name not in runs:
        config = load_experiment(bundled_experiments()[name])
        with progress_bar(name) as progress:
            runs[name] = run_experiment(config, progress=progress)
    return runs[name]


Made = list[tuple[str, Experiment, Result]]  # (label, experiment, result) per run of a figure


def draw_figure(
    name: str, runs: dict[str, tuple[Experiment, Result]] | None = None
) -> tuple[Figure, Made]:
    """The seed's figure ``name`` (``robustarm reproduce --list``) as robustarm draws it, and the
    runs behind it; ``runs`` caches simulated experiments between figures. The documentation
    site draws its figures with this too."""
    runs = {} if runs is None else runs
    spec = FIGURES[name]
    made = [(label, *_simulate_once(experiment, runs)) for label, experiment in spec.runs]
    notes = " | ".join(
        (f"{label}: " if label else "") + describe(experiment) for label, experiment, _ in made
    )
    Q = next((lyapunov_of(e) for _, e, _ in made if lyapunov_of(e) is not None), None)
    fig = figure(
        spec.plot,
        [(label, result) for label, _, result in made],
        title=spec.caption,
        notes=notes,
        Q=Q,
    )
    return fig, made


def reproduce(names: Sequence[str], out: Path, *, force: bool = False) -> list[dict[str, Any]]:
    """Make the named figures under ``out``; each experiment is simulated once and shared."""
    prepare_output_root(
        out, kind="reproduce", force=force
    )  # refuses a foreign folder before anything is simulated
    runs: dict[str, tuple[Experiment, Result]] = {}
    rows = []
    with plotting() as plotter, bar(total=len(names), desc="figures", unit="figure") as figures:
        for name in names:
            rows += _make_figure(name, runs, out, force=force, plotter=plotter)
            figures.update()
    for name in names:  # reports last: each sees its finished folder, the index all of them
        write_report(out / name, force=force)
    write_index(out, force=force)
    return rows


def _make_figure(
    name: str,
    runs: dict[str, tuple[Experiment, Result]],
    out: Path,
    *,
    force: bool,
    plotter: ProcessPoolExecutor | None,
) -> list[dict[str, Any]]:
    """One figure's folder: the figure, a run folder per experiment, NOTES.md; its rows."""
    rows = []
    spec = FIGURES[name]
    fig, made = draw_figure(name, runs)
    with atomic_folder(out / name, kind="reproduce", force=force) as folder:
        fig.savefig(folder / f"{name}.png", dpi=110)
        lines = [f"# {spec.caption}", "", f"Made by `robustarm reproduce {name}`."]
        for label, experiment, result in made:
            run_folder = folder / experiment.config.name
            run_folder.mkdir()
            write_run(run_folder, experiment, result, title=spec.caption, plotter=plotter)
            lines += [
                "",
                f"## {label or experiment.config.name}",
                "",
                f"Bundled experiment `{experiment.config.name}` (resolved file: "
                f"`{experiment.config.name}/config.toml`). {experiment.config.notes}",
                "",
                f"Parameters: {describe(experiment)}.",
            ]
            rows.append({"figure": name, "experiment": experiment.config.name, **result.metrics()})
        if len(made) > 1:
            table = comparison_table([(label, result) for label, _, result in made])
            (folder / "comparison.md").write_text(table + "\n", encoding="utf-8")
            lines += ["", "## Comparison", "", table]
        (folder / "NOTES.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return rows


def comparison_table(runs: Sequence[tuple[str, Result]]) -> str:
    """A Markdown table comparing runs: settling time, late errors, peak torque, chattering."""

    def per_joint(values: Any, fmt: str) -> str:
        return ", ".join(format(v, fmt) for v in np.atleast_1d(values))

    header = (
        f"| run | settling time into ±{SETTLING_TOLERANCE:g} rad [s] | late RMS e [rad] | "
        "late max \\|e\\| [rad] | max \\|u\\| [N·m] | TV(u) [N·m] | effort ∫‖u‖²dt [N²·m²·s] "
        "| ρ final |"
    )
    lines = [header, "|---|---|---|---|---|---|---|---|"]
    for label, result in runs:
        m = result.metrics()
        settle = "never" if np.isnan(m["settling_time"]) else f"{m['settling_time']:.3f}"
        rho = f"{m['rho_final']:.4g}" if "rho_final" in m else "–"
        lines.append(
            f"| {label} | {settle} | {per_joint(m['late_rms_error'], '.2e')} | "
            f"{per_joint(m['late_max_error'], '.2e')} | {per_joint(m['max_torque'], '.1f')} | "
            f"{per_joint(m['torque_total_variation'], '.3g')} | {float(m['control_effort']):.3g} "
            f"| {rho} |"
        )
    return "\n".join(lines)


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
