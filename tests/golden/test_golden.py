"""Every bundled experiment gives the numbers it gave before the restructuring, to 1e-12.

The record (experiments.json) was written by record.py before any code moved; an intended change
of behaviour re-records it in its own commit, saying why.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

_RECORD_PY = Path(__file__).with_name("record.py")
_spec = importlib.util.spec_from_file_location("golden_record", _RECORD_PY)
assert _spec is not None and _spec.loader is not None
record = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(record)

RECORDED: dict[str, dict[str, Any]] = json.loads(record.RECORD.read_text(encoding="utf-8"))
RTOL = 1e-12


def _numbers(value: Any) -> np.ndarray:
    items = value if isinstance(value, list) else [value]
    return np.array([float(v) for v in items])  # "nan"/"inf" strings read back as floats


def test_the_record_covers_every_bundled_experiment() -> None:
    assert sorted(RECORDED) == sorted(key for key, *_ in record.cases())


@pytest.mark.slow
@pytest.mark.parametrize(("key", "name", "engine", "t_final"), record.cases())
def test_unchanged(key: str, name: str, engine: str, t_final: float | None) -> None:
    now = record.summarize(record.run(name, engine=engine, t_final=t_final))
    before = RECORDED[key]
    assert sorted(now) == sorted(before), key
    for field, old in before.items():
        new = now[field]
        if old is None or isinstance(old, bool) or (isinstance(old, str) and not _numeric(old)):
            assert new == old, f"{key} {field}: {new!r} != {old!r}"
            continue
        a, b = _numbers(new), _numbers(old)
        assert a.shape == b.shape, f"{key} {field}"
        same = np.isclose(a, b, rtol=RTOL, atol=1e-300) | (np.isnan(a) & np.isnan(b))
        assert same.all(), f"{key} {field}: {a} != {b}"


def _numeric(text: str) -> bool:
    """ "nan" and "inf" are how record.py writes non-finite numbers into JSON."""
    try:
        float(text)
    except ValueError:
        return False
    return True
