"""The tuning's plots, in robustarm's style (Okabe–Ito colours, matplotlib's object API):

score.png : the first objective per trial (infeasible and failed trials marked) and the best
feasible value so far; pareto.png : the first two objectives of every feasible trial, the front
joined; importance.png : Optuna's parameter importances (its default evaluator) where it can
compute them;
holdout.png : the hold-out plants' distribution (empirical CDF) of the first objective's metric
for the starting and the tuned design.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.figure import Figure

from robustarm.output.plots.run import OKABE_ITO
from robustarm.types import Array
from robustarm.workflows.tune.objective import METRICS, Objective
from robustarm.workflows.tune.study import feasible

if TYPE_CHECKING:
    import optuna

DPI = 110


def _save(fig: Figure, path: Path) -> str:
    fig.savefig(path, dpi=DPI)
    return path.name


def _log_ok(values: Array | list[float]) -> bool:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return bool(v.size) and bool(np.all(v > 0)) and float(v.max() / v.min()) > 20


def score_figure(study: optuna.Study, objective: Objective, folder: Path) -> str:
    import optuna

    done = [t for t in study.get_trials(deepcopy=False) if t.values is not None]
    fig = Figure(figsize=(7.0, 4.2), layout="constrained")
    ax = fig.subplots()
    ok = [t for t in done if feasible(t)]
    bad = [t for t in done if not feasible(t)]
    ax.plot([t.number for t in ok], [t.values[0] for t in ok], "o", ms=3, color=OKABE_ITO[2],
            label="feasible trial")  # fmt: skip
    if bad:
        ax.plot([t.number for t in bad], [min(t.values[0], 1e30) for t in bad], "x", ms=3,
                color="0.55", label="infeasible (constraint not met)")  # fmt: skip
    failed = [
        t for t in study.get_trials(deepcopy=False) if t.state == optuna.trial.TrialState.FAIL
    ]
    sign = 1 if objective.direction == "minimize" else -1
    best, line = np.inf, []
    for t in sorted(ok, key=lambda t: t.number):
        best = min(best, sign * t.values[0])
        line.append((t.number, sign * best))
    if line:
        ax.step(*zip(*line, strict=True), where="post", color=OKABE_ITO[0], label="best so far")
    if _log_ok([t.values[0] for t in ok]):
        ax.set_yscale("log")
    ax.set_xlabel("trial")
    unit = METRICS[objective.metric][1]
    ax.set_ylabel(f"{objective.statistic} {objective.metric}" + (f" [{unit}]" if unit else ""))
    ax.set_title(f"{len(done)} trials, {len(failed)} failed (invalid design)")
    ax.legend(fontsize=8)
    return _save(fig, folder / "score.png")


def pareto_figure(study: optuna.Study, objectives: list[Objective], front: list[Any],
                  folder: Path) -> str:  # fmt: skip
    done = [t for t in study.get_trials(deepcopy=False) if t.values is not None and feasible(t)]
    fig = Figure(figsize=(6.0, 4.6), layout="constrained")
    ax = fig.subplots()
    ax.plot([t.values[0] for t in done], [t.values[1] for t in done], "o", ms=3,
            color=OKABE_ITO[1], alpha=0.6, label="feasible trial")  # fmt: skip
    pts = sorted((t.values[0], t.values[1]) for t in front)
    if pts:
        ax.plot(*zip(*pts, strict=True), "-o", ms=4, color=OKABE_ITO[0], label="Pareto front")
    for axis, o, _values in ((ax.xaxis, objectives[0], [p[0] for p in pts]),
                            (ax.yaxis, objectives[1], [p[1] for p in pts])):  # fmt: skip
        unit = METRICS[o.metric][1]
        axis.set_label_text(f"{o.statistic} {o.metric}" + (f" [{unit}]" if unit else ""))
        if _log_ok([t.values[0 if axis is ax.xaxis else 1] for t in done]):
            (ax.set_xscale if axis is ax.xaxis else ax.set_yscale)("log")
    ax.legend(fontsize=8)
    return _save(fig, folder / "pareto.png")


def importance_figure(study: optuna.Study, folder: Path) -> str | None:
    """None where the importances cannot be computed (too few trials, one parameter value)."""
    import optuna

    try:
        importances = optuna.importance.get_param_importances(study, target=lambda t: t.values[0])
    except (RuntimeError, ValueError, ZeroDivisionError):
        return None
    if not importances:
        return None
    names = list(importances)[::-1]
    fig = Figure(figsize=(6.0, 0.3 * len(names) + 1.5), layout="constrained")
    ax = fig.subplots()
    ax.barh(names, [importances[k] for k in names], color=OKABE_ITO[2])
    ax.set_xlabel("importance for the first objective (Optuna's default evaluator)")
    return _save(fig, folder / "importance.png")


def holdout_figure(start: Array | None, best: Array, objective: Objective, folder: Path,
                   size: int) -> str:  # fmt: skip
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.subplots()
    curves = [("start", start, OKABE_ITO[1]), ("tuned", best, OKABE_ITO[0])]
    for label, values, colour in curves:
        if values is None:
            continue
        v = np.sort(np.asarray(values, dtype=float))
        finite = v[np.isfinite(v)]
        y = np.arange(1, v.size + 1) / v.size
        ax.step(finite, y[: finite.size], where="post", color=colour,
                label=f"{label} ({v.size - finite.size} diverged)")  # fmt: skip
    unit = METRICS[objective.metric][1]
    ax.set_xlabel(f"{objective.metric}" + (f" [{unit}]" if unit else "") + " per plant")
    ax.set_ylabel("fraction of hold-out plants")
    ax.axhline(0.95, color="0.6", lw=0.8, ls=":")
    if _log_ok(np.concatenate([np.ravel(c[1]) for c in curves if c[1] is not None])):
        ax.set_xscale("log")
    ax.set_title(f"{size} hold-out plants")
    ax.legend(fontsize=8)
    return _save(fig, folder / "holdout.png")
