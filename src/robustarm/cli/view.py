"""The ``robustarm animate`` and ``robustarm report`` commands: arguments and handlers.

:func:`register` adds the subcommands to the ``robustarm`` parser, each with its handler;
:func:`robustarm.cli.main` turns a ConfigError into a message and exit status 2. Matplotlib is
imported only when a command runs, so ``robustarm --help`` stays quick.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from robustarm.cli.options import add_force_option


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``animate`` and ``report`` to the ``robustarm`` subcommands."""
    animate = subparsers.add_parser(
        "animate",
        help="animate a run folder's arm as a GIF or MP4",
        description="Draw the arm of a run folder (from `robustarm run`) moving, with the "
        "desired pose q_d as a translucent ghost, the tip's path trailing and the time: in the "
        "arm's plane for a planar robot, as a 3-D stick figure otherwise. The robot is rebuilt "
        "from RUN_DIR/config.toml; frames are sampled from series.npz every SPEEDUP/FPS "
        "seconds of the run.",
    )
    animate.add_argument("run_dir", type=Path, metavar="RUN_DIR", help="a run folder")
    animate.add_argument(
        "--out",
        type=Path,
        metavar="FILE",
        help="the animation to write: .gif, or .mp4 when ffmpeg is on PATH "
        "(default: RUN_DIR/animation.gif, which `robustarm report` embeds)",
    )
    animate.add_argument(
        "--fps", type=int, default=30, metavar="N", help="frames per second (default: 30)"
    )
    animate.add_argument(
        "--speedup",
        type=float,
        default=1.0,
        metavar="X",
        help="seconds of the run per second of playback (default: 1, real time)",
    )
    report = subparsers.add_parser(
        "report",
        help="write a self-contained report.html for an output folder",
        description="Write DIR/report.html, one HTML file with every image embedded (no network "
        "needed): for a run folder, its robot, plant vs model parameters, controller, Q and H̃'s "
        "eigenvalues, metrics, plots and animation; for a `robustarm reproduce` figure folder, "
        "the figure, its notes, comparison table and runs; for a reproduce output folder, a "
        "report per figure and DIR/index.html; for a campaign folder or any folder of PNGs and "
        "Markdown/CSV tables, every image and table in it.",
    )
    report.add_argument("folder", type=Path, metavar="DIR", help="a robustarm output folder")
    add_force_option(animate)
    add_force_option(report)
    animate.set_defaults(handler=cmd_animate)
    report.set_defaults(handler=cmd_report)


def cmd_animate(args: argparse.Namespace) -> int:
    from robustarm.output.animate import DEFAULT_NAME, animate_run

    out = args.out if args.out is not None else args.run_dir / DEFAULT_NAME
    path = animate_run(args.run_dir, out, fps=args.fps, speedup=args.speedup, force=args.force)
    print(f"wrote {path}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from robustarm.output.report import write_report

    print(f"wrote {write_report(args.folder, force=args.force)}")
    return 0
