"""Robust tuning: the gains (or any experiment field) that hold over a whole uncertainty set.

::

    from robustarm.workflows.tune import load_tuning, tune

    tuning = load_tuning("two_link.toml")       # checked before anything is made or run
    outcome = tune(tuning, Path("out/t"))       # DIR/study.sqlite, tuning.json, best.toml, plots
    outcome.report["best"]["holdout"]["metrics"]["late_max_error"]["p95"]

The file format is in :mod:`robustarm.workflows.tune.schema`, the parameters in
:mod:`~robustarm.workflows.tune.space`, objectives and constraints in
:mod:`~robustarm.workflows.tune.objective`. The plants are the campaign's
(:mod:`robustarm.workflows.campaign`), each trial's run as one compiled batch; Optuna is
imported only when a study is opened.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.lazy import lazy_face

if TYPE_CHECKING:
    from robustarm.workflows.tune.command import TuneOutcome, score_design, tune
    from robustarm.workflows.tune.loaded import Tuning, load_tuning
    from robustarm.workflows.tune.schema import TuningFile, read_tuning_file
    from robustarm.workflows.tune.shipped import resolve_tuning, shipped_tunings

_HOMES: dict[str, str] = {
    "TuneOutcome": "robustarm.workflows.tune.command",
    "Tuning": "robustarm.workflows.tune.loaded",
    "load_tuning": "robustarm.workflows.tune.loaded",
    "score_design": "robustarm.workflows.tune.command",
    "tune": "robustarm.workflows.tune.command",
    "TuningFile": "robustarm.workflows.tune.schema",
    "read_tuning_file": "robustarm.workflows.tune.schema",
    "resolve_tuning": "robustarm.workflows.tune.shipped",
    "shipped_tunings": "robustarm.workflows.tune.shipped",
}

__all__ = [
    "TuneOutcome",
    "Tuning",
    "TuningFile",
    "load_tuning",
    "read_tuning_file",
    "resolve_tuning",
    "score_design",
    "shipped_tunings",
    "tune",
]


lazy_face(__name__, _HOMES)
