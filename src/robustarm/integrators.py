"""Fixed-step integration of the plant between control samples."""

from __future__ import annotations

from collections.abc import Callable

from robustarm.models.base import Array


def rk4_step(f: Callable[[Array], Array], x: Array, h: float) -> Array:
    """One classical Runge–Kutta step of ẋ = f(x) over h [s] (the input is held: ZOH)."""
    k1 = f(x)
    k2 = f(x + 0.5 * h * k1)
    k3 = f(x + 0.5 * h * k2)
    k4 = f(x + h * k3)
    return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
