"""What every benchmark case shares: the table row, repeated timing, the spread."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass
class Row:
    target: str
    case: str
    median: float  # the case's figure (unit below)
    spread: str
    unit: str
    baseline: str = ""
    ratio: float | None = None  # case / baseline, or what `ratio_means` says
    ratio_means: str = ""
    goal: str = ""
    met: bool | None = None
    samples: list[float] = field(default_factory=list)


def _times(fn: Callable[[], Any], repeats: int) -> list[float]:
    fn()  # warm up (compiles, caches)
    out = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return out


def _spread(ts: list[float], scale: float = 1e3) -> str:
    return f"{min(ts) * scale:.3g}–{max(ts) * scale:.3g}"


def _row(target: str, case: str, ts: list[float], **kw: Any) -> Row:
    return Row(target, case, float(np.median(ts)) * 1e3, _spread(ts), "ms", samples=ts, **kw)
