"""The tuning's outputs: DIR/tuning.json, best.toml, tuning.toml, summary.md and the plots.

tuning.json (the contract of issue #15): ``objective`` (its statement), ``trials``,
``best_params``, and for each of ``start`` and ``best``: ``value`` (the objectives on the
tuning plants), ``constraints`` and ``feasible`` there, and ``holdout``: the hold-out sample's
``size``, the objectives' ``value`` on it, each constraint's outcome, and per metric its
``mean``, ``p50``, ``p95`` and ``max`` over the plants (worst joint; per joint under
``per_joint``). Several objectives add ``pareto``: every design on the feasible front.
best.toml is the best design as an experiment file (``robustarm run DIR/best.toml``).

The best design is the best feasible trial on the tuning plants that also meets, on every
hold-out plant, each constraint marked "every" (up to VERIFY candidates, in order of score; the
first one, flagged by its hold-out report, where none does). Each file is written whole under a
temporary name and renamed, so a reader never sees half of one.
"""

from __future__ import annotations

import dataclasses
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from robustarm.config import ExperimentConfig, dump_experiment, parse_experiment
from robustarm.output.folders import write_marker
from robustarm.resources import json_text
from robustarm.workflows.campaign.overrides import apply
from robustarm.workflows.tune.objective import plant_values
from robustarm.workflows.tune.plants import evaluate
from robustarm.workflows.tune.scoring import Score, holdout_report, score
from robustarm.workflows.tune.study import CONSTRAINTS, best_trials, counted, feasible

if TYPE_CHECKING:
    import optuna

    from robustarm.workflows.tune.loaded import Tuning

FILES = ("tuning.json", "best.toml", "tuning.toml", "summary.md")


def _write(path: Path, text: str) -> None:
    partial = path.with_name(f".{path.name}.partial-{os.getpid()}")
    partial.write_text(text, encoding="utf-8")
    os.replace(partial, path)


def best_experiment(tuning: Tuning, params: dict[str, Any] | None, *,
                    notes: str | None = None) -> str:  # fmt: skip
    """The best design as experiment-file text: the base experiment (with the uncertainty
    campaign's and the tuning file's replace/set) and the design's overrides (``notes``: in
    place of the tuned values' list)."""
    import copy

    table = copy.deepcopy(tuning.campaign.points[0].table)
    for key, value in tuning.design(params):
        apply(table, key, value, f"the design's {key}")
    config: ExperimentConfig = parse_experiment(table)
    notes = notes or f"Tuned by robustarm tune ({tuning.file.name}): " + ", ".join(
        f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
        for k, v in (params or {}).items()
    )
    config = dataclasses.replace(config, name=f"{tuning.file.name}_best", notes=notes)
    return dump_experiment(config)


def _trials(study: optuna.Study) -> dict[str, Any]:
    import optuna

    states = [t.state for t in study.get_trials(deepcopy=False)]
    complete = [
        t for t in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    ]
    return {
        "in_study": counted(study),
        "complete": sum(s == optuna.trial.TrialState.COMPLETE for s in states),
        "failed": sum(s == optuna.trial.TrialState.FAIL for s in states),
        "running": sum(s == optuna.trial.TrialState.RUNNING for s in states),
        "feasible": sum(all(v <= 0 for v in t.user_attrs.get(CONSTRAINTS, [1])) for t in complete),
    }


def _design_part(
    tuning: Tuning, params: dict[str, Any] | None, threads: int, trial: Any = None
) -> tuple[dict[str, Any], Any]:
    """A design's part of tuning.json and its hold-out evaluation. Its tuning-plant score is
    the trial's own where it is one (the same plants, the same runs), else simulated."""
    file = tuning.file
    if trial is not None:
        tuned = Score(list(trial.values), list(trial.user_attrs.get(CONSTRAINTS, [])))
    else:
        tuned = score(evaluate(tuning.plants(), tuning.design(params), threads=threads),
                      file.objectives, file.constraints)  # fmt: skip
    held = evaluate(tuning.plants(holdout=True), tuning.design(params), threads=threads)
    part = {
        "params": params,
        "value": tuned.values,
        "constraints": tuned.violations,
        "feasible": tuned.feasible,
        "holdout": holdout_report(held, file.objectives, file.constraints),
    }
    return part, held


PRIVILEGED = (
    "The tuned design reads the plant's true acceleration (controller.vdot_source = "
    "'plant_acceleration'), a privileged simulation signal no robot has: `robustarm export` "
    'refuses best.toml. To tune a deployable design, add `"controller.vdot_source" = '
    '"difference"` to the tuning file\'s [set].'
)


def _start_breaks(report: dict[str, Any]) -> list[str]:
    """Lines naming each constraint the starting design breaks on the tuning plants, and by how
    much (a constraint's violation is relative to its bound)."""
    start = report.get("start") or {}
    out = []
    for statement, violation in zip(report["constraints"], start.get("constraints") or [],
                                    strict=False):  # fmt: skip
        if violation is not None and violation > 0:
            amount = "on a diverged plant" if violation >= 1e9 else f"by {100 * violation:.3g} %"
            out.append(f"The starting design breaks the constraint {statement} {amount} "
                       "(tuning plants): a best design must do better than the start.")  # fmt: skip
    return [*out, ""] if out else []


def _privileged(experiment_text: str) -> bool:
    import tomllib

    try:
        controller = tomllib.loads(experiment_text).get("controller", {})
    except tomllib.TOMLDecodeError:
        return False
    return (
        controller.get("type") == "robust"
        and controller.get("vdot_source", "plant_acceleration") == "plant_acceleration"
    )


def _summary(tuning: Tuning, report: dict[str, Any]) -> str:
    file = tuning.file
    lines = [f"# Tuning {file.name}", "", file.notes, "", f"Objective: {report['objective']}."]
    for c in report["constraints"]:
        lines.append(f"Constraint: {c}.")
    t = report["trials"]
    lines += [
        "",
        f"{t['in_study']} trials ({t['complete']} complete, {t['failed']} failed, "
        f"{t['feasible']} feasible) with {file.sampler}, {file.samples} plants a trial; the "
        f"best and the start re-evaluated on {file.holdout} hold-out plants.",
        "",
    ]
    lines += _start_breaks(report)
    if report.get("privileged"):
        lines += [PRIVILEGED, ""]
    if report["best"] is None:
        return "\n".join([*lines, "No trial met every constraint: no best design.", ""])
    rows = ["| | start | best |", "|---|---|---|"]

    def fmt(v: Any) -> str:
        return "—" if v is None else (f"{v:.4g}" if isinstance(v, float) else str(v))

    s, b = report["start"], report["best"]
    rows.append(f"| objective, tuning plants | {fmt(s['value'][0])} | {fmt(b['value'][0])} |")
    rows.append(
        f"| objective, hold-out plants | {fmt(s['holdout']['value'][0])} | "
        f"{fmt(b['holdout']['value'][0])} |"
    )
    for name in ("late_max_error", "late_rms_error", "max_torque", "torque_total_variation",
                 "rho_final"):  # fmt: skip
        if name in b["holdout"]["metrics"]:
            sm, bm = s["holdout"]["metrics"][name], b["holdout"]["metrics"][name]
            rows.append(f"| hold-out p95 {name} | {fmt(sm['p95'])} | {fmt(bm['p95'])} |")
    rows.append(f"| hold-out diverged | {s['holdout']['diverged']} | {b['holdout']['diverged']} |")
    params = ", ".join(f"{k} = {fmt(v)}" for k, v in b["params"].items())
    return "\n".join(
        [*lines, *rows, "", f"Best design (trial {report['best_trial']}): {params}.", ""]
    )


VERIFY = 5  # candidates re-run on the hold-out plants, at most, to find one meeting "every"


def _every(part: dict[str, Any], tuning: Tuning) -> bool:
    """Whether the design meets, on every hold-out plant, each constraint marked "every"."""
    held = part["holdout"]["constraints"]
    return all(
        h["met"] for h, c in zip(held, tuning.file.constraints, strict=True) if c.at == "every"
    )


def _verified(tuning: Tuning, study: optuna.Study, front: list[Any], threads: int) -> Any:
    """The best feasible trial that also meets every "every" constraint on the hold-out
    plants, trying the feasible trials in order of score (at most VERIFY of them); the best
    one, flagged by its hold-out report, where none does. None without a feasible trial."""
    import optuna

    if not front:
        return None
    if tuning.file.multi_objective:
        ranked = front
    else:
        sign = 1 if tuning.file.objectives[0].direction == "minimize" else -1
        done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
        ranked = sorted(
            (t for t in done if feasible(t)), key=lambda t: (sign * t.values[0], t.number)
        )
    first = None
    for trial in ranked[:VERIFY]:
        part = _design_part(tuning, trial.params, threads, trial)
        if _every(part[0], tuning) or not any(c.at == "every" for c in tuning.file.constraints):
            return trial, part
        first = first or (trial, part)
    return first


def write_outputs(tuning: Tuning, study: optuna.Study, out: Path, *, threads: int,
                  elapsed: float, quiet: bool) -> dict[str, Any]:  # fmt: skip
    """Score the start and the best, write every output file; returns tuning.json's content."""
    from robustarm.workflows.tune import plots

    file = tuning.file
    front = best_trials(study)
    objective = "; ".join(o.statement() for o in file.objectives)
    start, start_held = _design_part(tuning, None, threads)
    start["params"] = tuning.start
    report: dict[str, Any] = {
        "name": file.name,
        "objective": objective,
        "objectives": [dataclasses.asdict(o) for o in file.objectives],
        "constraints": [c.statement() for c in file.constraints],
        "sampler": file.sampler,
        "seed": file.seed,
        "samples": file.samples,
        "trials": _trials(study),
        "compiled": tuning.compiled,
        "elapsed_s": round(elapsed, 2),
        "best_trial": None,
        "best_params": None,
        "start": start,
        "best": None,
    }
    best_held = None
    written = ["tuning.json", "tuning.toml", "summary.md", "study.sqlite"]
    chosen = _verified(tuning, study, front, threads)
    if chosen is not None:
        trial, (report["best"], best_held) = chosen
        report["best_trial"], report["best_params"] = trial.number, trial.params
        best_text = best_experiment(tuning, trial.params)
        _write(out / "best.toml", best_text)
        written.append("best.toml")
        report["privileged"] = _privileged(best_text)
    if file.multi_objective:
        report["pareto"] = [
            {"trial": t.number, "values": t.values, "params": t.params} for t in front
        ]
    _write(out / "tuning.json", json_text(report))
    _write(out / "tuning.toml", file.text)
    _write(out / "summary.md", _summary(tuning, report))
    o = file.objectives[0]
    written.append(plots.score_figure(study, o, out))
    if file.multi_objective:
        written.append(plots.pareto_figure(study, list(file.objectives), front, out))
    importance = plots.importance_figure(study, out)
    if importance:
        written.append(importance)
    if best_held is not None:
        values = [plant_values(e.metrics, e.diverged, o.metric, o.joints)
                  for e in (start_held, best_held)]  # fmt: skip
        written.append(plots.holdout_figure(values[0], values[1], o, out, file.holdout))
    write_marker(out, written, "tune")
    if not quiet:
        if front:
            print(_summary(tuning, report))
        else:
            print("robustarm tune: no trial met every constraint", file=sys.stderr)
    elif report.get("privileged"):
        print(f"robustarm tune: {PRIVILEGED}", file=sys.stderr)
    return report
