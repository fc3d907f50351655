"""Every bundled experiment gives the numbers it gave before the restructuring.

The record (experiments.json) was written by record.py before any code moved; an intended change
of behaviour re-records it in its own commit, saying why. Each number may move by 1e-12 relative,
or by MARGIN times what a one-ulp nudge of the initial state moves it (sensitivity.json, measured
by ``record.py --sensitivity``): laws with discontinuous control amplify the last bits that a CPU's
BLAS kernel or a NumPy release changes, and no lock holds those. A real change still fails: the
last test changes one law's constant by one part in a million.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

_RECORD_PY = Path(__file__).with_name("record.py")
_spec = importlib.util.spec_from_file_location("golden_record", _RECORD_PY)
assert _spec is not None and _spec.loader is not None
record = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(record)

RECORDED: dict[str, dict[str, Any]] = json.loads(record.RECORD.read_text(encoding="utf-8"))
SENSITIVITY: dict[str, dict[str, Any]] = json.loads(record.SENSITIVITY.read_text(encoding="utf-8"))


def test_the_record_covers_every_bundled_experiment() -> None:
    keys = sorted(key for key, *_ in record.cases())
    assert sorted(RECORDED) == keys
    assert sorted(SENSITIVITY) == keys


@pytest.mark.slow
@pytest.mark.parametrize(("key", "name", "engine", "t_final"), record.cases())
def test_unchanged(key: str, name: str, engine: str, t_final: float | None) -> None:
    now = record.summarize(record.run(name, engine=engine, t_final=t_final))
    assert record.mismatches(now, RECORDED[key], SENSITIVITY[key]) == [], key


def test_a_changed_constant_fails_even_where_rounding_is_amplified() -> None:
    """ρ = 16 → 16.000016 in the fixed-ρ unit-vector law (ε = 0: the most amplifying case)."""
    from robustarm.config import load_experiment
    from robustarm.experiments import bundled_experiments

    key, name = "seed_fixed_rho16/reference_2s", "seed_fixed_rho16"
    config = load_experiment(bundled_experiments()[name])
    rho = dataclasses.replace(config.controller.rho, value=config.controller.rho.value * (1 + 1e-6))
    config = dataclasses.replace(config, controller=dataclasses.replace(config.controller, rho=rho))
    now = record.summarize(record.run(name, engine="reference", t_final=2.0, config=config))
    changed = record.mismatches(now, RECORDED[key], SENSITIVITY[key])
    # Not only ρ itself: the tracking it produces moves beyond what a last bit explains.
    moved = {line.split(":")[0] for line in changed}
    assert {"metric.max_error", "metric.late_max_error", "metric.max_torque"} <= moved, changed
