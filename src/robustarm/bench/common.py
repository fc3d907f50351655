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


def _paired_times(
    fn: Callable[[], Any], baseline: Callable[[], Any], repeats: int
) -> tuple[list[float], list[float], float]:
    """``fn``'s and ``baseline``'s times taken in alternation, and the median of the pairs'
    ratios: this machine's speed drifts by up to 1.4× within minutes (2026-12-21), and times
    taken one block after the other carry that drift into their ratio; a pair shares it."""
    fn()
    baseline()
    ours, theirs = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        middle = time.perf_counter()
        baseline()
        ours.append(middle - start)
        theirs.append(time.perf_counter() - middle)
    return ours, theirs, float(np.median(np.array(ours) / np.array(theirs)))


def _spread(ts: list[float], scale: float = 1e3) -> str:
    return f"{min(ts) * scale:.3g}–{max(ts) * scale:.3g}"


def _row(target: str, case: str, ts: list[float], **kw: Any) -> Row:
    return Row(target, case, float(np.median(ts)) * 1e3, _spread(ts), "ms", samples=ts, **kw)
