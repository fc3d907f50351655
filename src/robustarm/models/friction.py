"""Joint friction of eq. 2.48: viscous F_v q̇ plus Coulomb F_s sgn(q̇)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.types import Array


@dataclass(frozen=True)
class Friction:
    """Diagonal friction coefficients, one per joint.

    viscous : (n,) F_v [N·m·s/rad]; coulomb : (n,) F_s [N·m]. Empty tuples mean no friction.
    """

    viscous: tuple[float, ...] = ()
    coulomb: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name in ("viscous", "coulomb"):
            values = getattr(self, name)
            object.__setattr__(self, name, tuple(float(v) for v in values))
            if any(v < 0 for v in getattr(self, name)):
                raise ValueError(f"friction.{name} = {values!r}: expected non-negative values")

    def check_size(self, n: int) -> None:
        """Raise if a coefficient list is neither empty nor of length n."""
        for name in ("viscous", "coulomb"):
            size = len(getattr(self, name))
            if size not in (0, n):
                raise ValueError(f"friction.{name} has {size} values: expected 0 or {n}")

    def __call__(self, dq: Array) -> Array:
        """F_v q̇ + F_s sgn(q̇) : (..., n)."""
        dq = np.asarray(dq, dtype=float)
        tau = np.zeros_like(dq)
        if self.viscous:
            tau = tau + np.asarray(self.viscous) * dq
        if self.coulomb:
            tau = tau + np.asarray(self.coulomb) * np.sign(dq)
        return tau
