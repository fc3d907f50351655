"""``robustarm export``: the experiment's controller as real-time C, optionally checked."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from robustarm.cli.options import add_force_option, add_set_option
from robustarm.experiments import resolve_experiment


def register(sub: Any) -> None:
    """Add ``export`` to the ``robustarm`` subcommands."""
    p = sub.add_parser(
        "export",
        help="write the experiment's controller as a C99 library (and check it)",
        description="Write DIR/<name>_controller.h and .c (C99, no allocation, libm only, the "
        "parameters baked in with their provenance), a Makefile, a CMakeLists.txt and main.c "
        "(the loop on logged inputs). --check compiles it, runs the experiment's closed loop "
        "with it in place of the Python controller and prints the largest relative torque "
        "difference; exit 1 when it exceeds 1e-10. --sil (software in the loop) runs the compiled "
        "library in closed loop on robustarm's plant beside the Python law, writes both runs' "
        "metrics to DIR/sil.json and prints 'SIL late max error: X rad (Python law: Y rad)'. "
        "V̇ from the plant's acceleration is refused.",
    )
    p.add_argument("experiment", help="an experiment TOML file or a bundled experiment's name")
    p.add_argument("--out", required=True, type=Path, metavar="DIR", help="output folder")
    p.add_argument("--check", action="store_true",
                   help="compile, load and run the closed loop against the Python law")  # fmt: skip
    p.add_argument("--sil", action="store_true",
                   help="software in the loop: the compiled library in closed loop on the plant, "
                   "its metrics beside the Python law's")  # fmt: skip
    add_set_option(p, "a field of the file, e.g. --set controller.vdot_source=difference")
    add_force_option(p)
    p.set_defaults(handler=cmd_export)


def cmd_export(args: argparse.Namespace) -> int:
    from robustarm import __version__
    from robustarm.config import load_experiment
    from robustarm.export.command import run_export

    config = load_experiment(resolve_experiment(args.experiment), tuple(args.overrides))
    files, lines, passed = run_export(
        config, args.out, version=__version__, force=args.force, check=args.check, sil=args.sil
    )
    print(f"wrote {args.out}: {', '.join(files)}")
    for line in lines:
        print(line)
    return 0 if passed else 1
