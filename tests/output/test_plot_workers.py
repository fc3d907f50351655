"""The run plots drawn by the forked plot worker: the same files as drawn in-process, and a
failure in either forked process is an error, not a missing PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robustarm.output.plots.workers import available_plots, plots_drawn, start_plotter
from robustarm.result import Result


def _result() -> Result:
    t = np.linspace(0.0, 2.0, 401)
    wave = np.sin(np.outer(t, [1.0, 2.0]))
    return Result(
        t=t, q=wave, dq=wave, q_ref=2 * wave, dq_ref=wave, ddq_ref=wave, tau=-wave,
        signals={"rho": t, "Vdot": -wave[:, 0]},
    )  # fmt: skip


def _plotter():
    plotter = start_plotter()
    if plotter is None:  # one core or no fork: the in-process path is the only one there is
        pytest.fail("start_plotter() gave no worker on a machine with fork and two cores")
    return plotter


def test_the_worker_draws_every_plot_as_in_process(tmp_path: Path) -> None:
    result = _result()
    (tmp_path / "here").mkdir()
    (tmp_path / "worker").mkdir()
    with plots_drawn(result, tmp_path / "here", title="t", notes="n") as here:
        pass
    with (
        _plotter() as plotter,
        plots_drawn(result, tmp_path / "worker", title="t", notes="n", plotter=plotter) as there,
    ):
        pass
    assert [p.name for p in here] == [p.name for p in there]
    assert [p.name for p in there] == [f"{kind}.png" for kind in available_plots(result)]
    for a, b in zip(here, there, strict=True):
        assert b.stat().st_size > 1000
        assert a.read_bytes() == b.read_bytes()  # the same figure, whichever process drew it


def test_a_failing_plot_in_either_process_is_an_error(tmp_path: Path) -> None:
    missing = tmp_path / "no such folder"  # every savefig fails: the worker's and its copy's
    with (
        _plotter() as plotter,
        pytest.raises((FileNotFoundError, RuntimeError)),
        plots_drawn(_result(), missing, plotter=plotter),
    ):
        pass


def test_an_error_while_the_worker_draws_waits_for_it_before_it_is_raised(tmp_path: Path) -> None:
    result = _result()
    with _plotter() as plotter:
        with pytest.raises(OSError), plots_drawn(result, tmp_path, plotter=plotter) as paths:
            raise OSError("the run's other files could not be written")
        # By the time the error is out, the worker has finished: nothing writes here any more.
        assert all(path.exists() for path in paths)


def test_ctrl_c_while_the_worker_draws_waits_for_it_before_it_is_raised(tmp_path: Path) -> None:
    import signal

    def interrupt(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    try:
        with _plotter() as plotter:
            with (
                pytest.raises(KeyboardInterrupt),
                plots_drawn(_result(), tmp_path, plotter=plotter) as paths,
            ):
                # Fires while the block's end waits for the drawing (a few tenths of a s).
                signal.setitimer(signal.ITIMER_REAL, 0.05)
            # The caller would now remove the folder: the worker must have finished with it.
            assert all(path.exists() for path in paths)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
