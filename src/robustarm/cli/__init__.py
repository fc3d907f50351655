"""The ``robustarm`` command line: one parser, one module per group of commands.

=================================  ==============================================
command                            module
=================================  ==============================================
``run``, ``info``, ``compare``     :mod:`robustarm.cli.experiment`
``reproduce``, ``derive``,         :mod:`robustarm.cli.study`
``robots``
``campaign`` (and ``summary``)     :mod:`robustarm.cli.campaign`
``animate``, ``report``            :mod:`robustarm.cli.view`
``identify``, ``excite``           :mod:`robustarm.cli.identify`
``tune``                           :mod:`robustarm.cli.tune`
``league``                         :mod:`robustarm.cli.league`
``bench``                          :mod:`robustarm.cli.bench`
``export``                         :mod:`robustarm.cli.export`
=================================  ==============================================

One dispatch style: each module's ``register(subparsers)`` adds its commands, each with
``set_defaults(handler=...)``; :func:`main` parses and calls ``args.handler(args)``. Handlers only
read arguments and call the workflows (:mod:`robustarm.workflows`), importing them when they run
so that ``robustarm --help`` stays quick. Bad input raises InputError (ConfigError is one), which
:func:`main` turns into one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import errno
import gc
import os
import sys
import warnings
from collections.abc import Sequence
from typing import Any

from robustarm import __version__
from robustarm.cli import (
    bench,
    campaign,
    experiment,
    export,
    identify,
    league,
    study,
    tune,
    view,
)
from robustarm.resources import InputError

EXIT_BAD_INPUT = 2
WRITE_ERRORS = {errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOSPC, errno.EDQUOT,
                errno.ENOTDIR, errno.EEXIST, errno.EISDIR, errno.ENAMETOOLONG}  # fmt: skip
EXIT_BROKEN_PIPE = 141  # what a shell reports for a program that SIGPIPE ended (128 + 13)
MESSAGE_LIMIT = 1000  # characters of an error message printed
REGISTRATIONS = (
    experiment.register,
    study.register,
    campaign.register,
    view.register,
    identify.register,
    tune.register,
    league.register,
    bench.register,
    export.register,
)


def build_parser() -> argparse.ArgumentParser:
    """The whole ``robustarm`` parser (also what the CLI reference is generated from)."""
    parser = argparse.ArgumentParser(
        prog="robustarm",
        description="Design and simulate trajectory-tracking controllers for robot manipulators "
        "whose dynamic model is uncertain.",
    )
    parser.add_argument("--version", action="version", version=f"robustarm {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for register in REGISTRATIONS:
        register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    # A renamed key (config.files.RENAMED) is one line on stderr, not a source excerpt.
    warnings.formatwarning = lambda message, category, *_a, **_k: (
        f"robustarm {args.command}: {category.__name__}: {message}\n"
    )
    try:
        return int(args.handler(args))
    except OSError as exc:
        if exc.errno not in WRITE_ERRORS:
            raise
        # A read-only or full disk, --out under a file: what the system said, on one line.
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"robustarm {args.command}: error: {where}{exc.strerror}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except InputError as exc:  # ConfigError among them
        message = str(exc)
        if len(message) > MESSAGE_LIMIT:  # a value echoed whole is no help: cut, say how long
            message = f"{message[:MESSAGE_LIMIT]}… ({len(message)} characters)"
        print(f"robustarm {args.command}: error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _deliver_interrupts(unraisable: Any) -> None:
    """sys.unraisablehook: a KeyboardInterrupt Python could not raise where it arrived (in a
    callback or a finaliser) is raised again in the main thread; anything else as usual."""
    if issubclass(unraisable.exc_type, KeyboardInterrupt):
        import _thread
        import threading

        # From another thread, a moment later: in this one (the hook runs where the callback
        # ran) it would be raised inside the hook, and ignored again.
        timer = threading.Timer(0.05, _thread.interrupt_main)
        timer.daemon = True
        timer.start()
        return
    sys.__unraisablehook__(unraisable)


def command() -> None:
    """The ``robustarm`` console script (and ``python -m robustarm``): :func:`main`, then exit.

    The objects the command made are frozen out of the interpreter's last garbage collections
    first: at exit they would be walked for nothing (numba's type registry alone was ~0.3 s).

    A reader of stdout that goes away (``robustarm run … | head -3``) ends the command quietly
    with status 141, as SIGPIPE ends other tools: what was written by then stays written (run
    folders are complete before the first line is printed). stdout is then pointed at
    os.devnull so that the interpreter's last flush cannot raise the same error again.

    A Ctrl-C that lands while a weak reference's callback or a finaliser runs (the garbage
    collector's, e.g. a ctypes buffer's) is "ignored" by Python — printed, and the command ran
    on to its end (seen in the Ctrl-C test of reproduce). :func:`_deliver_interrupts` raises it
    again in the main thread, where the command's own handling of an interrupt meets it.
    """
    sys.unraisablehook = _deliver_interrupts
    try:
        status = main()
        sys.stdout.flush()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        status = EXIT_BROKEN_PIPE
    gc.freeze()
    sys.exit(status)


if __name__ == "__main__":
    command()
