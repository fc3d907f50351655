"""The compiled engine: the closed loop as generated C, single runs and batches.

:func:`robustarm.simulate.simulate` dispatches here by itself (``engine="auto"``) when the
plant and the controller have a C form (:func:`compiled_support`); :func:`simulate_batch` runs a
batch of perturbed plants over the machine's cores. The controller's part of the loop is the
library ``robustarm export`` writes (:mod:`robustarm.codegen`); the loop around it:
:mod:`.loop_c`; building and caching: :mod:`.toolchain`.
"""

from __future__ import annotations

from typing import Any

__all__ = ["BatchResult", "compiled_support", "simulate_batch"]


def __getattr__(name: str) -> Any:
    if name in ("BatchResult", "simulate_batch"):
        from robustarm.fast import batch

        return getattr(batch, name)
    if name == "compiled_support":
        from robustarm.fast import packing

        return packing.compiled_support
    raise AttributeError(f"module 'robustarm.fast' has no attribute {name!r}")
