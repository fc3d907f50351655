"""The figures of issue #15's "done when": robustarm tune on the two-link ±30 % set and the Panda.

    python benchmarks/tune_cases.py [--case two_link_30pct|panda_20pct|payload|scara|all]
                                    [--out DIR] [--threads N]

Runs each shipped tuning file (``robustarm/experiments/tuning``) into DIR/CASE with its own
budget (the files set trials and a timeout), times it, and prints from DIR/CASE/tuning.json the
start's and the best design's figures on the same hold-out plants: p95 of the late max error
(worst joint) and its ratio, p95 of the peak torque and of the torque's total variation per
joint, divergences, and whether the issue's criteria hold:

* two_link_30pct: p95 late max error at least 2× lower, p95 peak torque and p95 torque total
  variation (each joint) no higher, in under 5 minutes;
* panda_20pct: p95 late max error at least 5× lower, peak torque within the Panda's joint
  limits on every hold-out plant.

The machine's load (os.getloadavg) is printed before and after: the figures are wall-clock
times on a shared machine. Not part of the tests: each case takes minutes.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

from robustarm.workflows.tune import load_tuning, tune
from robustarm.workflows.tune.shipped import resolve_tuning, shipped_tunings

PANDA_LIMITS = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)  # [N·m], Franka's joint torque limits
CRITERIA = {"two_link_30pct": 2.0, "panda_20pct": 5.0}  # the error ratio each case must reach


def _p95(part: dict[str, Any], metric: str) -> tuple[float | None, list[float | None]]:
    entry = part["holdout"]["metrics"][metric]
    return entry["p95"], entry.get("per_joint", {}).get("p95", [])


def figures(case: str, report: dict[str, Any], seconds: float) -> dict[str, Any]:
    """The comparison the issue asks for, from tuning.json."""
    start, best = report["start"], report["best"]
    if best is None:
        return {"case": case, "seconds": seconds, "best": None}
    e0, _ = _p95(start, "late_max_error")
    e1, _ = _p95(best, "late_max_error")
    out: dict[str, Any] = {
        "case": case,
        "seconds": round(seconds, 1),
        "trials": report["trials"],
        "holdout_plants": best["holdout"]["size"],
        "p95_late_max_error": {"start": e0, "best": e1},
        "error_ratio": (e0 / e1) if e0 and e1 else None,
        "diverged": {"start": start["holdout"]["diverged"], "best": best["holdout"]["diverged"]},
    }
    for metric in ("max_torque", "torque_total_variation"):
        s, sj = _p95(start, metric)
        b, bj = _p95(best, metric)
        out[f"p95_{metric}"] = {"start": s, "best": b, "start_joints": sj, "best_joints": bj}
        out[f"{metric}_no_higher"] = all(
            x is not None and y is not None and y <= x for x, y in zip(sj, bj, strict=True)
        )
    ratio = out["error_ratio"] or 0.0
    out["criteria_met"] = ratio >= CRITERIA.get(case, 1.0)
    if case == "two_link_30pct":
        out["criteria_met"] &= (
            out["max_torque_no_higher"] and out["torque_total_variation_no_higher"]
        )
        out["criteria_met"] &= seconds < 300
    if case == "panda_20pct":
        worst = best["holdout"]["metrics"]["max_torque"]["per_joint"]["max"]
        out["worst_torque_joints"] = worst
        out["within_limits"] = all(
            w is not None and w <= m for w, m in zip(worst, PANDA_LIMITS, strict=True)
        )
        out["criteria_met"] &= out["within_limits"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--case", default="two_link_30pct",
                        choices=[*shipped_tunings(), "all"])  # fmt: skip
    parser.add_argument("--out", type=Path, default=Path("tune-bench"))
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args()
    cases = list(shipped_tunings()) if args.case == "all" else [args.case]
    results = []
    for case in cases:
        load = os.getloadavg()
        started = time.monotonic()
        outcome = tune(load_tuning(resolve_tuning(case)), args.out / case, threads=args.threads,
                       quiet=True)  # fmt: skip
        seconds = time.monotonic() - started
        result = figures(case, outcome.report, seconds)
        result["load_before"], result["load_after"] = load, os.getloadavg()
        results.append(result)
        print(json.dumps(result, indent=1))
    (args.out / "figures.json").write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
