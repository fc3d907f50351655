"""A run's plots, drawn by a worker process forked before the run starts.

matplotlib's import (about 0.55 s here) costs more than simulating a 10 s run.
:func:`start_plotter` forks the worker as soon as a command knows it will draw (``run``: before
it reads the experiment file; a refused file stops the worker at once), so it imports
matplotlib while the file is read and the run is built and simulated; :func:`plots_drawn` then
hands it the plots while the run's other files are written, and the worker forks once more to
draw half of them in a copy of itself, which starts with matplotlib imported. The process that
simulates never imports matplotlib. Measured on 2 cores (warm ``robustarm run
seed_adaptive_k1000``, end to end): 1.55-1.99 s, against 2.1-2.4 s with two workers that each
import matplotlib (competing with the run for the cores) and 3.2-3.4 s drawing after the run.
Without fork or a second core the plots are drawn in-process.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import traceback
from collections.abc import Iterator
from concurrent import futures
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from robustarm.result import Result
from robustarm.types import Array

Job = tuple[str, Result, Path, str, str, "Array | None"]  # kind, run, file, title, notes, Q


def available_plots(result: Result) -> list[str]:
    """The plot kinds this run has data for."""
    kinds = ["tracking", "error", "torque", "phase"]
    needs = (("rho", "rho"), ("vdot", "Vdot"), ("gains", "Kp"))
    return kinds + [kind for kind, signal in needs if signal in result.signals]


def _warm() -> None:
    """The worker's first act: leave Ctrl-C to the command (which shuts the worker down and
    says what it kept) and import matplotlib and the plots. (Drawing a throw-away figure as
    well, to load the fonts, measured slower: it competes for the cores with the run.)"""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    import robustarm.output.plots.run  # noqa: F401


def start_plotter() -> ProcessPoolExecutor | None:
    """A forked plot worker, already importing matplotlib; None where fork or a second core is
    missing (or in a daemonic pool worker, which may not have children). Shut it down when
    done (``with``)."""
    if (
        (os.cpu_count() or 1) < 2
        or "fork" not in multiprocessing.get_all_start_methods()
        or multiprocessing.current_process().daemon
    ):
        return None
    plotter = ProcessPoolExecutor(
        1, mp_context=multiprocessing.get_context("fork"), initializer=_warm
    )
    plotter.submit(int)  # with fork, the first job starts the worker: now, not at the plots
    return plotter


@contextlib.contextmanager
def plotting() -> Iterator[ProcessPoolExecutor | None]:
    """``with plotting() as plotter:`` :func:`start_plotter`'s worker for a command's run
    folders (None: draw in-process), shut down when the block ends."""
    plotter = start_plotter()
    if plotter is None:
        yield None
        return
    try:
        yield plotter
    except BaseException:
        # Refused input, an error, Ctrl-C: nothing more to draw, and the worker may still be
        # importing matplotlib (0.6 s) — it is stopped, not waited for.
        stop(plotter)
        raise
    plotter.shutdown(wait=True)


def stop(plotter: ProcessPoolExecutor) -> None:
    """End the worker now: its jobs cancelled, its process terminated and reaped."""
    # the pool's own processes (ProcessPoolExecutor says how to end them only from Python 3.14)
    processes = list(getattr(plotter, "_processes", {}).values())
    plotter.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join()


def _draw(jobs: list[Job]) -> None:
    from robustarm.output.plots.run import save_plot

    for kind, result, path, title, notes, Q in jobs:
        save_plot(kind, result, path, title=title, notes=notes, Q=Q)


def _draw_in_two(jobs: list[Job]) -> None:
    """In the plot worker: every other plot in a forked copy of it (warm, and on the second
    core), the rest here; a failure in either is an error here."""
    pid = os.fork()
    if pid == 0:  # the copy: draw, then leave without running the parent's exit handlers
        status = 0
        try:
            _draw(jobs[1::2])
        except BaseException:
            # A folder that is gone was given up by the command (Ctrl-C landed while the jobs
            # were being handed over): nothing to say. Anything else is an error to show.
            if all(job[2].parent.exists() for job in jobs):
                traceback.print_exc()
            status = 1
        os._exit(status)
    try:
        _draw(jobs[::2])
    finally:
        _, status = os.waitpid(pid, 0)
    if status != 0:
        raise RuntimeError("drawing a plot failed in the forked plot process (traceback above)")


@contextlib.contextmanager
def plots_drawn(
    result: Result,
    folder: Path,
    *,
    title: str = "",
    notes: str = "",
    Q: Array | None = None,
    plotter: ProcessPoolExecutor | None = None,
) -> Iterator[list[Path]]:
    """``with plots_drawn(...) as paths:`` every available plot of a run as ``<kind>.png`` in
    ``folder``, drawn by ``plotter`` (:func:`start_plotter`) while the block runs (the run's
    other files are written meanwhile), or in this process when the block ends; they are all
    written, or the error raised, by the time it has ended."""
    kinds = available_plots(result)
    paths = [Path(folder) / f"{kind}.png" for kind in kinds]
    jobs: list[Any] = [
        (kind, result, path, title, notes, Q) for kind, path in zip(kinds, paths, strict=True)
    ]
    drawing = None if plotter is None else plotter.submit(_draw_in_two, jobs)
    try:
        yield paths
        if drawing is None:
            _draw(jobs)
        else:
            drawing.result()  # re-raises the worker's error, if any
    except BaseException:
        # An error in the block, or Ctrl-C while waiting: the caller is about to remove the
        # folder, so let the worker finish first rather than write into a folder being removed.
        if drawing is not None:
            futures.wait([drawing])
        raise


__all__ = ["available_plots", "plots_drawn", "plotting", "start_plotter"]
