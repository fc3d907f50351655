"""Theorem 1 of §3.3 for the PD+ law: its conditions and the ultimate bound (eq. 3.65–3.96)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.analysis.bounds import MismatchBounds
from robustarm.control.gains import Gain, gain_bounds
from robustarm.types import Array


@dataclass(frozen=True)
class Theorem1Report:
    """The constants of Theorem 1, which conditions hold, and the ultimate bound.

    k_p1 = λ_min(K_p^m), k_p2 = λ_max(K_p^M), k_d1, k_d2 : bounds on K_d's eigenvalues, all over
    the stated error ranges. ``failures`` names each violated condition; ``radius`` is r of
    eq. 3.96 (a bound on ‖(q̃, q̃̇)‖ [rad, rad/s]) when every condition holds, else None.
    """

    k_p1: float
    k_p2: float
    k_d1: float
    k_d2: float
    delta_C: float
    failures: tuple[str, ...]
    alpha: float | None = None
    epsilon: float | None = None
    mu: float | None = None
    radius: float | None = None


def _integral_term(Kp: Gain, e: Array) -> float:
    """∫₀^q̃ zᵀ K_p(z) dz along the straight path z = s q̃ (eq. 3.65)."""
    zero = np.zeros_like(e)

    def integrand(s: float) -> float:
        return float((s * e) @ Kp(s * e, zero) @ e)

    from scipy.integrate import quad  # 1.2 s to import: only where a PD+ law is analysed

    return float(quad(integrand, 0.0, 1.0)[0])


def theorem1(
    Kp: Gain,
    Kd: Gain,
    bounds: MismatchBounds,
    *,
    K_C: float,
    k_qd1: float,
    k_qd2: float,
    e_max: float,
    de_max: float,
    e0: Array,
    de0: Array,
    B0: Array,
    viscous: tuple[float, float] = (0.0, 0.0),
    coulomb_norm: float = 0.0,
) -> Theorem1Report:
    """Check Theorem 1 and, where it holds, compute r of eq. 3.96.

    e0, de0 : the initial tracking error (for V_0 and ω of eq. 3.95); B0 : B(q(0));
    viscous : (k_fd1, k_fd2), the extreme viscous friction coefficients (eq. 3.42);
    coulomb_norm : k_fs (eq. 3.43). No external disturbance (k_ud = 0).
    """
    Kp_m, Kp_M = gain_bounds(Kp, e_max, de_max)
    Kd_m, Kd_M = gain_bounds(Kd, e_max, de_max)
    k_p1, k_p2 = float(np.linalg.eigvalsh(Kp_m).min()), float(np.linalg.eigvalsh(Kp_M).max())
    k_d1, k_d2 = float(np.linalg.eigvalsh(Kd_m).min()), float(np.linalg.eigvalsh(Kd_M).max())
    dC = bounds.delta_C
    failures = []
    if not k_d1 > dC:
        failures.append(
            f"k_d1 = {k_d1:.4g} is not above δ_C = {dC:.4g} (over |q̃| ≤ {e_max:g} "
            f"rad, |q̃̇| ≤ {de_max:g} rad/s)"
        )
    if np.linalg.eigvalsh(Kp_m).min() <= 0:
        failures.append("K_p^m (eq. 3.56) is not positive definite")
    if np.linalg.eigvalsh(Kp_M).min() <= 0:
        failures.append("K_p^M (eq. 3.57) is not positive definite")
    report = Theorem1Report(k_p1, k_p2, k_d1, k_d2, dC, tuple(failures))
    if failures:
        return report
    k_fd1, k_fd2 = viscous
    m1, m2 = float(bounds.m1), float(bounds.m2)
    eta1 = bounds.delta_M * k_qd2 + (dC + k_fd2) * k_qd1 + bounds.delta_g + coulomb_norm
    eta2 = dC
    b = k_d2 + K_C * k_qd1 + k_fd2 + eta2  # = k* of eq. 3.66
    rho = b / k_p1  # twice the lower limit of eq. 3.67
    V_static = float(0.5 * de0 @ B0 @ de0) + _integral_term(Kp, e0)
    cross = float(e0 @ B0 @ de0)

    def alpha_limit(alpha: float) -> float:
        c1 = 0.5 * (k_p1 - alpha * m2)
        omega = float(np.sqrt(max(V_static + alpha * cross, 0.0) / c1)) if c1 > 0 else np.inf
        third = 2 * (k_d1 + k_fd1 - dC) / (3 * omega * K_C + 2 * m2 + rho * b)
        return float(min(k_p1 / m2, m1 / m2, third))

    # α must lie below a limit that itself depends on α through V_0 (eq. 3.66): iterate to a
    # fixed point of α = ½ limit(α).
    alpha = 0.5 * min(k_p1 / m2, m1 / m2)
    k_p1, k_d1, m1, m2 = float(k_p1), float(k_d1), float(m1), float(m2)
    for _ in range(100):
        alpha = 0.5 * alpha_limit(alpha)
    c1, c2 = 0.5 * (k_p1 - alpha * m2), 0.5 * (m1 - alpha * m2)
    c3, c4 = 0.5 * (alpha * m2 + k_p2), 0.5 * (alpha + 1) * m2
    omega = float(np.sqrt(max(V_static + alpha * cross, 0.0) / c1)) if c1 > 0 else np.inf
    a = alpha * m2 + eta2
    v1 = k_d1 + k_fd1 - a - 0.5 * alpha * rho * b
    v2 = k_p1 - b / (2 * rho)
    if not (alpha < alpha_limit(alpha) and v1 > 0 and v2 > 0 and min(c1, c2) > 0):
        failures.append("no α satisfies eq. 3.66 with v1, v2 > 0 for this initial error")
        return Theorem1Report(k_p1, k_p2, k_d1, k_d2, dC, tuple(failures), alpha=alpha)
    epsilon = eta1**2 / v1 + alpha * eta1**2 / v2  # eq. 3.94
    gamma1, gamma2, gamma21 = 3 * alpha * v2 / 4, 3 * v1 / 4, alpha * K_C  # eq. 3.93
    beta2 = 0.5 * (gamma2 - gamma21 * omega)  # inside (0, γ2 − γ21 ω), eq. 3.95
    mu = float(min(gamma1, beta2)) / float(max(c3, c4))
    radius = float(np.sqrt(epsilon / (mu * float(min(c1, c2)))))
    return Theorem1Report(k_p1, k_p2, k_d1, k_d2, dC, (), alpha, epsilon, mu, radius)
