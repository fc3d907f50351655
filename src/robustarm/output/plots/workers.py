"""A run's plots, drawn by worker processes forked before the run starts.

matplotlib's import (about 0.55 s here) costs more than simulating a 10 s run.
:func:`start_plotters` forks the workers as soon as a command knows it will draw, so they import
matplotlib while the run is built and simulated; :func:`save_plots` then hands them the plots to
draw. The process that simulates never imports matplotlib. Without fork or a second core the
plots are drawn in-process.
"""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path
from typing import Any

from robustarm.result import Result
from robustarm.types import Array

WORKERS = 2


def available_plots(result: Result) -> list[str]:
    """The plot kinds this run has data for."""
    kinds = ["error", "torque", "phase"]
    needs = (("rho", "rho"), ("vdot", "Vdot"), ("gains", "Kp"))
    return kinds + [kind for kind, signal in needs if signal in result.signals]


def _warm() -> None:
    """Each worker's first job: import matplotlib and the plots. (Drawing a throw-away figure
    as well, to load the fonts, measured slower: it competes for the cores with the run.)"""
    import robustarm.output.plots.run  # noqa: F401


def start_plotters() -> ProcessPoolExecutor | None:
    """Forked plot workers, already warming up; None where fork or a second core is missing
    (or in a pool worker, which may not have children). Shut them down when done."""
    if (
        (os.cpu_count() or 1) < 2
        or "fork" not in multiprocessing.get_all_start_methods()
        or multiprocessing.current_process().daemon
    ):
        return None
    # Forked (not spawned): a worker starts with this process's imports and needs no
    # `robustarm` import of its own. The initializer runs in every worker as it starts.
    plotters = ProcessPoolExecutor(
        WORKERS, mp_context=multiprocessing.get_context("fork"), initializer=_warm
    )
    plotters.submit(int)  # with fork, the first job starts every worker: now, not at the plots
    return plotters


def _save(kind: str, result: Result, path: Path, title: str, notes: str, Q: Array | None) -> None:
    from robustarm.output.plots.run import save_plot

    save_plot(kind, result, path, title=title, notes=notes, Q=Q)


def save_plots(
    result: Result,
    folder: Path,
    *,
    title: str = "",
    notes: str = "",
    Q: Array | None = None,
    plotters: ProcessPoolExecutor | None = None,
) -> list[Path]:
    """Write every available plot of a run as ``<kind>.png`` into ``folder``, by ``plotters``
    (:func:`start_plotters`) where given, else in this process."""
    kinds = available_plots(result)
    paths = [Path(folder) / f"{kind}.png" for kind in kinds]
    jobs: list[tuple[Any, ...]] = [
        (kind, result, path, title, notes, Q) for kind, path in zip(kinds, paths, strict=True)
    ]
    if plotters is None:
        for job in jobs:
            _save(*job)
        return paths
    drawn: list[Future[None]] = [plotters.submit(_save, *job) for job in jobs]
    for future in drawn:
        future.result()  # re-raises a worker's error, if any
    return paths


__all__ = ["available_plots", "save_plots", "start_plotters"]
