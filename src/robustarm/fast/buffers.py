"""The output memory of single compiled runs, used again once no array of a Result needs it.

A 10 s two-link run writes about 1 MB of series. Fresh memory of that size is mapped by the
C library on each run and handed back when the run's Result is dropped, so every run first
page-faults its outputs in: measured 0.5-0.8 ms of a 4.4 ms C loop on the 2-core machine
(2026-12-21; the same loop writing into memory it had written before took the 4.4 ms). A
spare block is therefore kept here and handed to the next run that fits in it, but only
once nothing refers to it any more: every array of a Result is a view of its block (NumPy
views keep their base alive), so the block's reference count says whether a Result, or any
array taken from one, is still alive. A block in use is out of the pool (a lock), so two
threads never share one.
"""

from __future__ import annotations

import sys
import threading

import numpy as np

from robustarm.types import Array

SPARE_BYTES = 32 << 20  # the largest block kept between runs
SPARE_BLOCKS = 2  # blocks kept: a loop that holds the last Result while it makes the next

_lock = threading.Lock()
_spare: list[Array] = []


def _unused(i: int) -> bool:
    """Nothing but the pool refers to block i (the list's reference and the argument's)."""
    return sys.getrefcount(_spare[i]) == 2


def block(size: int) -> Array:
    """A float64 array of ``size`` values (uninitialised): a spare block's front where one
    is free and large enough, else new memory. Give it back with :func:`keep`."""
    with _lock:
        for i in range(len(_spare)):
            if _spare[i].size >= size and _unused(i):
                return _spare.pop(i)[:size]  # a view: its base is the block
    return np.empty(size)


def keep(values: Array) -> None:
    """Offer the block behind ``values`` (:func:`block`'s answer) to later runs; the arrays
    made from it stay valid, and it is not handed out again while any of them is alive."""
    whole = values if values.base is None else values.base
    if not isinstance(whole, np.ndarray) or whole.nbytes > SPARE_BYTES:
        return
    with _lock:
        if any(b is whole for b in _spare):
            return
        _spare.append(whole)
        while len(_spare) > SPARE_BLOCKS:
            _spare.pop(0)  # the oldest: its memory goes back when its last Result does


__all__ = ["block", "keep"]
