"""Least squares on the base parameters: a rank-revealing QR of the stacked regressor, OLS, and
WLS with one noise variance per joint estimated from the OLS residual.

τ = Y π (eq. 2.68) stacked over N samples is y = W π with W : (N n, p). Columns of W that are
zero or combinations of others for this data leave π undetermined along some directions; the
QR with column pivoting of the column-normalised W (scipy.linalg.qr) orders the columns by how
much each adds, its |R_ii| reveal the rank r, and W = W_b [I β] P (β = R₁₁⁻¹ R₁₂) gives the base
parameters π_b = π_ind + β π_dep, the combinations printed by
:meth:`~robustarm.models.base_parameters.BaseParameters.describe`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import qr, solve_triangular

from robustarm.models.base_parameters import BaseParameters
from robustarm.types import Array

RANK_TOLERANCE = 1e-7
"""A column is independent when its |R_ii| exceeds this × the largest (column-normalised W)."""


def base_by_qr(W: Array, tol: float = RANK_TOLERANCE) -> BaseParameters:
    """The base parameters of the stacked regressor W : (rows, p), by pivoted QR."""
    p = W.shape[1]
    norms = np.linalg.norm(W, axis=0)
    live = norms > 1e-12 * max(float(norms.max()), 1e-300)
    Wn = np.where(live, W / np.where(live, norms, 1.0), 0.0)
    # A blocked (BLAS-3) QR of the tall W first, then the pivoted QR of its p × p triangle:
    # W P = Q₀ R₀ P = (Q₀ Q₁) R₁, the same rank-revealing factorisation at a fraction of the cost.
    (R0,) = qr(Wn, mode="r")
    _Q, R, perm = qr(R0[: min(R0.shape), :], pivoting=True)
    diag = np.abs(np.diag(R))
    r = int(np.sum(diag > tol * diag[0]))
    independent, dependent = perm[:r], perm[r:]
    # Wn[:, dep] = Wn[:, ind] β; in unscaled columns W[:, dep] = W[:, ind] (D_i β D_d⁻¹).
    beta = solve_triangular(R[:r, :r], R[:r, r:])
    beta = beta / norms[independent][:, None] * np.where(live[dependent], norms[dependent], 0.0)
    order = np.argsort(independent)
    K = np.zeros((r, p))
    K[np.arange(r), independent] = 1.0
    K[:, dependent] = beta
    K = K[order]
    K[np.abs(K) < 1e-10 * max(1.0, float(np.abs(K).max()))] = 0.0
    return BaseParameters(
        tuple(int(i) for i in np.sort(independent)), K, np.pad(diag, (0, p - diag.size))
    )


@dataclass(frozen=True)
class Fit:
    """A least-squares estimate of the base parameters.

    value : π̂_b (r,); covariance : (r, r); sigma : (n,) the per-joint noise std estimated from
    the residual [N·m]; condition_number : of W_b with unit-norm columns (scale-free); rms :
    (n,) the fit's residual RMS per joint on the estimation data.
    """

    value: Array
    covariance: Array
    sigma: Array
    condition_number: float
    rms: Array

    @property
    def std(self) -> Array:
        return np.sqrt(np.clip(np.diag(self.covariance), 0.0, None))


def condition_number(Wb: Array) -> float:
    """cond(W_b) with its columns scaled to unit norm: independent of the parameters' units.

    From the eigenvalues of the small Gram matrix AᵀA (cond = √(λ_max/λ_min)), which the
    excitation design evaluates thousands of times; where that exceeds 10⁶ (the Gram's
    rounding then shows), by the SVD of A itself.
    """
    norms = np.linalg.norm(Wb, axis=0)
    A = Wb / np.where(norms > 0, norms, 1.0)
    eig = np.linalg.eigvalsh(A.T @ A)
    if eig[0] > 0 and eig[-1] / eig[0] < 1e12:
        return float(np.sqrt(eig[-1] / eig[0]))
    return float(np.linalg.cond(A))


def _solve(Wb: Array, y: Array, weights: Array) -> tuple[Array, Array, Array]:
    """π̂ minimising Σ w (y − W π)², its covariance (Wᵀ diag(w) W)⁻¹, the residual.

    By the normal equations of the column-scaled W_b: its columns are independent (base_by_qr
    chose them) and its condition number small, so squaring it costs no accuracy that
    matters, and one pass over the N n rows replaces an SVD of them.
    """
    A = Wb * np.sqrt(weights)[:, None]
    norms = np.linalg.norm(A, axis=0)
    norms = np.where(norms > 0, norms, 1.0)
    An = A / norms
    G = An.T @ An
    rhs = An.T @ (y * np.sqrt(weights))
    Ginv = np.linalg.pinv(G, hermitian=True)
    value = (Ginv @ rhs) / norms
    covariance = Ginv / np.outer(norms, norms)
    return value, covariance, y - Wb @ value


def least_squares(Wb: Array, y: Array, n: int, *, weighted: bool = True) -> Fit:
    """OLS (weighted=False) or two-step WLS on y = W_b π_b; rows are sample-major, joint-minor.

    The noise std of joint i is σ_i = ‖r_i‖ / √(N − r/n) from the OLS residual r (r/n: each
    joint's share of the r estimated parameters); WLS weighs joint i's rows by 1/σ_i².
    OLS's covariance is σ² (WᵀW)⁻¹ with one pooled σ².
    """
    rows, r = Wb.shape
    N = rows // n
    dof = max(N - r / n, 1.0)
    ols, cov, residual = _solve(Wb, y, np.ones(rows))
    sigma = np.sqrt((residual.reshape(N, n) ** 2).sum(axis=0) / dof)
    if weighted:
        floor = 1e-12 * max(float(sigma.max()), 1e-300)
        weights = np.tile(1.0 / np.maximum(sigma, floor) ** 2, N)
        value, covariance, residual = _solve(Wb, y, weights)
    else:
        pooled = float(np.sum(residual**2) / max(rows - r, 1))
        value, covariance = ols, cov * pooled
    rms = np.sqrt((residual.reshape(N, n) ** 2).mean(axis=0))
    return Fit(value, covariance, sigma, condition_number(Wb), rms)
