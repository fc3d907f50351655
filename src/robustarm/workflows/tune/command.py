"""``robustarm tune``: read and check a tuning file, run its study, re-evaluate, write DIR.

::

    from robustarm.workflows.tune import load_tuning, tune

    tuning = load_tuning("two_link.toml")        # checked: nothing made or run yet
    outcome = tune(tuning, Path("out/t"))        # DIR/study.sqlite, tuning.json, best.toml
    outcome.report["best"]["holdout"]["metrics"]["late_max_error"]["p95"]

Order of work: everything that can be wrong with the file is found before DIR is made (the
uncertainty campaign expanded and checked, the starting design and every parameter at both
ends of its range built); then the study runs its trials; then the starting design is scored
on the tuning plants, and it and the best design on the hold-out plants; then the outputs are
written (:mod:`robustarm.workflows.tune.write`). A second process on the same DIR with
``resume=True`` joins the study; whichever finishes last writes the outputs it saw.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from robustarm.output.folders import prepare_output_root
from robustarm.workflows.campaign.executors import DaskExecutor
from robustarm.workflows.campaign.grid import expand
from robustarm.workflows.tune import space
from robustarm.workflows.tune.loaded import Tuning, load_tuning
from robustarm.workflows.tune.plants import (
    Evaluation,
    PlantSet,
    evaluate,
)
from robustarm.workflows.tune.scoring import Score, score

STUDY_FILE = "study.sqlite"


@dataclass(frozen=True)
class TuneOutcome:
    folder: Path
    report: dict[str, Any]
    trials_run: int


def _progress(tuning: Tuning, study: Any) -> Any:
    from robustarm.output.progress import bar as progress_bar
    from robustarm.workflows.tune.study import best_trials

    bar = progress_bar(total=tuning.file.trials, desc="tune", unit="trial")

    def update(study: Any) -> None:
        from robustarm.workflows.tune.study import counted

        bar.n = min(counted(study), tuning.file.trials)
        best = best_trials(study)
        if best:
            bar.set_postfix_str(f"best {best[0].values[0]:.4g} (trial {best[0].number})")
        bar.refresh()

    return bar, update


def tune(
    tuning: Tuning | str | Path,
    out: str | Path,
    *,
    resume: bool = False,
    threads: int | None = None,
    trials: int | None = None,
    timeout: float | None = None,
    quiet: bool = False,
    cluster: str | None = None,
) -> TuneOutcome:
    """Run the tuning's study into ``out`` and write its outputs (``tuning``: a loaded
    :class:`Tuning`, or a tuning file's path, loaded and checked first).

    resume : continue (or join) the study in ``out``; threads : threads a batch (default:
    every core); trials / timeout : override the file's budget (a resumed study's budget may
    grow this way); cluster : a Dask scheduler's address, whose workers score the trials
    (:mod:`robustarm.workflows.tune.cluster`; checked before DIR is made).
    """
    from robustarm.workflows.tune.study import (
        fingerprint,
        make_sampler,
        open_study,
        run_trials,
    )
    from robustarm.workflows.tune.write import write_outputs

    if not isinstance(tuning, Tuning):
        tuning = load_tuning(tuning)
    out = Path(out)
    file = tuning.file
    threads = threads or os.cpu_count() or 1
    sampler = make_sampler(file.sampler, file.seed, tuning.start)  # Optuna missing: no folder
    executor = None
    if cluster is not None:
        executor = DaskExecutor(cluster)
        executor.check()  # an unreachable cluster: refused before DIR is made
    prepare_output_root(out, kind="tune")
    directions = [o.direction for o in file.objectives]
    study = open_study(
        out / STUDY_FILE,
        resume=resume,
        recorded_as=fingerprint(file.text),
        directions=directions,
        sampler=sampler,
    )
    if not quiet and not tuning.compiled:
        print(
            "robustarm tune: this experiment's law or model is outside the compiled engine's "
            "coverage; its runs go through the reference loop (slower)",
            file=sys.stderr,
        )
    start = tuning.start
    if (
        not study.trials
        and start is not None
        and space.within(file.parameters, start, tuning.joints)
    ):
        study.enqueue_trial(start)  # the first trial is the starting design
    plants = tuning.plants()

    def suggest(trial: Any) -> dict[str, Any]:
        return space.suggest_all(file.parameters, trial, tuning.joints)

    def objective(params: dict[str, Any]) -> tuple[list[float], list[float]]:
        s = score(evaluate(plants, tuning.design(params), threads=threads), file.objectives,
                  file.constraints)  # fmt: skip
        return s.values, s.violations

    started = time.monotonic()
    bar, update = _progress(tuning, study) if not quiet else (None, lambda study: None)
    try:
        budget = trials or file.trials
        limit = timeout if timeout is not None else file.timeout
        cma = file.sampler == "cmaes"
        if executor is None:
            ran = run_trials(
                study, suggest, objective, budget=budget, timeout=limit, cma=cma, on_trial=update
            )
        else:
            from robustarm.workflows.tune.cluster import run_trials_on

            ran = run_trials_on(
                executor, study, suggest, tuning.design, plants, file.objectives,
                file.constraints, budget=budget, timeout=limit, cma=cma, on_trial=update,
            )  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    elapsed = time.monotonic() - started
    report = write_outputs(tuning, study, out, threads=threads, elapsed=elapsed, quiet=quiet)
    return TuneOutcome(folder=out, report=report, trials_run=ran)


def score_design(tuning: Tuning, experiment: str | Path | None = None, *,
                 holdout: bool = False, threads: int = 1) -> Score:  # fmt: skip
    """The objectives and constraints of a design on the tuning (or hold-out) plants: the
    starting design, or an experiment file (e.g. DIR/best.toml) put in the base's place."""
    plants = tuning.plants(holdout=holdout)
    if experiment is not None:
        base = Path(experiment).resolve()
        campaign = expand(dataclasses.replace(tuning.file.campaign, base=str(base)))
        plants = PlantSet(campaign, plants.first, plants.size)
    ev: Evaluation = evaluate(plants, [], threads=threads)
    return score(ev, tuning.file.objectives, tuning.file.constraints)
