"""Ctrl-C in the middle of a trial fails that trial: it is not left RUNNING, holding one trial
of the budget until its heartbeat goes stale."""

from __future__ import annotations

import optuna
import pytest

from robustarm.workflows.tune.study import run_trials


def test_a_trial_interrupted_by_ctrl_c_is_failed_not_left_running() -> None:
    study = optuna.create_study()

    def evaluate(params: dict[str, float]) -> tuple[list[float], list[float]]:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_trials(study, lambda trial: {"x": trial.suggest_float("x", 0, 1)}, evaluate,
                   budget=3, timeout=None, cma=False)  # fmt: skip
    states = [t.state for t in study.get_trials(deepcopy=False)]
    assert states == [optuna.trial.TrialState.FAIL]
