"""Suprema over the configuration space: K_C (eq. 3.50–3.51), δ_M, δ_C, δ_g (eq. 3.47–3.49),
and the quantities of the bound-based ρ (eq. 3.29–3.34).

Revolute joints are sampled over the whole torus on a uniform grid of ``points`` values per
joint (spacing 2π/points); where the grid would exceed :data:`MAX_SAMPLES` configurations, the
same number of uniform random configurations is used instead. Every supremum below is the
maximum over those samples, so it is a lower estimate of the true supremum within the grid's
resolution.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from robustarm.models.base import Model, bias_forces, christoffel_symbols
from robustarm.trajectories import Trajectory
from robustarm.types import Array

MAX_SAMPLES = 20_000
_DIRECTIONS = 72  # unit velocity directions per plane (5°) for the norms of C(q, ·)
MAX_STATES = 200_000  # (q, q̇) pairs for Φ of eq. 3.34 (the seed's arm: 5,329 × 25 = 133,225)
CHUNK = 1_000  # configurations per block of _max_bilinear_norm (its matrices: ~60 MB for n = 7)
_EXACT = 4_096  # matrices per exact eigenvalue call of _max_bilinear_norm


def configuration_samples(n: int, points: int, *, seed: int = 0) -> Array:
    """(N, n) joint configurations covering the torus [−π, π)ⁿ."""
    if points**n <= MAX_SAMPLES:
        axis = np.linspace(-np.pi, np.pi, points, endpoint=False)
        return np.array(list(itertools.product(axis, repeat=n)))
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (MAX_SAMPLES, n))


def _unit_directions(n: int, *, seed: int = 0) -> Array:
    """Unit vectors (M, n): a 5° fan for n = 2, random directions plus the axes otherwise."""
    if n == 2:
        angle = np.linspace(0, np.pi, _DIRECTIONS, endpoint=False)  # ±v give the same norm
        return np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    v = np.random.default_rng(seed).standard_normal((20 * n, n))
    v = np.vstack([np.eye(n), v])
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _max_bilinear_norm(c_ijk: Array) -> float:
    """max over samples and unit v of ‖Σ_k c_··k v_k‖₂ for symbols (N, n, n, n).

    Of the N·M matrices A (2.9 million, 1.2 GB, for a 7-joint arm's 20,000 configurations × 147
    directions: built in blocks of :data:`CHUNK` configurations), only those that may hold the
    maximum are solved: ‖A‖₂² ≤ ‖A‖_F², so in descending order of ‖A‖_F² the search stops where
    that falls to the largest ‖A‖₂² found, exactly (``robustarm info panda_robust`` 73 → 19 s
    with the same figures; ‖A‖₂² is the largest eigenvalue of AᵀA, to ~1e-15 of the SVD's)."""
    if not np.isfinite(c_ijk).all():
        return float("nan")  # a broken model's symbols: said as nan, never a smaller bound
    # Scaled to a largest entry of 1 first: squaring for the Gram matrices neither underflows
    # nor overflows (symbols of 1e-170 or 1e160 would give 0).
    scale = float(np.abs(c_ijk).max(initial=0.0))
    if scale == 0.0:
        return 0.0
    c_ijk = c_ijk / scale
    directions = _unit_directions(c_ijk.shape[-1])
    best = 0.0
    for start in range(0, len(c_ijk), CHUNK):
        C = np.matmul(c_ijk[start : start + CHUNK], directions.T)  # (s, i, j, m)
        C = np.moveaxis(C, -1, 1).reshape(-1, *c_ijk.shape[-2:])  # (s·m, i, j)
        frobenius = np.einsum("aij,aij->a", C, C)
        order = np.argsort(frobenius)[::-1]
        for first in range(0, len(order), _EXACT):
            block = order[first : first + _EXACT]
            if frobenius[block[0]] <= best:
                break
            A = C[block]
            best = max(best, float(np.linalg.eigvalsh(np.swapaxes(A, -1, -2) @ A)[:, -1].max()))
    return scale * float(np.sqrt(best))


@dataclass(frozen=True)
class ChristoffelBound:
    """K_C with ‖C(q, x) y‖ ≤ K_C ‖x‖ ‖y‖ (eq. 3.50).

    K_C : the tight constant, max over q and unit x of ‖C(q, x)‖₂ from the Christoffel symbols;
    K_C_symbols : the sufficient value n² max |c_ijk| of eq. 3.51 (≥ K_C);
    max_symbol : max |c_ijk(q)|; samples : how many configurations were searched.
    """

    K_C: float
    K_C_symbols: float
    max_symbol: float
    samples: int


def christoffel_bound(
    model: Model, q_samples: Array, *, symbols: Array | None = None
) -> ChristoffelBound:
    """``symbols``: the model's Christoffel symbols at ``q_samples``, where already computed."""
    c = christoffel_symbols(model.mass_matrix, q_samples) if symbols is None else symbols
    max_symbol = float(np.abs(c).max())
    n = model.n
    return ChristoffelBound(_max_bilinear_norm(c), n**2 * max_symbol, max_symbol, len(q_samples))


def trajectory_bounds(trajectory: Trajectory, t_final: float, dt: float) -> tuple[float, float]:
    """k_qd1 = sup ‖q̇_d‖ and k_qd2 = sup ‖q̈_d‖ (eq. 3.44; Q_M of eq. 3.29) over [0, t_final]."""
    ref = trajectory(np.arange(round(t_final / dt) + 1) * dt)
    return float(np.linalg.norm(ref.dq, axis=-1).max()), float(
        np.linalg.norm(ref.ddq, axis=-1).max()
    )


@dataclass(frozen=True)
class MismatchBounds:
    """δ_M, δ_C, δ_g (eq. 3.47–3.49) and the inertia bounds of the plant.

    delta_C is taken over ‖q̇_d‖ ≤ k_qd1 (C is linear in its velocity argument, so it is k_qd1
    times the largest ‖C(q, v) − C_n(q, v)‖₂ over unit v). m1, m2 : min and max eigenvalue of
    the plant's B(q) [kg·m²].
    """

    delta_M: float
    delta_C: float
    delta_g: float
    m1: float
    m2: float


def mismatch_bounds(
    plant: Model,
    model: Model,
    q_samples: Array,
    k_qd1: float,
    *,
    B: Array | None = None,
    plant_symbols: Array | None = None,
) -> MismatchBounds:
    """``B``, ``plant_symbols``: the plant's B(q) and Christoffel symbols at ``q_samples``,
    where already computed (finite differences of B: most of the time for a tree)."""
    B = plant.mass_matrix(q_samples) if B is None else B
    B_n = model.mass_matrix(q_samples)
    delta_M = float(np.linalg.norm(B - B_n, ord=2, axis=(-2, -1)).max())
    delta_g = float(
        np.linalg.norm(plant.gravity(q_samples) - model.gravity(q_samples), axis=-1).max()
    )
    if plant_symbols is None:
        plant_symbols = christoffel_symbols(plant.mass_matrix, q_samples)
    dc = plant_symbols - christoffel_symbols(model.mass_matrix, q_samples)
    delta_C = k_qd1 * _max_bilinear_norm(dc)
    eig = np.linalg.eigvalsh(B)
    return MismatchBounds(delta_M, delta_C, delta_g, float(eig.min()), float(eig.max()))


@dataclass(frozen=True)
class RobustRhoDesign:
    """The bound-based ρ of eq. 3.34 for a plant/model pair.

    B_m, B_M : the smallest and largest eigenvalue of B⁻¹(q) over the samples, which bound
    ‖B⁻¹(q)‖ (eq. 3.32) [1/(kg·m²)]; alpha : sup ‖I − B⁻¹B̂‖ for the model's B̂
    (eq. 3.30); alpha_constant : (B_M − B_m)/(B_M + B_m), for the constant B̂ = 2/(B_M + B_m) I
    (eq. 3.33); Phi : sup ‖ñ‖ over the torus and |q̇_i| ≤ velocity_range (eq. 3.31); Q_M :
    sup ‖q̈_d‖ (eq. 3.29); rho0, rho1 : ρ = rho0 + rho1 ‖ξ‖ (eq. 3.34), NaN when α ≥ 1.
    """

    B_m: float
    B_M: float
    alpha: float
    alpha_constant: float
    Phi: float
    velocity_range: float
    Q_M: float
    rho0: float
    rho1: float


def bound_rho(
    alpha: float, Q_M: float, B_M: float, Phi: float, K_norm: float
) -> tuple[float, float]:
    """ρ = rho0 + rho1 ‖ξ‖ of eq. 3.34: rho0 = (α Q_M + B_M Φ)/(1 − α), rho1 = α ‖K‖/(1 − α);
    NaN when α ≥ 1 (no bound-based ρ exists)."""
    if alpha >= 1:
        return float("nan"), float("nan")
    return (alpha * Q_M + B_M * Phi) / (1 - alpha), alpha * K_norm / (1 - alpha)


def _state_samples(
    q_samples: Array, velocity_range: float, *, seed: int = 0
) -> tuple[Array, Array]:
    """(q, q̇) pairs for the search of Φ: ñ = n̂ − n is quadratic in q̇, and its largest norm
    over the velocity box is searched on a 5-point grid per joint (corners, mid-edges and
    zero), every configuration with every grid point where that is at most MAX_STATES pairs;
    else (5ⁿ grows fast: a 7-joint arm's 78,125 points × 20,000 configurations would be
    82 GB) MAX_STATES pairs drawn at random from that product (seeded)."""
    N, n = q_samples.shape
    levels = np.linspace(-1, 1, 5) * velocity_range
    if N * 5**n <= MAX_STATES:
        speeds = np.array(list(itertools.product(levels, repeat=n)))
        return np.repeat(q_samples, len(speeds), axis=0), np.tile(speeds, (N, 1))
    rng = np.random.default_rng(seed)
    return q_samples[rng.integers(N, size=MAX_STATES)], levels[
        rng.integers(5, size=(MAX_STATES, n))
    ]


def robust_rho_design(
    plant: Model,
    model: Model,
    q_samples: Array,
    *,
    Q_M: float,
    velocity_range: float,
    K_norm: float,
    B: Array | None = None,
) -> RobustRhoDesign:
    """``B``: the plant's B(q) at ``q_samples``, where already computed."""
    B = plant.mass_matrix(q_samples) if B is None else B
    eig = np.linalg.eigvalsh(B)
    # Bounds on the eigenvalues of B⁻¹, so that B_m ≤ ‖B⁻¹‖ ≤ B_M (eq. 3.32) and the constant
    # B̂ of eq. 3.33 achieves α = (B_M − B_m)/(B_M + B_m).
    B_m, B_M = float(1 / eig[..., -1].max()), float(1 / eig[..., 0].min())
    n = plant.n
    residual = np.eye(n) - np.linalg.solve(B, model.mass_matrix(q_samples))
    alpha = float(np.linalg.norm(residual, ord=2, axis=(-2, -1)).max())
    qs, dqs = _state_samples(q_samples, velocity_range)
    Phi = float(
        np.linalg.norm(bias_forces(model, qs, dqs) - bias_forces(plant, qs, dqs), axis=-1).max()
    )
    rho0, rho1 = bound_rho(alpha, Q_M, B_M, Phi, K_norm)
    return RobustRhoDesign(
        B_m, B_M, alpha, (B_M - B_m) / (B_M + B_m), Phi, velocity_range, Q_M, rho0, rho1
    )
