"""Fast paths: the compiled closed loop (numba) and batches of runs.

:func:`robustarm.simulate.simulate` dispatches here by itself (``engine="auto"``) when the
plant's model and the controller have compiled implementations; :func:`simulate_batch` runs a
batch of perturbed plants in parallel. How one implementation of each model and law serves both
the NumPy objects and the compiled loop: :mod:`robustarm.kernels`. numba is imported only when
a compiled run is first asked for.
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
