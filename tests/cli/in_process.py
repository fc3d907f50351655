"""``robustarm ARGS`` run in this process: the console script's :func:`robustarm.cli.main` with
its output captured, answered as a finished subprocess would be (exit status, stdout, stderr).

A subprocess per command started Python, NumPy and robustarm afresh each time: ~1-2 s of CPU a
command, most of what the CLI tests cost. The paths a subprocess alone can check (the console
script, Ctrl-C, a closed pipe, a fresh install) keep theirs: tests/cli/test_newcomer.py,
test_interrupt.py, tests/docs/test_getting_started.py and the examples.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import warnings
from pathlib import Path

from robustarm.cli import main


def robustarm(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    """The command's exit status and output; ``cwd``: the folder it runs in."""
    out, err = io.StringIO(), io.StringIO()
    here = Path.cwd()
    formatter = warnings.formatwarning  # main() sets the command's one-line format
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(args))
            except SystemExit as exc:  # argparse: --help, a usage error
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        os.chdir(here)
        warnings.formatwarning = formatter
    return subprocess.CompletedProcess(["robustarm", *args], code, out.getvalue(), err.getvalue())
