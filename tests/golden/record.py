"""Record (or compare against) the metrics of every bundled experiment: the restructuring's net.

``python tests/golden/record.py`` writes ``tests/golden/experiments.json``: for each bundled
experiment (every ``robustarm reproduce`` run among them) its run's metrics and a few summaries
of its series, on the default engine. ``tests/golden/test_golden.py`` compares a fresh run with
the record, so a change that moves code must leave every number as it was.

"As it was" means within what the run itself cannot hold fixed. Laws whose control is
discontinuous (ε = 0, sign functions, ρ stepping while V̇ > 0) amplify a last-bit difference —
the BLAS kernel a CPU selects, a NumPy that sums in another order — into differences far above
rounding (7e-11 relative in a control effort on an AVX-512 CPU; one ρ step of K·T_s where V̇
crosses 0 a sample earlier). ``python tests/golden/record.py --sensitivity`` measures each case's
own amplification: it reruns the case with q0 moved by one unit in the last place (up, then down)
and under OpenBLAS's other kernels for this CPU (:data:`OTHER_BLAS`, each in its own process),
and writes the largest change of every number to ``sensitivity.json``. A number passes within
max(1e-12 relative, MARGIN × that change): another CPU or a new BLAS passes, a change of
behaviour — which moves the numbers by far more than last bits do — fails (test_golden.py's last
test changes one law's constant by one part in a million).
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
SENSITIVITY = HERE / "sensitivity.json"
RTOL = 1e-12
MARGIN = 10.0
"""How far beyond the measured spread a number may move: the spread shows the case's
amplification; the margin covers last-bit differences that land elsewhere in the run."""
OTHER_BLAS = ("Prescott", "Nehalem", "Sandybridge")
"""OpenBLAS kernels (OPENBLAS_CORETYPE) that any x86-64 CPU runs, besides the one it picks."""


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


def run(
    name: str, *, engine: str, t_final: float | None = None, nudge: float = 0.0, config: Any = None
) -> Any:
    """A bundled experiment's Result on ``engine`` (its own t_final unless given).

    nudge : ±1 moves every q0 one unit in the last place (at the scale of 1 rad for q0 = 0)
    up or down; config : the experiment itself, where a test changes it.
    """
    import dataclasses

    from robustarm.config import load_experiment
    from robustarm.config.builders import build
    from robustarm.experiments import bundled_experiments
    from robustarm.simulate import run_simulation

    if config is None:
        config = load_experiment(bundled_experiments()[name])
    if t_final is not None:
        sim = dataclasses.replace(config.simulation, t_final=t_final)
        config = dataclasses.replace(config, simulation=sim)
    e = build(config)
    options = e.options
    if nudge:
        q0, _ = options.initial_state(e.plant.n)
        q0 = q0 + nudge * np.spacing(np.maximum(np.abs(q0), 1.0))
        options = dataclasses.replace(options, q0=q0)
    return run_simulation(e.plant, e.controller, e.trajectory, options, engine=engine)


def cases() -> list[tuple[str, str, str, float | None]]:
    """(key, experiment, engine, t_final) of every recorded run."""
    from robustarm.experiments import bundled_experiments

    names = sorted(bundled_experiments())
    return [(f"{n}/auto", n, "auto", None) for n in names] + [
        (f"{n}/reference_2s", n, "reference", REFERENCE_T_FINAL) for n in names
    ]


def numbers(value: Any) -> np.ndarray:
    items = value if isinstance(value, list) else [value]
    return np.array([float(v) for v in items])  # "nan"/"inf" strings read back as floats


def is_number(value: Any) -> bool:
    """Numbers and lists of them ("nan" and "inf" are how non-finite ones are written)."""
    if value is None or isinstance(value, bool):
        return False
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return False
    return True


def spread(rows: list[dict[str, Any]]) -> dict[str, list[float]]:
    """The largest |change| of every number between rows[0] and the others (NaN → inf)."""
    base = rows[0]
    out: dict[str, list[float]] = {}
    for field, value in base.items():
        if not is_number(value):
            continue
        a = numbers(value)
        worst = np.zeros(a.shape)
        for row in rows[1:]:
            b = numbers(row[field])
            both_nan = np.isnan(a) & np.isnan(b)
            with np.errstate(invalid="ignore"):
                d = np.where(both_nan | (a == b), 0.0, np.abs(a - b))
            worst = np.maximum(worst, np.nan_to_num(d, nan=np.inf))
        out[field] = [float(w) for w in worst]
    return out


def mismatches(
    now: dict[str, Any], before: dict[str, Any], sensitivity: dict[str, list[float]]
) -> list[str]:
    """The fields of ``now`` that differ from ``before`` by more than the case allows."""
    if sorted(now) != sorted(before):
        return [f"fields {sorted(now)} != {sorted(before)}"]
    out = []
    for field, old in before.items():
        new = now[field]
        if not is_number(old):
            if new != old:
                out.append(f"{field}: {new!r} != {old!r}")
            continue
        a, b = numbers(new), numbers(old)
        if a.shape != b.shape:
            out.append(f"{field}: shape {a.shape} != {b.shape}")
            continue
        nudged = numbers(sensitivity[field]) if field in sensitivity else np.zeros(b.shape)
        allowed = np.maximum(RTOL * np.abs(b), MARGIN * nudged)
        with np.errstate(invalid="ignore"):
            same = (np.abs(a - b) <= allowed) | (a == b) | (np.isnan(a) & np.isnan(b))
        same |= np.isinf(allowed)  # the measured spread itself went from a number to NaN
        if not same.all():
            worst = np.nanmax(np.where(same, 0.0, np.abs(a - b) / np.maximum(allowed, 1e-300)))
            out.append(f"{field}: {a} != {b} ({worst:.3g}× the allowed difference)")
    return out


def measure_sensitivity() -> dict[str, dict[str, list[float]]]:
    """Each case's spread under a one-ulp nudge of q0 and OpenBLAS's other kernels (see the
    module's text); the other kernels run two processes at a time, beside the nudges."""
    import os
    import subprocess
    from concurrent.futures import ThreadPoolExecutor

    def other_blas(coretype: str) -> dict[str, dict[str, Any]]:
        env = {**os.environ, "OPENBLAS_CORETYPE": coretype}
        done = subprocess.run(
            [sys.executable, __file__, "--summaries"],
            env=env, capture_output=True, text=True, check=True,
        )  # fmt: skip
        return dict(json.loads(done.stdout))

    with ThreadPoolExecutor(1) as pool:
        others = [pool.submit(other_blas, coretype) for coretype in OTHER_BLAS]
        rows = {
            key: [
                summarize(run(name, engine=engine, t_final=t_final, nudge=nudge))
                for nudge in (0.0, 1.0, -1.0)
            ]
            for key, name, engine, t_final in cases()
        }
        for future in others:
            for key, row in future.result().items():
                rows[key].append(row)
    out = {key: spread(rows[key]) for key in rows}
    for key, fields in out.items():
        print(f"{key}: {max((max(v) for v in fields.values()), default=0.0):.3g}", file=sys.stderr)
    return out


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
    if sys.argv[1:] == ["--summaries"]:  # for measure_sensitivity: this process's numbers
        print(
            json.dumps({k: {f: _clean(v) for f, v in row.items()} for k, row in compute().items()})
        )
        return
    if sys.argv[1:] == ["--sensitivity"]:
        measured = measure_sensitivity()
        clean = {key: {k: _clean(v) for k, v in row.items()} for key, row in measured.items()}
        SENSITIVITY.write_text(json.dumps(clean, indent=1, sort_keys=True) + "\n", "utf-8")
        print(f"wrote {SENSITIVITY} ({len(measured)} cases)", file=sys.stderr)
        return
    record = {name: {k: _clean(v) for k, v in row.items()} for name, row in compute().items()}
    RECORD.write_text(json.dumps(record, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {RECORD} ({len(record)} experiments)", file=sys.stderr)


if __name__ == "__main__":
    main()
