"""Target 5, the command: ``robustarm run seed_adaptive_k1000`` end to end, with its plots.

Run as a user runs it (``python -m robustarm run``, a fresh process each time). The full bench
runs it on a copy of the installed package in a temporary folder, byte-compiled as pip installs
it, with its own empty compile cache: the first run builds its loop (a fresh install), the next
ones find it cached (warm), and after a comment is appended to the copy's ``codegen/laws/robust.py``
the next run compiles again the loops that use that file; nothing of the user's cache or package
is touched. ``--quick`` times the warm command only, on the installed package and its cache
(after one run that fills the cache if need be).
"""

from __future__ import annotations

import compileall
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import robustarm
from robustarm.bench.common import Row, _spread

EXPERIMENT = "seed_adaptive_k1000"


def _run_command(root: Path | None, out: Path) -> float:
    """Seconds for one ``robustarm run`` in a fresh process (of the copy in ``root``, if given)."""
    env = dict(os.environ)
    if root is not None:
        env |= {"PYTHONPATH": str(root), "ROBUSTARM_CACHE": str(root / "loop-cache")}
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "robustarm", "run", EXPERIMENT, "--out", str(out), "--force"],
        check=True,
        env=env,
        capture_output=True,
    )
    return time.perf_counter() - start


def bench_command(quick: bool) -> list[Row]:
    case = f"robustarm run {EXPERIMENT}, end to end with its 5 plots"
    if quick:  # the path exercised, one warm sample (it is checked, not timed, in CI)
        with tempfile.TemporaryDirectory() as tmp:
            _run_command(None, Path(tmp) / "run")
            warm = [_run_command(None, Path(tmp) / "run")]
        return [_warm_row(case, warm)]
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        package = root / "robustarm"
        source = Path(robustarm.__file__).parent
        shutil.copytree(source, package, ignore=shutil.ignore_patterns("__pycache__"))
        compileall.compile_dir(package, quiet=1)
        out = root / "run"
        cold = _run_command(root, out)
        warm = [_run_command(root, out) for _ in range(5)]
        with (package / "codegen" / "laws" / "robust.py").open("a", encoding="utf-8") as f:
            f.write("# an edit: the loops that use this file compile again\n")
        edited = _run_command(root, out)
    return [
        Row("5 command", f"{case}, first run, empty compile cache", cold, "", "s",
            goal="< 4 s", met=cold < 4),  # #25's targets (15, 20 and 2 s before it)
        Row("5 command", f"{case}, after editing codegen/laws/robust.py (the law's C)", edited,
            "", "s", goal="< 4 s", met=edited < 4),
        _warm_row(case, warm),
    ]  # fmt: skip


def _warm_row(case: str, warm: list[float]) -> Row:
    median = float(np.median(warm))
    return Row("5 command", f"{case}, warm (cached)", median, _spread(warm, 1.0), "s",
               goal="< 1.5 s", met=median < 1.5, samples=warm)  # fmt: skip
