"""Fixed-step integration of the plant between control samples.

The RK4 arithmetic is two elementwise kernels, :func:`rk4_stage` and :func:`rk4_combine`, that
:func:`rk4_step` applies to whole arrays and the compiled loop applies to each component
(:mod:`robustarm.kernels`), so both engines round the same way.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from robustarm.kernels import kernel
from robustarm.types import Array


@kernel
def rk4_stage(x: Any, c: Any, k: Any) -> Any:
    """The argument of an intermediate stage, x + c·k (c = h/2 or h)."""
    return x + c * k


@kernel
def rk4_combine(x: Any, h: Any, k1: Any, k2: Any, k3: Any, k4: Any) -> Any:
    """x + h/6 (k1 + 2 k2 + 2 k3 + k4)."""
    return x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)


def rk4_step(f: Callable[[Array], Array], x: Array, h: float) -> Array:
    """One classical Runge–Kutta step of ẋ = f(x) over h [s] (the input is held: ZOH)."""
    k1 = f(x)
    k2 = f(rk4_stage(x, 0.5 * h, k1))
    k3 = f(rk4_stage(x, 0.5 * h, k2))
    k4 = f(rk4_stage(x, h, k3))
    return rk4_combine(x, h, k1, k2, k3, k4)


def rk4_step_timed(f: Callable[[float, Array], Array], t: float, x: Array, h: float) -> Array:
    """One classical Runge–Kutta step of ẋ = f(t, x) from t over h [s].

    The state arithmetic is :func:`rk4_step`'s, stage for stage, so a time-invariant f gives
    the same numbers; the time enters only where the plant has an input of its own (a
    disturbance τ_d(t)), evaluated at the stage times t, t + h/2, t + h/2, t + h.
    """
    k1 = f(t, x)
    k2 = f(t + 0.5 * h, rk4_stage(x, 0.5 * h, k1))
    k3 = f(t + 0.5 * h, rk4_stage(x, 0.5 * h, k2))
    k4 = f(t + h, rk4_stage(x, h, k3))
    return rk4_combine(x, h, k1, k2, k3, k4)
