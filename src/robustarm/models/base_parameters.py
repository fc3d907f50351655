"""Base (identifiable) parameters of a regressor, by a numerical rank test.

τ = Y π (eq. 2.68) rarely determines every entry of π: some columns of Y vanish, and some are
linear combinations of others for every motion (e.g. the seed's y13 = ẍ1 and y14 = k_r1² ẍ1).
Stacking Y over many random states gives W; its rank r is the number of base parameters, and
with r independent columns chosen, τ = Y_b π_b with Y_b = Y[..., independent] and π_b = K π.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from robustarm.types import Array

Regressor = Callable[[Array, Array, Array], Array]
"""Y(q, q̇, q̈) : (..., n, p), e.g. ``TwoLinkArm.regressor`` or ``LagrangianChain.regressor``."""


@dataclass(frozen=True)
class BaseParameters:
    """The base parameters of a regressor with p columns.

    independent : the r columns of Y kept (indices into π), in increasing order;
    combination : K (r, p) with π_b = K π and Y π = Y[..., independent] π_b for every state;
    singular_values : (p,) of the stacked, column-normalised W (zero columns give 0), the
    evidence for r.
    """

    independent: tuple[int, ...]
    combination: Array
    singular_values: Array

    @property
    def rank(self) -> int:
        return len(self.independent)

    def reduce(self, Y: Array) -> Array:
        """Y_b : (..., n, r), the regressor of the base parameters."""
        return np.asarray(Y)[..., list(self.independent)]

    def base_vector(self, pi: Array) -> Array:
        """π_b = K π : (..., r)."""
        return np.einsum("rp,...p->...r", self.combination, pi)

    def describe(self, names: Sequence[str]) -> list[str]:
        """One line per base parameter, e.g. "Izz_1 + 10000·Im_1 - mx_2"."""

        def term(c: float, name: str) -> str:
            if np.isclose(c, 1.0):
                return name
            return f"-{name}" if np.isclose(c, -1.0) else f"{c:.6g}·{name}"

        lines = []
        for row in self.combination:
            terms = [term(c, names[j]) for j, c in enumerate(row) if c != 0]
            lines.append(" + ".join(terms).replace("+ -", "- "))
        return lines


def base_parameters(
    regressor: Regressor,
    n: int,
    *,
    rng: np.random.Generator,
    samples: int = 64,
    tol: float = 1e-8,
    order: Sequence[int] | None = None,
) -> BaseParameters:
    """Find the base parameters of ``regressor`` from ``samples`` random states.

    q ~ U(−π, π), q̇ ~ N(0, 2²), q̈ ~ N(0, 3²). Columns are normalised first (so that a k_r² of
    10⁴ does not hide a column); the rank r is the number of singular values above
    ``tol`` × the largest. The independent columns are chosen greedily in ``order`` (default
    0, 1, …, p − 1): a column is kept when it is not in the span of those kept before it, so the
    earlier parameters of π become the representatives. Raises if the greedy choice and the
    SVD disagree on r (an ill-conditioned sample: raise ``samples``).
    """
    q = rng.uniform(-np.pi, np.pi, (samples, n))
    dq = rng.normal(0.0, 2.0, (samples, n))
    ddq = rng.normal(0.0, 3.0, (samples, n))
    Y = np.asarray(regressor(q, dq, ddq), dtype=float)
    W = Y.reshape(-1, Y.shape[-1])  # (samples n, p)
    p = W.shape[1]
    norms = np.linalg.norm(W, axis=0)
    nonzero = norms > tol * max(float(norms.max()), np.finfo(float).tiny)
    Wn = np.where(nonzero, W / np.where(nonzero, norms, 1.0), 0.0)
    singular = np.linalg.svd(Wn, compute_uv=False)
    rank = int(np.sum(singular > tol * singular[0])) if singular.size else 0
    kept: list[int] = []
    basis = np.zeros((W.shape[0], 0))
    for j in order if order is not None else range(p):
        if not nonzero[j]:
            continue
        residual = Wn[:, j] - basis @ (basis.T @ Wn[:, j])
        residual = residual - basis @ (basis.T @ residual)  # twice is enough (Kahan)
        if np.linalg.norm(residual) > np.sqrt(tol):
            kept.append(j)
            basis = np.column_stack([basis, residual / np.linalg.norm(residual)])
    if len(kept) != rank:
        raise RuntimeError(
            f"rank test inconclusive: SVD says {rank}, greedy selection found {len(kept)} "
            f"independent columns (singular values {singular}); try more samples"
        )
    independent = tuple(sorted(kept))
    # Each column is a fixed combination of the independent ones: W = W_b β, so π_b = β π.
    beta, *_ = np.linalg.lstsq(W[:, list(independent)], W, rcond=None)
    beta[np.abs(beta) < 1e-9 * max(1.0, float(np.abs(beta).max()))] = 0.0
    return BaseParameters(independent, beta, np.pad(singular, (0, p - singular.size)))
