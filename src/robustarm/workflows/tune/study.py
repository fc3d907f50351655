"""The Optuna study: its SQLite file, its sampler, the trial loop and the best design.

One study per output folder, ``DIR/study.sqlite``, named :data:`STUDY_NAME`; it records the
tuning file's fingerprint, so ``--resume`` continues only the same tuning and a second process
started with ``--resume`` on a running study works on that study (SQLite's locks serialise the
writes; each process asks for its own trials). The budget ``trials`` counts every trial in the
study (finished, failed or running), whoever ran it, so two processes share it rather than
double it. Trials of a process that was killed stay "running" until their heartbeat is stale
(:data:`HEARTBEAT_S`), then are marked failed by the next process (Optuna's heartbeat).

Samplers: TPE (default), CMA-ES (``cmaes``), NSGA-II (default for several objectives), random;
each seeded with the file's seed, so one process from the same file repeats the same trials.
TPE and NSGA-II read the constraints each trial sets; CMA-ES does not, so an infeasible
trial's value is penalised there (:func:`penalised`), which keeps it from being chosen as the
next mean.
A trial whose design is not a valid experiment (outside a law's domain) is failed, not fatal.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import socket
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robustarm.config import ConfigError
from robustarm.workflows.tune.objective import BIG

if TYPE_CHECKING:
    import optuna

STUDY_NAME = "robustarm-tune"
HEARTBEAT_S = 10  # a running trial's heartbeat; stale (failed) after GRACE_S without one
GRACE_S = 30
CONSTRAINTS = "constraints"  # the trial attribute holding the constraint violations
PENALTY = 1e6  # CMA-ES: an infeasible trial's value is PENALTY · (1 + violation)


def import_optuna() -> Any:
    """Optuna, or ConfigError saying how to install it (it is the ``tune`` extra)."""
    try:
        import optuna
    except ImportError:
        raise ConfigError(
            "robustarm tune needs Optuna and cmaes: pip install optuna cmaes, or in the "
            'robustarm clone pip install ".[tune]"'
        ) from None
    return optuna


def quiet_optuna() -> None:
    """Optuna's warnings that say nothing to a user of this command: the heartbeat is meant for
    Study.optimize (the ask-and-tell loop here beats it too), multivariate TPE and its groups
    are experimental, the importance evaluator's note on the direction."""
    import warnings

    import optuna

    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    warnings.filterwarnings("ignore", message="Heartbeat of storage")
    warnings.filterwarnings("ignore", message="PedAnovaImportanceEvaluator")


def fingerprint(text: str) -> str:
    """SHA-256 of the tuning file's text: what a resumed study must have been made from."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _constraints(trial: optuna.trial.FrozenTrial) -> list[float]:
    return list(trial.user_attrs.get(CONSTRAINTS, [BIG]))


def make_sampler(name: str, seed: int, x0: dict[str, Any] | None) -> Any:
    """The named sampler, seeded; TPE and NSGA-II read the constraints each trial sets
    (``Trial.set_constraint``)."""
    optuna = import_optuna()
    quiet_optuna()
    if name == "tpe":
        return optuna.samplers.TPESampler(seed=seed, multivariate=True, group=True)
    if name == "cmaes":
        return optuna.samplers.CmaEsSampler(
            x0=x0, seed=seed, warn_independent_sampling=False, restart_strategy=None
        )
    if name == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=seed)
    return optuna.samplers.RandomSampler(seed=seed)


def penalised(values: list[float], violations: list[float]) -> list[float]:
    """The value CMA-ES is told: the objective where feasible, a penalty above any feasible
    value where not (growing with the violation, so the search is led back)."""
    worst = max(violations, default=0.0)
    if worst <= 0:
        return values
    return [PENALTY * (1 + min(worst, 1e6))] * len(values)


def open_study(
    path: Path, *, resume: bool, recorded_as: str, directions: Sequence[str], sampler: Any
) -> optuna.Study:
    """Create the study in ``path`` (refused if one is there) or, with ``resume``, load it
    (refused if it was made from another tuning file)."""
    optuna = import_optuna()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    quiet_optuna()
    exists = path.exists() or path.is_symlink()
    if exists and not resume:
        raise ConfigError(
            f"--out {path.parent}: holds a tuning study already ({path.name}); pass --resume to "
            "continue it (or join it from another process), or choose a new folder"
        )
    if exists:
        # Optuna writes its tables into any SQLite file it is given. A process that joins while
        # the first is still creating the study sees it half made: a few tries, then refused.
        for attempt in range(5):
            try:
                check_study_file(path)
                break
            except ConfigError:
                if attempt == 4:
                    raise
                time.sleep(0.5)
    storage = _storage(path)
    study = optuna.create_study(
        storage=storage,
        study_name=STUDY_NAME,
        directions=list(directions),
        sampler=sampler,
        load_if_exists=True,
    )
    recorded = study.user_attrs.get("fingerprint")
    if recorded is None:
        study.set_user_attr("fingerprint", recorded_as)
    elif recorded != recorded_as:
        raise ConfigError(
            f"--out {path.parent}: its study was made from another tuning file (or other --set "
            "values); choose a new folder, or resume with the same file"
        )
    return study


def check_study_file(path: Path) -> None:
    """ConfigError unless ``path`` is a study robustarm made: a regular SQLite file whose
    Optuna tables hold the study STUDY_NAME with a tuning file's fingerprint. Read-only, before
    Optuna opens it (which would add its tables to any database)."""
    import sqlite3

    from robustarm.resources import InputError, regular_file

    not_ours = (
        f"--out {path.parent}: {path.name} is not a study robustarm made; choose a new folder"
    )
    try:
        regular_file(path, what="the study", limit=2**40)
        with path.open("rb") as f:
            if f.read(16) != b"SQLite format 3\x00":
                raise ConfigError(f"{not_ours} (not an SQLite database)")
        connection = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        try:
            rows = connection.execute(
                "SELECT a.value_json FROM studies s JOIN study_user_attributes a "
                "ON a.study_id = s.study_id WHERE s.study_name = ? AND a.key = 'fingerprint'",
                (STUDY_NAME,),
            ).fetchall()
        finally:
            connection.close()
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    except sqlite3.Error as exc:
        raise ConfigError(f"{not_ours} ({exc})") from None
    if not rows:
        raise ConfigError(f"{not_ours} (no robustarm study in it)")


def _storage(path: Path) -> Any:
    """The study's SQLite storage; a second process that opens a new file while the first is
    still creating its tables sees them half made, and tries again."""
    import sqlalchemy.exc

    optuna = import_optuna()
    for attempt in range(5):
        try:
            return optuna.storages.RDBStorage(
                f"sqlite:///{path}",
                heartbeat_interval=HEARTBEAT_S,
                grace_period=GRACE_S,
                engine_kwargs={"connect_args": {"timeout": 120}},
            )
        except sqlalchemy.exc.OperationalError:
            if attempt == 4:
                raise
            time.sleep(1.0)
    raise AssertionError("unreachable")


Evaluate = Callable[[dict[str, Any]], tuple[list[float], list[float]]]


def counted(study: optuna.Study) -> int:
    """The trials that count against the budget: every trial in the study, whoever runs it."""
    return len(study.get_trials(deepcopy=False))


# A trial's outcome: its objective values and constraint violations, or why it failed.
Outcome = tuple[list[float], list[float]] | str


def ask(study: optuna.Study) -> optuna.Trial:
    """A new trial, marked with the process that runs it."""
    trial = study.ask()
    trial.set_user_attr("process", f"{socket.gethostname()}:{os.getpid()}")
    return trial


def tell(study: optuna.Study, trial: optuna.Trial, outcome: Outcome, *, cma: bool) -> None:
    """Record a trial's outcome: a message fails it, values and violations complete it."""
    import optuna

    if isinstance(outcome, str):
        trial.set_user_attr("error", outcome[:500])
        study.tell(trial, state=optuna.trial.TrialState.FAIL)
        return
    values, violations = outcome
    trial.set_user_attr(CONSTRAINTS, violations)
    for i, violation in enumerate(violations):
        trial.set_constraint(f"constraint_{i}", violation)
    told = penalised(values, violations) if cma else values
    study.tell(trial, [min(v, BIG) if v == v else BIG for v in told])


def run_trials(
    study: optuna.Study,
    suggest: Callable[[Any], dict[str, Any]],
    evaluate: Evaluate,
    *,
    budget: int,
    timeout: float | None,
    cma: bool,
    on_trial: Callable[[optuna.Study], None] = lambda study: None,
) -> int:
    """Ask, evaluate and tell trials until the study holds ``budget`` trials or ``timeout``
    seconds passed; returns the trials this process finished. evaluate(params) gives the
    objective values and the constraint violations (<= 0: met); a ConfigError fails the trial."""
    from optuna.storages import fail_stale_trials

    started = time.monotonic()
    ran = 0
    fail_stale_trials(study)
    while counted(study) < budget:
        if timeout is not None and time.monotonic() - started >= timeout:
            break
        trial = ask(study)
        try:
            params = suggest(trial)
            outcome: Outcome = evaluate(params)
        except ConfigError as exc:
            outcome = str(exc)
        except KeyboardInterrupt:
            # Ctrl-C mid-trial: the trial is FAILed, not left RUNNING, where it would hold one
            # trial of the budget until its heartbeat went stale. The interrupt goes on.
            with contextlib.suppress(Exception):
                study.tell(trial, state=_trial_state().FAIL)
            raise
        tell(study, trial, outcome, cma=cma)
        ran += 1
        on_trial(study)
    return ran


def _trial_state() -> Any:
    return import_optuna().trial.TrialState


def feasible(trial: optuna.trial.FrozenTrial) -> bool:
    return all(v <= 0 for v in _constraints(trial))


def best_trials(study: optuna.Study) -> list[optuna.trial.FrozenTrial]:
    """The feasible finished trials that no other feasible one dominates (one objective: the
    best, earliest first on a tie); empty where no trial is feasible."""
    import optuna

    done = [
        t
        for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
        if feasible(t)
    ]
    if not done:
        return []
    signs = [1 if d == optuna.study.StudyDirection.MINIMIZE else -1 for d in study.directions]

    def key(t: optuna.trial.FrozenTrial) -> list[float]:
        return [s * v for s, v in zip(signs, t.values, strict=True)]

    if len(signs) == 1:
        return [min(done, key=lambda t: (key(t), t.number))]

    def dominates(a: list[float], b: list[float]) -> bool:
        return all(x <= y for x, y in zip(a, b, strict=True)) and a != b

    keys = {t.number: key(t) for t in done}
    front = [t for t in done if not any(dominates(keys[o.number], keys[t.number]) for o in done)]
    return sorted(front, key=lambda t: (keys[t.number], t.number))
