"""How much memory a piece of work may ask for: a limit, and a check made before allocating.

The limit is ``ROBUSTARM_MEMORY_LIMIT`` (bytes, or a number with a unit: ``"8 GiB"``,
``"500MB"``) or, by default, half of this machine's physical memory. Work whose estimate
exceeds it is refused with the figure and the way out, instead of a MemoryError halfway (or a
machine that swaps for an hour).
"""

from __future__ import annotations

import os
import re

ENVIRONMENT = "ROBUSTARM_MEMORY_LIMIT"
DEFAULT_FRACTION = 0.5
_UNITS = {"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12, "kib": 2**10,
          "mib": 2**20, "gib": 2**30, "tib": 2**40}  # fmt: skip


def physical_memory() -> int:
    """This machine's physical memory [bytes]."""
    return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def memory_limit() -> int:
    """The most memory [bytes] one run, batch or campaign table may need (see the module)."""
    text = os.environ.get(ENVIRONMENT, "").strip()
    if not text:
        return int(DEFAULT_FRACTION * physical_memory())
    match = re.fullmatch(r"([0-9]+(?:\.[0-9]*)?(?:[eE][0-9]+)?)\s*([A-Za-z]*)", text)
    if match is None or match.group(2).lower() not in _UNITS:
        raise ValueError(
            f"{ENVIRONMENT} = {text[:40]!r}: expected a size in bytes, e.g. 8e9 or '8 GiB'"
        )
    return int(float(match.group(1)) * _UNITS[match.group(2).lower()])


def size_text(n_bytes: float) -> str:
    """A size in words: '7.3 TiB'."""
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n_bytes >= size:
            return f"{n_bytes / size:.3g} {unit}"
    return f"{n_bytes:.0f} B"


def check_memory(what: str, need: float, way_out: str) -> None:
    """Raise ValueError when ``need`` [bytes] exceeds :func:`memory_limit`, saying both
    figures and ``way_out`` (what to change)."""
    limit = memory_limit()
    if need > limit:
        raise ValueError(
            f"{what} would need about {size_text(need)} of memory, over the limit of "
            f"{size_text(limit)} ({ENVIRONMENT}, default half of this machine's); {way_out}"
        )


__all__ = ["check_memory", "memory_limit", "physical_memory", "size_text"]
