"""The ``robustarm`` command line: ``run``, ``reproduce`` and ``info``.

``main()`` only parses arguments and reports errors; the work is in :mod:`robustarm.workflows.run`
and
:mod:`robustarm.workflows.reproduce`. Bad input exits with status 2 and a message naming what was
wrong.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from robustarm import __version__
from robustarm.cli.bench import add_bench_command
from robustarm.cli.campaign import add_campaign_commands, cmd_campaign
from robustarm.cli.options import add_set_option
from robustarm.cli.view import VIEW_COMMANDS, add_view_commands
from robustarm.config import ConfigError, load_experiment
from robustarm.experiments import FIGURES, bundled_experiments, resolve_experiment

EXIT_BAD_INPUT = 2


def _add_experiment_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "experiment",
        help="an experiment TOML file, or the name of a bundled experiment "
        f"({', '.join(bundled_experiments())})",
    )
    add_set_option(parser, "a field of the file, e.g. --set controller.rho.rate=15")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="robustarm",
        description="Design and simulate trajectory-tracking controllers for robot manipulators "
        "whose dynamic model is uncertain.",
    )
    parser.add_argument("--version", action="version", version=f"robustarm {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    run = sub.add_parser(
        "run",
        help="run one experiment into a folder",
        description="Run one experiment and write DIR/config.toml (the resolved experiment), "
        "series.npz, metrics.json and PNG plots.",
    )
    _add_experiment_arguments(run)
    run.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")

    reproduce = sub.add_parser(
        "reproduce",
        help="reproduce the seed study's figures",
        description="Reproduce the seed's figures, one folder per figure (e.g. DIR/fig3_10) with "
        "the figure's PNG and the run folders behind it, and print a table of metrics.",
    )
    reproduce.add_argument(
        "figures", nargs="*", metavar="NAME", help="figures to make (default: all); see --list"
    )
    reproduce.add_argument(
        "--out",
        type=Path,
        default=Path("out"),
        metavar="DIR",
        help="output folder (default: ./out)",
    )
    reproduce.add_argument("--list", action="store_true", help="list the figures and exit")

    info = sub.add_parser(
        "info",
        help="print Q, the eigenvalues of H̃ and the model's properties",
        description="Print the Lyapunov matrix Q (eq. 3.24), the eigenvalues of H̃, the range of "
        "B(q)'s eigenvalues and the conformance checks for the plant and the controller's model.",
    )
    _add_experiment_arguments(info)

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

    derive = sub.add_parser(
        "derive",
        help="print a robot's equations of motion derived by the Lagrange formulation",
        description="Derive the robot's model symbolically (sympy) by the Lagrange formulation "
        "(eq. 2.20–2.51) and print τ, the parameter vector π and the regressor Y (eq. 2.68–2.71).",
    )
    derive.add_argument("robot", help="two_link or scara")
    derive.add_argument("--latex", action="store_true", help="print LaTeX instead of plain text")

    sub.add_parser(
        "robots",
        help="list the built-in robots",
        description="List the built-in robots an experiment's [plant] robot = ... can name, with "
        "their joint count and the source of their model.",
    )
    add_campaign_commands(sub)
    add_view_commands(sub)
    add_bench_command(sub)
    return parser


def _load(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    return load_experiment(resolve_experiment(args.experiment), tuple(args.overrides))


def _cmd_run(args: argparse.Namespace) -> int:
    import numpy as np

    from robustarm.output.folders import atomic_folder, check_replaceable
    from robustarm.workflows.reproduce import progress_bar
    from robustarm.workflows.run import run_experiment, write_run

    config = _load(args)
    check_replaceable(args.out)  # before minutes of simulation, not after
    with progress_bar(config.name) as progress:
        experiment, result = run_experiment(config, progress=progress)
    with atomic_folder(args.out) as folder:
        write_run(folder, experiment, result)
    metrics = result.metrics()
    print(f"wrote {args.out}")
    for key in ("late_rms_error", "late_max_error", "max_torque", "torque_total_variation"):
        print(f"  {key:24s} {np.array2string(np.asarray(metrics[key]), precision=4)}")
    if "rho_final" in metrics:
        print(f"  {'rho_final':24s} {metrics['rho_final']:.4g}")
    if result.diverged:
        print(f"  {result.message}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from robustarm.workflows.reproduce import metrics_table, reproduce

    if args.list:
        for fig in FIGURES.values():
            print(f"{fig.name:8s} {fig.caption}  [{', '.join(fig.experiments)}; {fig.plot}]")
        return 0
    unknown = [name for name in args.figures if name not in FIGURES]
    if unknown:
        raise ConfigError(
            f"unknown figure {unknown[0]!r}: expected one of {', '.join(FIGURES)} "
            "(robustarm reproduce --list)"
        )
    rows = reproduce(args.figures or list(FIGURES), args.out)
    print(metrics_table(rows))
    print(f"wrote {args.out}")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    from robustarm.workflows.info import describe_experiment

    print(describe_experiment(_load(args)))
    return 0


def _cmd_compare(args: argparse.Namespace) -> int:
    from robustarm.workflows.campaign.shipped import is_campaign_file, resolve_campaign
    from robustarm.workflows.compare import compare, variant_configs

    if len(args.experiments) == 1 and is_campaign_file(args.experiments[0]):
        configs = variant_configs(resolve_campaign(args.experiments[0]), args.overrides)
    else:
        configs = [
            load_experiment(resolve_experiment(name), tuple(args.overrides))
            for name in args.experiments
        ]
    print(compare(configs, args.out))
    print(f"wrote {args.out}")
    return 0


def _cmd_derive(args: argparse.Namespace) -> int:
    from robustarm.workflows.derive import ROBOTS, derive_text

    if args.robot not in ROBOTS:
        raise ConfigError(f"derive {args.robot!r}: expected one of {', '.join(sorted(ROBOTS))}")
    print(derive_text(args.robot, latex=args.latex), end="")
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    from robustarm.models.robots import builtin_robots

    robots = builtin_robots()
    width = max(len(name) for name in robots)
    print(f"{'robot':{width}s}  joints  source")
    for info in robots.values():
        print(f"{info.name:{width}s}  {info.joints:6d}  {info.source}: {info.description}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    commands = {
        "run": _cmd_run,
        "reproduce": _cmd_reproduce,
        "info": _cmd_info,
        "robots": _cmd_robots,
        "derive": _cmd_derive,
        "compare": _cmd_compare,
        "campaign": cmd_campaign,
        **VIEW_COMMANDS,
        "bench": lambda a: a.handler(a),
    }
    try:
        return commands[args.command](args)
    except ConfigError as exc:
        print(f"robustarm {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
