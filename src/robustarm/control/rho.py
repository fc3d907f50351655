"""How the robust term's magnitude ρ is chosen: fixed, from the bounds of eq. 3.34, or online.

Each law is an object with ``initial() -> ρ(0)`` and
``update(ρ, *, xi_norm, K_norm, Vdot, dt) -> ρ`` called once per control sample. The update
arithmetic is a kernel (:mod:`robustarm.fast.ops`) that the compiled loop runs too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from robustarm.fast.ops import boundary, kernel


class RhoLaw(Protocol):
    def initial(self) -> float: ...

    def update(
        self, rho: float, *, xi_norm: float, K_norm: float, Vdot: float, dt: float
    ) -> float: ...


@kernel
def bound_rho(
    alpha: float, Q_M: float, Phi: float, B_M: float, xi_norm: float, K_norm: float
) -> float:
    """ρ = (α Q_M + α‖K‖‖ξ‖ + B_M Φ) / (1 − α) (eq. 3.34)."""
    return (alpha * Q_M + alpha * K_norm * xi_norm + B_M * Phi) / (1 - alpha)


@kernel
def adaptive_rho_step(rate: float, rho: float, Vdot: float, dt: float) -> float:
    """ρ_k = ρ_{k−1} + K·T_s when V̇_k > 0, else ρ_{k−1} (explicit Euler of ρ̇ = K·[V̇ > 0])."""
    return rho + rate * dt if Vdot > 0 else rho


@boundary
def rho_update(
    law: Any, rho: float, xi_norm: float, K_norm: float, Vdot: float, dt: float
) -> float:
    """The law's next ρ (here by its object; the compiled loop dispatches on a packed law)."""
    return float(law.update(rho, xi_norm=xi_norm, K_norm=K_norm, Vdot=Vdot, dt=dt))


@dataclass(frozen=True)
class FixedRho:
    """A constant ρ [rad/s²], as in the seed's Fig. 3.7 (ρ = 16)."""

    rho: float

    def __post_init__(self) -> None:
        if not self.rho >= 0:
            raise ValueError(f"rho = {self.rho!r}: expected a non-negative number")

    def initial(self) -> float:
        return float(self.rho)

    def update(self, rho: float, *, xi_norm: float, K_norm: float, Vdot: float, dt: float) -> float:
        return float(self.rho)


@dataclass(frozen=True)
class BoundRho:
    """ρ = (α Q_M + α‖K‖‖ξ‖ + B_M Φ) / (1 − α) (eq. 3.34), re-evaluated every sample.

    alpha : bound on ‖I − B⁻¹B̂‖ (eq. 3.30), 0 ≤ α < 1; Q_M : bound on ‖q̈_d‖ (eq. 3.29)
    [rad/s²]; Phi : bound on ‖ñ‖ (eq. 3.31) [N·m]; B_M : bound on ‖B⁻¹‖ (eq. 3.32) [1/(kg·m²)].
    """

    alpha: float
    Q_M: float
    Phi: float
    B_M: float

    def __post_init__(self) -> None:
        if not 0 <= self.alpha < 1:
            raise ValueError(f"alpha = {self.alpha!r}: expected 0 <= alpha < 1 (eq. 3.30)")
        for name in ("Q_M", "Phi", "B_M"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected a non-negative bound")

    def _rho(self, xi_norm: float, K_norm: float) -> float:
        return bound_rho(self.alpha, self.Q_M, self.Phi, self.B_M, xi_norm, K_norm)

    def initial(self) -> float:
        return self._rho(0.0, 0.0)

    def update(self, rho: float, *, xi_norm: float, K_norm: float, Vdot: float, dt: float) -> float:
        return self._rho(xi_norm, K_norm)


@dataclass(frozen=True)
class AdaptiveRho:
    """The seed's online ρ (end of §3.2): ρ̇ = K while V̇ > 0, else 0.

    rate : K [rad/s³]; rho0 : ρ(0). Integrated per sample: ρ_k = ρ_{k−1} + K·T_s when V̇_k > 0.
    ρ never decreases (the seed's law has no leakage).
    """

    rate: float
    rho0: float = 0.0

    def __post_init__(self) -> None:
        if not self.rate >= 0:
            raise ValueError(f"rate = {self.rate!r}: expected a non-negative number (K)")
        if not self.rho0 >= 0:
            raise ValueError(f"rho0 = {self.rho0!r}: expected a non-negative number")

    def initial(self) -> float:
        return float(self.rho0)

    def update(self, rho: float, *, xi_norm: float, K_norm: float, Vdot: float, dt: float) -> float:
        return adaptive_rho_step(self.rate, rho, Vdot, dt)
