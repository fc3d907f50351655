"""The output memory of single compiled runs, used again once no array of a Result needs it.

A 10 s two-link run writes about 1 MB of series. Fresh memory of that size is mapped by the
C library on each run and handed back when the run's Result is dropped, so every run first
page-faulted its outputs in: measured 0.5-0.8 ms of a 4.4 ms C loop on the 2-core machine
(2026-12-21; the same loop writing into memory it had written before took the 4.4 ms). A
spare block is therefore kept here and handed to the next run that fits it closely (at most
twice its size: a kept short Result does not hold a long run's block), but only once nothing
refers to it any more: a Result's t, series and signals are views of its block (NumPy views
keep their base alive; its references are views of the shared samples instead), so the
block's reference count says whether a Result, or any array taken from one, is still alive.
A block in use is out of the pool (a lock), so two threads never share one; a forked child
starts with an empty pool. Where the interpreter has no reference counts (PyPy), every run
gets new memory.
"""

from __future__ import annotations

import os
import sys
import threading

import numpy as np

from robustarm.types import Array

SPARE_BYTES = 32 << 20  # the largest block kept between runs
SPARE_BLOCKS = 2  # blocks kept: a loop that holds the last Result while it makes the next
SLACK = 2  # a block serves a run of at least 1/SLACK of its size

_lock = threading.Lock()
_spare: list[Array] = []
_counts = getattr(sys, "getrefcount", None)


def _forked() -> None:
    global _lock
    _lock = threading.Lock()  # another thread may have held it at the fork
    _spare.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forked)


def _unused(i: int) -> bool:
    """Nothing but the pool refers to block i (the list's reference and the argument's)."""
    return _counts is not None and _counts(_spare[i]) == 2


def block(size: int) -> Array:
    """A float64 array of ``size`` values (uninitialised): the front of the smallest free spare
    block that fits (within :data:`SLACK`), else new memory. Give it back with :func:`keep`."""
    with _lock:
        # by index: a name bound to a block would count as one more reference to it
        fits = [i for i in range(len(_spare)) if size <= _spare[i].size <= SLACK * size]
        fits = [i for i in fits if _unused(i)]
        if fits:
            best = min(fits, key=lambda i: _spare[i].size)
            return _spare.pop(best)[:size]  # a view: its base is the block
    return np.empty(size)


def keep(values: Array) -> None:
    """Offer the block behind ``values`` (:func:`block`'s answer) to later runs; the arrays
    made from it stay valid, and it is not handed out again while any of them is alive. Only
    a 1-D float64 array that owns its memory is kept (nothing of a user's: a view of a buffer
    or a memory map is not)."""
    whole = values if values.base is None else values.base
    if (
        type(whole) is not np.ndarray
        or not whole.flags.owndata
        or whole.ndim != 1
        or whole.dtype != np.float64
        or whole.nbytes > SPARE_BYTES
    ):
        return
    with _lock:
        if any(b is whole for b in _spare):
            return
        _spare.append(whole)
        while len(_spare) > SPARE_BLOCKS:
            _spare.pop(0)  # the oldest: its memory goes back when its last Result does


__all__ = ["block", "keep"]
