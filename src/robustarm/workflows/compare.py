"""``robustarm compare``: several controllers on the same plant, trajectory and conditions.

Each experiment is run once; the folder gets a run folder per experiment, one comparison table
(``comparison.md``, also printed) and overlay plots of error, torque and ρ.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from robustarm.config import (
    ConfigError,
    ExperimentConfig,
    apply_override,
    check_experiment,
    parse_experiment,
    to_table,
)
from robustarm.config.builders import build
from robustarm.output.folders import atomic_folder, check_replaceable
from robustarm.output.plots.compare import COMPARE_PLOTS, comparison_figure
from robustarm.output.plots.workers import plotting
from robustarm.output.progress import progress_bar
from robustarm.workflows.reproduce import comparison_table
from robustarm.workflows.run import describe, resolved_config, run_experiment, write_run

# The sections that must agree for a comparison to be fair; only the controller may differ.
SHARED = ("plant", "model", "trajectory", "simulation", "sensors", "actuators", "disturbance")


def variant_configs(path: Path, overrides: Sequence[str] = ()) -> list[ExperimentConfig]:
    """The experiments of a campaign file's grid points, one per point, named after the point.

    A comparison written as a campaign file (a base experiment and its variants, see
    ``experiments/campaigns/seed_noisy_compare.toml``) runs each point once; a campaign that
    samples distributions has no single experiment per point and is refused. ``overrides``
    apply to every experiment, as ``--set`` does for experiment files.
    """
    from robustarm.workflows.campaign.grid import load_campaign
    from robustarm.workflows.campaign.sampling import point_config

    campaign = load_campaign(path)
    configs = []
    for point in campaign.points:
        if point.distributions:
            raise ConfigError(
                f"compare: {path} samples distributions ({point.distributions[0].target}); "
                "compare runs each grid point once: use 'robustarm campaign' for it"
            )
        _, config = point_config(point, campaign.controller_model, [])
        table = to_table(config)
        table["name"] = re.sub(r"[^A-Za-z0-9_.-]+", "_", point.label).strip("_.-") or "point"
        for assignment in overrides:
            apply_override(table, assignment)
        try:
            config = parse_experiment(table)
            check_experiment(config)
        except ConfigError as exc:
            raise ConfigError(f"{path} ({point.label}): {exc}") from None
        configs.append(config)
    return configs


def check_comparable(configs: Sequence[ExperimentConfig]) -> None:
    """Raise ConfigError unless the experiments differ in their controller only.

    The configs are compared resolved (every plant parameter written out, as in a run folder's
    config.toml), so a run folder's own file compares equal to the experiment it came from.
    """
    if len(configs) < 2:
        raise ConfigError("compare: expected at least two experiments")
    names = [c.name for c in configs]
    if len(set(names)) != len(names):
        raise ConfigError(f"compare: experiment names must differ (got {names}); set name = ...")
    resolved = [resolved_config(build(c)) for c in configs]
    first = resolved[0]
    for other in resolved[1:]:
        for section in SHARED:
            if getattr(other, section) != getattr(first, section):
                raise ConfigError(
                    f"compare: {other.name!r} differs from {first.name!r} in [{section}]; "
                    "compare needs the same plant, model, trajectory, conditions and simulation "
                    "settings"
                )


def compare(configs: Sequence[ExperimentConfig], out: Path, *, force: bool = False) -> str:
    """Run the experiments and write the comparison folder; returns the Markdown table."""
    check_replaceable(out, kind="compare", force=force)
    check_comparable(configs)
    made = []
    for config in configs:
        with progress_bar(config.name) as progress:
            made.append(run_experiment(config, progress=progress))
    runs = [(experiment.config.name, result) for experiment, result in made]
    table = comparison_table(runs)
    with atomic_folder(out, kind="compare", force=force) as folder:
        names = [name for name, _ in runs]
        what = " vs ".join(names) if len(names) <= 3 else f"{len(names)} controllers"
        for kind in COMPARE_PLOTS:
            if kind == "rho" and not any("rho" in r.signals for _, r in runs):
                continue
            comparison_figure(kind, runs, title=f"{kind}: {what}").savefig(
                folder / f"{kind}.png", dpi=110
            )
        with plotting() as plotter:
            for experiment, result in made:
                run_folder = folder / experiment.config.name
                run_folder.mkdir()
                write_run(run_folder, experiment, result, plotter=plotter)
        # The runs' descriptions go here, not into the plots' footnotes: ten don't fit there.
        runs_list = "\n".join(f"- **{e.config.name}**: {describe(e)}" for e, _ in made)
        text = f"{table}\n\n## The runs\n\n{runs_list}\n"
        (folder / "comparison.md").write_text(text, encoding="utf-8")
    return table
