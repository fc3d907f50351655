"""``robustarm run``, ``info`` and ``compare``: commands on experiment files."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robustarm.cli.options import EXIT_INTERRUPTED, add_force_option, add_set_option
from robustarm.experiments import bundled_experiments, resolve_experiment

if TYPE_CHECKING:
    from robustarm.config import ExperimentConfig


def register(sub: Any) -> None:
    """Add ``run``, ``info`` and ``compare`` to the ``robustarm`` subcommands."""
    run = sub.add_parser(
        "run",
        help="run one experiment into a folder",
        description="Run one experiment and write DIR/config.toml (the resolved experiment), "
        "series.npz, metrics.json and PNG plots.",
    )
    _add_experiment_arguments(run)
    run.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    add_force_option(run)
    run.set_defaults(handler=cmd_run)

    info = sub.add_parser(
        "info",
        help="print Q, the eigenvalues of H̃ and the model's properties",
        description="Print the Lyapunov matrix Q (eq. 3.24), the eigenvalues of H̃, the range of "
        "B(q)'s eigenvalues and the conformance checks for the plant and the controller's model.",
    )
    _add_experiment_arguments(info)
    info.set_defaults(handler=cmd_info)

    compare = sub.add_parser(
        "compare",
        help="run several controllers on the same plant, trajectory and conditions",
        description="Run each experiment (they may differ in [controller] only) and write DIR "
        "with a run folder each, comparison.md (also printed) and overlay plots of error, "
        "torque and ρ.",
    )
    compare.add_argument(
        "experiments",
        nargs="+",
        metavar="EXPERIMENT",
        help="experiment TOML files or names of bundled experiments; or one campaign file "
        "(or shipped campaign name) without distributions, whose grid points are compared",
    )
    compare.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    add_set_option(compare, "a field in every experiment")
    add_force_option(compare)
    compare.set_defaults(handler=cmd_compare)


def _add_experiment_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "experiment",
        help="an experiment TOML file, or the name of a bundled experiment "
        f"({', '.join(bundled_experiments())})",
    )
    add_set_option(parser, "a field of the file, e.g. --set controller.rho.rate=15")


def _load(args: argparse.Namespace) -> ExperimentConfig:
    from robustarm.config import load_experiment  # the schema and the laws: only when running

    return load_experiment(resolve_experiment(args.experiment), tuple(args.overrides))


def cmd_run(args: argparse.Namespace) -> int:
    from robustarm.output.folders import atomic_folder, check_replaceable
    from robustarm.output.plots.workers import plotting

    # Forked first, the plot worker imports matplotlib while this process reads the file (0.3 s),
    # builds and simulates; a refused file or folder stops it at once (plotting's block).
    with plotting() as plotter:
        config = _load(args)
        check_replaceable(
            args.out, kind="run", force=args.force
        )  # before minutes of simulation, not after
        import numpy as np

        from robustarm.output.progress import progress_bar
        from robustarm.workflows.run import run_experiment, write_run

        try:
            with progress_bar(config.name) as progress:
                experiment, result = run_experiment(config, progress=progress)
            with atomic_folder(
                args.out, kind="run", force=args.force
            ) as folder:  # whole, or not there
                write_run(folder, experiment, result, plotter=plotter)
        except KeyboardInterrupt:
            print(f"robustarm run: interrupted; nothing was written to {args.out}", file=sys.stderr)
            return EXIT_INTERRUPTED
    from robustarm.metrics import metric_unit

    metrics = result.metrics()
    rows = [
        (f"{key} [{metric_unit(key, result.joint_units)}]",
         np.array2string(np.asarray(metrics[key]), precision=4))
        for key in ("late_rms_error", "late_max_error", "max_torque", "torque_total_variation")
    ]  # fmt: skip
    if "rho_final" in metrics:
        rows.append((f"rho_final [{metric_unit('rho_final', ())}]", f"{metrics['rho_final']:.4g}"))
    width = max(len(label) for label, _ in rows)
    print(f"wrote {args.out}")
    for label, value in rows:
        print(f"  {label:{width}s}  {value}")
    if result.diverged:
        print(f"  {result.message}")
    return 0


def cmd_info(args: argparse.Namespace) -> int:
    from robustarm.workflows.info import describe_experiment

    print(describe_experiment(_load(args)))
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from robustarm.config import load_experiment
    from robustarm.workflows.campaign.shipped import is_campaign_file, resolve_campaign
    from robustarm.workflows.compare import compare, variant_configs

    if len(args.experiments) == 1 and is_campaign_file(args.experiments[0]):
        configs = variant_configs(resolve_campaign(args.experiments[0]), args.overrides)
    else:
        configs = [
            load_experiment(resolve_experiment(name), tuple(args.overrides))
            for name in args.experiments
        ]
    try:
        table = compare(configs, args.out, force=args.force)
    except KeyboardInterrupt:
        print(f"robustarm compare: interrupted; nothing was written to {args.out}", file=sys.stderr)
        return EXIT_INTERRUPTED
    print(table)
    print(f"wrote {args.out}")
    return 0
