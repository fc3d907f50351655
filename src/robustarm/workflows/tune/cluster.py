"""Trials evaluated on a Dask cluster (``robustarm tune --cluster ADDRESS``).

The study stays where it is, in ``DIR/study.sqlite`` on this machine: this process asks Optuna
for trials and tells it their outcomes; the cluster only scores designs. As many trials are in
flight as the cluster has worker threads, each one design on every plant of the tuning sample
(one compiled batch on one worker thread). The plants are sent once (``scatter``).

A trial is asked for while others are still running, so the sampler sees the finished ones
only: the sequence of trials depends on the order in which they finish, and a tuning on a
cluster is not repeated trial for trial from the seed (one process is). The budget, the
resume and the outputs are those of a tuning in one process.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from robustarm.config import ConfigError
from robustarm.workflows.campaign.executors import DaskExecutor, describe_error
from robustarm.workflows.tune.objective import Constraint, Objective
from robustarm.workflows.tune.plants import Override, PlantSet, evaluate
from robustarm.workflows.tune.scoring import score
from robustarm.workflows.tune.study import Outcome, ask, counted, tell

if TYPE_CHECKING:
    import optuna


def design_outcome(
    plants: PlantSet,
    design: Sequence[Override],
    objectives: Sequence[Objective],
    constraints: Sequence[Constraint],
) -> Outcome:
    """What a worker returns for one design: its scores, or why it is not a valid experiment."""
    try:
        s = score(evaluate(plants, design, threads=1), objectives, constraints)
    except ConfigError as exc:
        return str(exc)
    return s.values, s.violations


def run_trials_on(
    executor: DaskExecutor,
    study: optuna.Study,
    suggest: Callable[[Any], dict[str, Any]],
    design: Callable[[dict[str, Any]], Sequence[Override]],
    plants: PlantSet,
    objectives: Sequence[Objective],
    constraints: Sequence[Constraint],
    *,
    budget: int,
    timeout: float | None,
    cma: bool,
    on_trial: Callable[[optuna.Study], None] = lambda study: None,
) -> int:
    """:func:`~robustarm.workflows.tune.study.run_trials` with the designs scored on the
    cluster, one trial per worker thread at a time; returns the trials this process told."""
    from distributed import as_completed
    from optuna.storages import fail_stale_trials

    started = time.monotonic()
    ran = 0
    fail_stale_trials(study)
    with executor._client() as client:
        width = max(1, sum(client.nthreads().values()))
        shared = client.scatter(plants, broadcast=True)
        running: dict[Any, optuna.Trial] = {}
        completed = as_completed()

        def launch() -> bool:
            """Ask for one more trial and send it; False once the budget or the time is out."""
            nonlocal ran
            if counted(study) >= budget:
                return False
            if timeout is not None and time.monotonic() - started >= timeout:
                return False
            trial = ask(study)
            try:
                overrides = design(suggest(trial))
            except ConfigError as exc:
                tell(study, trial, str(exc), cma=cma)
                ran += 1
                return True
            future = client.submit(
                design_outcome, shared, overrides, objectives, constraints, pure=False
            )
            running[future] = trial
            completed.add(future)
            return True

        while len(running) < width and launch():
            pass
        for future in completed:
            trial = running.pop(future)
            failed = future.status == "error"
            outcome = describe_error(future.exception()) if failed else future.result()
            future.release()
            tell(study, trial, outcome, cma=cma)
            ran += 1
            on_trial(study)
            while len(running) < width and launch():
                pass
    return ran


__all__ = ["design_outcome", "run_trials_on"]
