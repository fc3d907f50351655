"""How the robust term's magnitude ρ is chosen: fixed, from the bounds of eq. 3.34, or online.

Each law is an object with ``initial() -> ρ(0)`` and
``update(ρ, *, xi_norm, z_norm, K_norm, Vdot, dt) -> ρ`` called once per control sample
(xi_norm = ‖ξ‖, z_norm = ‖z‖ with z = DᵀQξ). The update arithmetic is a kernel
(:mod:`robustarm.kernels`) that the compiled loop runs too. :class:`AdaptiveRho` carries the
standard robust-adaptive modifications (dead zone, leakage, projection) as options; see
docs/rho_laws.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from robustarm.kernels import boundary, kernel


class RhoLaw(Protocol):
    def initial(self) -> float: ...

    def update(
        self, rho: float, *, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
    ) -> float: ...


@kernel
def bound_rho(
    alpha: float, Q_M: float, Phi: float, B_M: float, xi_norm: float, K_norm: float
) -> float:
    """ρ = (α Q_M + α‖K‖‖ξ‖ + B_M Φ) / (1 − α) (eq. 3.34)."""
    return (alpha * Q_M + alpha * K_norm * xi_norm + B_M * Phi) / (1 - alpha)


@kernel
def adaptive_rho_step(
    rate: float,
    rho0: float,
    dead_zone: float,
    vdot_threshold: float,
    leakage: float,
    rho_max: float,
    rho: float,
    z_norm: float,
    Vdot: float,
    dt: float,
) -> float:
    """One sample of ρ̇ = K·[V̇ > V̇_th and ‖z‖ ≥ z_0] − σ(ρ − ρ0), projected onto [0, ρ_max].

    Explicit Euler over the sample T_s = dt, as the seed's ρ̇ = K·[V̇ > 0]:
    ρ_k = min(ρ_max, max(0, ρ_{k−1} + K·T_s·[adapt_k] − min(σT_s, 1)·(ρ_{k−1} − ρ0))), with
    adapt_k read from this sample's V̇_k and ‖z_k‖ and the leak from the previous ρ. The leak
    factor σT_s is capped at 1 (the whole excess over ρ0 leaks in one sample at most) because
    explicit Euler of the leak alone overshoots ρ0 for σT_s > 1 and diverges for σT_s > 2.
    With z_0 = 0, V̇_th = 0, σ = 0, ρ_max = ∞ this is the seed's ρ_k = ρ_{k−1} + K·T_s when
    V̇_k > 0, bit for bit.
    """
    # ‖z‖ ≥ z_0 is the unit vector's own "outside the layer" test (eq. 3.41) when z_0 = ε.
    step = rate * dt if Vdot > vdot_threshold and z_norm >= dead_zone else 0.0
    if leakage > 0:
        step -= min(leakage * dt, 1.0) * (rho - rho0)
    return min(rho_max, max(0.0, rho + step))


@boundary
def rho_update(
    law: Any, rho: float, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
) -> float:
    """The law's next ρ (here by its object; the compiled loop dispatches on a packed law)."""
    return float(law.update(rho, xi_norm=xi_norm, z_norm=z_norm, K_norm=K_norm, Vdot=Vdot, dt=dt))


@dataclass(frozen=True)
class FixedRho:
    """A constant ρ [rad/s²], as in the seed's Fig. 3.7 (ρ = 16)."""

    rho: float

    def __post_init__(self) -> None:
        if not self.rho >= 0:
            raise ValueError(f"rho = {self.rho!r}: expected a non-negative number")

    def initial(self) -> float:
        return float(self.rho)

    def update(
        self, rho: float, *, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
    ) -> float:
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

    def update(
        self, rho: float, *, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
    ) -> float:
        return self._rho(xi_norm, K_norm)


@dataclass(frozen=True)
class AdaptiveRho:
    """The seed's online ρ (end of §3.2), ρ̇ = K while V̇ > 0, with the standard modifications.

    rate : K [rad/s³]; rho0 : ρ(0) [rad/s²]. The seed's law alone never lets ρ decrease, so
    with a boundary layer (eq. 3.41), where V̇ > 0 keeps recurring inside the layer, ρ grows
    without end. The options below, each off by default (the seed's law bit for bit), are the
    textbook cures for that parameter drift:

    * dead_zone : z_0 (‖z‖'s unit, set by P), adapt only while ‖z‖ ≥ z_0 (z = DᵀQξ); z_0 = ε
      stops adapting inside the boundary layer, where the error the layer allows is no evidence
      that ρ is too small. vdot_threshold : V̇_th (V's unit per second), adapt only while
      V̇ > V̇_th (the seed's V̇ > 0 is V̇_th = 0). Dead zone: Peterson & Narendra, IEEE TAC 27
      (1982) 1161; Ioannou & Sun, *Robust Adaptive Control* (1996) ch. 8, "dead zone" (§8.4 and
      §8.5); Slotine & Li, *Applied Nonlinear Control* (1991) ch. 8, "robustness of adaptive
      control systems".
    * leakage : σ [1/s], ρ̇ = K·[adapt] − σ(ρ − ρ0), so ρ relaxes back towards ρ0 while it is
      not adapting (σ-modification: Ioannou & Kokotović, *Adaptive Systems with Reduced
      Models*, Springer LNCIS 47, 1983; Ioannou & Sun ch. 8, "leakage" (§8.4 and §8.5)).
    * rho_max : ρ_max [rad/s²], ρ is projected (clamped) onto [0, ρ_max] each sample
      (parameter projection onto a known bound: Ioannou & Sun ch. 8, "parameter projection"
      (§8.4 and §8.5)).

    Integrated per sample by explicit Euler, as the seed's law: see :func:`adaptive_rho_step`.
    """

    rate: float
    rho0: float = 0.0
    dead_zone: float = 0.0
    vdot_threshold: float = 0.0
    leakage: float = 0.0
    rho_max: float = float("inf")

    def __post_init__(self) -> None:
        if not self.rate >= 0:
            raise ValueError(f"rate = {self.rate!r}: expected a non-negative number (K)")
        if not self.rho0 >= 0:
            raise ValueError(f"rho0 = {self.rho0!r}: expected a non-negative number")
        for name in ("dead_zone", "leakage"):
            value = getattr(self, name)
            if not 0 <= value < float("inf"):
                raise ValueError(f"{name} = {value!r}: expected a finite non-negative number")
        if not abs(self.vdot_threshold) < float("inf"):
            raise ValueError(f"vdot_threshold = {self.vdot_threshold!r}: expected a finite number")
        if not self.rho_max >= self.rho0:  # also rejects NaN
            raise ValueError(
                f"rho_max = {self.rho_max!r}: expected a bound >= rho0 = {self.rho0!r} "
                "(inf for none; in an experiment file, no rho_max key)"
            )

    def initial(self) -> float:
        return float(self.rho0)

    def update(
        self, rho: float, *, xi_norm: float, z_norm: float, K_norm: float, Vdot: float, dt: float
    ) -> float:
        return adaptive_rho_step(
            self.rate, self.rho0, self.dead_zone, self.vdot_threshold, self.leakage,
            self.rho_max, rho, z_norm, Vdot, dt,
        )  # fmt: skip
