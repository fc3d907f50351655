"""``robustarm reproduce``, ``derive`` and ``robots``: the seed's figures, a robot's equations
of motion, the built-in robots."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from robustarm.cli.options import EXIT_INTERRUPTED, add_force_option
from robustarm.config import ConfigError
from robustarm.experiments import FIGURES


def register(sub: Any) -> None:
    """Add ``reproduce``, ``derive`` and ``robots`` to the ``robustarm`` subcommands."""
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
    add_force_option(reproduce)
    reproduce.set_defaults(handler=cmd_reproduce)

    derive = sub.add_parser(
        "derive",
        help="print a robot's equations of motion derived by the Lagrange formulation",
        description="Derive the robot's model symbolically (sympy) by the Lagrange formulation "
        "(eq. 2.20–2.51) and print τ, the parameter vector π and the regressor Y (eq. 2.68–2.71).",
    )
    derive.add_argument("robot", help="two_link or scara")
    derive.add_argument("--latex", action="store_true", help="print LaTeX instead of plain text")
    derive.set_defaults(handler=cmd_derive)

    robots = sub.add_parser(
        "robots",
        help="list the built-in robots",
        description="List the built-in robots an experiment's [plant] robot = ... can name, with "
        "their joint count and the source of their model.",
    )
    robots.set_defaults(handler=cmd_robots)


def cmd_reproduce(args: argparse.Namespace) -> int:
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
    try:
        rows = reproduce(args.figures or list(FIGURES), args.out, force=args.force)
    except KeyboardInterrupt:
        print(
            f"robustarm reproduce: interrupted; the figures already made are kept in {args.out}",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    print(metrics_table(rows))
    print(f"wrote {args.out}")
    return 0


def cmd_derive(args: argparse.Namespace) -> int:
    from robustarm.workflows.derive import ROBOTS, derive_text

    if args.robot not in ROBOTS:
        raise ConfigError(f"derive {args.robot!r}: expected one of {', '.join(sorted(ROBOTS))}")
    print(derive_text(args.robot, latex=args.latex), end="")
    return 0


def cmd_robots(args: argparse.Namespace) -> int:
    from robustarm.models.robots import builtin_robots

    robots = builtin_robots()
    width = max(len(name) for name in robots)
    print(f"{'robot':{width}s}  joints  source")
    for info in robots.values():
        print(f"{info.name:{width}s}  {info.joints:6d}  {info.source}: {info.description}")
    return 0
