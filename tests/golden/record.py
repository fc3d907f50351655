"""Record (or compare against) the metrics of every bundled experiment: the restructuring's net.

``python tests/golden/record.py`` writes ``tests/golden/experiments.json``: for each bundled
experiment (every ``robustarm reproduce`` run among them) its run's metrics and a few summaries
of its series, on the default engine. ``tests/golden/test_golden.py`` compares a fresh run with
the record to 1e-12 (relative), so a change that moves code must leave every number as it was.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).parent
RECORD = HERE / "experiments.json"


def summarize(result: Any) -> dict[str, Any]:
    """The run's metrics and fingerprints of its series (sums, final values, norms)."""
    out: dict[str, Any] = {}
    for key, value in result.metrics().items():
        if isinstance(value, (bool, str)) or value is None:
            out[f"metric.{key}"] = value
        else:
            out[f"metric.{key}"] = np.asarray(value, dtype=float).ravel().tolist()
    series = {"q": result.q, "dq": result.dq, "tau": result.tau, **result.signals}
    for key, value in sorted(series.items()):
        a = np.asarray(value, dtype=float)
        a = a.reshape(a.shape[0], -1)
        out[f"series.{key}.final"] = a[-1].tolist()
        out[f"series.{key}.sum"] = a.sum(axis=0).tolist()
        out[f"series.{key}.sumsq"] = (a * a).sum(axis=0).tolist()
    out["samples"] = int(result.t.shape[0])
    out["diverged"] = bool(result.diverged)
    return out


REFERENCE_T_FINAL = 2.0
"""The reference loop is also recorded, over the first 2 s, for every experiment."""


def run(name: str, *, engine: str, t_final: float | None = None) -> Any:
    """A bundled experiment's Result on ``engine`` (its own t_final unless given)."""
    import dataclasses

    from robustarm.config import load_experiment
    from robustarm.config.builders import build
    from robustarm.experiments import bundled_experiments
    from robustarm.simulate import run_simulation

    config = load_experiment(bundled_experiments()[name])
    if t_final is not None:
        sim = dataclasses.replace(config.simulation, t_final=t_final)
        config = dataclasses.replace(config, simulation=sim)
    e = build(config)
    return run_simulation(e.plant, e.controller, e.trajectory, e.options, engine=engine)


def cases() -> list[tuple[str, str, str, float | None]]:
    """(key, experiment, engine, t_final) of every recorded run."""
    from robustarm.experiments import bundled_experiments

    names = sorted(bundled_experiments())
    return [(f"{n}/auto", n, "auto", None) for n in names] + [
        (f"{n}/reference_2s", n, "reference", REFERENCE_T_FINAL) for n in names
    ]


def compute() -> dict[str, dict[str, Any]]:
    return {
        key: summarize(run(name, engine=engine, t_final=t_final))
        for key, name, engine, t_final in cases()
    }


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def main() -> None:
    record = {name: {k: _clean(v) for k, v in row.items()} for name, row in compute().items()}
    RECORD.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {RECORD} ({len(record)} experiments)", file=sys.stderr)


if __name__ == "__main__":
    main()
