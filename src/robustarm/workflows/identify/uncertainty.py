"""How wrong the identified model may still be: the bounds of §3.2 over the identified
parameters' confidence region, and the bound-based ρ they imply.

The plants the data cannot rule out are physical arms near the fit. Where the model family has a
physical parametrisation θ (trees: log-Cholesky per body, armatures ≥ 0; closed forms), the
region is the 95 % confidence ellipsoid of the physically consistent fit in θ,
(θ − θ̂)ᵀ Σ_θ⁺ (θ − θ̂) ≤ χ²_k(0.95) over the k directions the data observes: every θ is a
physical arm (each body's pseudo-inertia positive semidefinite), so every plant is one, and the
region is centred on the consistent estimate. Otherwise (a Lagrangian chain) it is the ellipsoid
of the least-squares base parameters, (π_b − π̂_b)ᵀ Σ⁻¹ (π_b − π̂_b) ≤ χ²_r(0.95), less its
plants whose B(q) is not positive definite. How much of that least-squares ellipsoid is not
physical is reported either way (real data: often most of it). Every plant's
B(q) and n(q, q̇) come from the base regressor alone (B(q) e_j = Y_b(q, 0, e_j) π_b −
Y_b(q, 0, 0) π_b, n = Y_b(q, q̇, 0) π_b), so the same code serves every model family. Over the
states the data visited (the workspace it covered) and over plants on the ellipsoid's boundary:

* α = sup ‖I − B⁻¹ B̂‖ (eq. 3.29–3.30), B̂ the identified model's;
* Φ = sup ‖ñ‖ = sup ‖n̂ − n‖ (eq. 3.31), plus the validation residual's RMS norm (what no
  parameter explains: unmodelled effects and the sensors' noise) as Φ_residual;
* plants whose B(q) is not positive definite at some state are left out (no arm has them; with
  the physical region, none should be);
* B_m, B_M bound ‖B⁻¹‖ (eq. 3.32); ρ = rho0 + rho1 ‖ξ‖ of eq. 3.34 with Q_M = sup ‖q̈‖ of
  the data.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.stats import chi2

from robustarm.analysis import bound_rho
from robustarm.config import ConfigError
from robustarm.models.regressors import model_regressor
from robustarm.types import Array, Index, Mask
from robustarm.workflows.identify.blas import one_blas_thread
from robustarm.workflows.identify.clean import stack
from robustarm.workflows.identify.pipeline import Identification

CONFIDENCE = 0.95
INFORMATIVE = 10.0  # bounds beyond this many times the data's own scale say nothing


@dataclass(frozen=True)
class Uncertainty:
    """The bounds of §3.2 for the identified model (see the module docstring)."""

    alpha: float
    Phi: float
    Phi_residual: float
    B_m: float
    B_M: float
    Q_M: float
    K_norm: float
    rho0: float
    rho1: float
    plants: int
    states: int
    impossible: int = 0
    confidence: float = CONFIDENCE
    region: str = "least squares"  # "physical" (θ of the consistent fit) or "least squares"
    ls_not_physical: float = 0.0  # the fraction of the least-squares ellipsoid's plants that are
    # no arm (B(q) not positive definite at some state of the data)
    tau_peak: float = float("nan")  # the largest ‖τ‖ logged [N·m]
    B_hat_max: float = float("nan")  # the identified model's largest eigenvalue of B(q) [kg·m²]

    @property
    def uninformative(self) -> str:
        """Why these bounds say nothing about the arm ("" where they do): the region reaches
        plants the data cannot tell apart (weakly excited parameters, a dead torque channel),
        whose model error dwarfs every torque logged or whose inertia no arm of this size has."""
        reasons = []
        if np.isfinite(self.tau_peak) and self.Phi > INFORMATIVE * self.tau_peak:
            reasons.append(f"Φ is {self.Phi / self.tau_peak:.3g}× the largest logged torque "
                           f"‖τ‖ = {self.tau_peak:.4g} N·m")  # fmt: skip
        if np.isfinite(self.B_hat_max) and 1.0 / self.B_m > INFORMATIVE * self.B_hat_max:
            reasons.append(
                f"a plant's largest inertia 1/B_m = {1.0 / self.B_m:.3g} kg·m² is "
                f"{1.0 / (self.B_m * self.B_hat_max):.3g}× the identified model's"
            )
        return "; ".join(reasons)

    def as_dict(self) -> dict[str, float | str]:
        out = {k: v if isinstance(v, str) else float(v) for k, v in asdict(self).items()}
        return out | {"uninformative": self.uninformative}

    def describe(self) -> list[str]:
        lines = [
            f"bounds of §3.2 over the data's workspace ({self.states} states) and the "
            f"{self.confidence:.0%} confidence region of the {self.region} fit ({self.plants} "
            f"plants on its boundary; {self.impossible} more left out, their B(q) not positive "
            f"definite); {self.ls_not_physical:.0%} of the least-squares ellipsoid's plants "
            "are no arm:",
            f"  α = {self.alpha:.4g} (eq. 3.29–3.30), Φ = {self.Phi:.4g} N·m from the parameters "
            f"+ {self.Phi_residual:.4g} N·m validation residual (eq. 3.31)",
            f"  B_m = {self.B_m:.4g}, B_M = {self.B_M:.4g} 1/(kg·m²) (eq. 3.32), "
            f"Q_M = sup‖q̈‖ = {self.Q_M:.4g} rad/s²",
        ]
        if self.uninformative:
            lines.append(f"  these bounds are not informative: {self.uninformative} — the "
                         "region reaches plants the data do not tell apart (weakly excited "
                         "parameters, a dead torque channel); excite more, or read them as "
                         "unknown")  # fmt: skip
        if np.isnan(self.rho0):
            lines.append("  the bound-based ρ does not exist: α ≥ 1 (eq. 3.30 fails)")
        else:
            lines.append(
                f"  designed ρ = {self.rho0:.4g} + {self.rho1:.4g}·‖ξ‖ rad/s² (eq. 3.34, "
                f"‖K‖ = {self.K_norm:.4g})"
            )
        return lines


def _pick(count: int, size: int) -> Index:
    return np.unique(np.linspace(0, size - 1, min(count, size)).round().astype(np.intp))


@one_blas_thread()
def uncertainty(
    ident: Identification,
    *,
    K_norm: float = 0.0,
    states: int = 200,
    plants: int = 200,
    seed: int = 0,
) -> Uncertainty:
    """The bounds for ``ident``'s model (the physical one where there is one)."""
    data = stack([ident.train, ident.test])
    index = _pick(states, data.t.size)
    q, dq = data.q[index], data.dq[index]
    n, base, terms = ident.start.n, ident.base, ident.terms
    reg = model_regressor(ident.start)

    def Yb(dq_: Array, ddq_: Array) -> Array:
        return base.reduce(reg.full(q, dq_, ddq_, terms))  # (S, n, r)

    zero = np.zeros_like(q)
    g_cols = Yb(zero, zero)
    B_cols = np.stack(
        [Yb(zero, np.broadcast_to(np.eye(n)[j], q.shape)) - g_cols for j in range(n)], axis=1
    )  # (S, j, i, r)
    n_cols = Yb(dq, zero)
    pi_model = (
        base.base_vector(ident.parametrisation.pi(ident.theta))
        if ident.parametrisation is not None and ident.theta is not None
        else ident.fit.value
    )

    def positive(pis: Array) -> tuple[Mask, Array, Array]:
        """The plants among ``pis`` (P, r) whose B(q) is positive definite at every state:
        (mask, their B (P', S, n, n), its eigenvalues)."""
        B = np.einsum("sjir,pr->psij", B_cols, pis)  # (P, S, n, n)
        eig = np.linalg.eigvalsh(B)
        possible = eig[..., 0].min(axis=1) > 0
        return possible, B[possible], eig[possible]

    rng = np.random.default_rng(seed)
    ls_pis = _ellipsoid(ident.fit.value, ident.fit.covariance, plants, rng)
    ls_possible, _, _ = positive(ls_pis)
    ls_not_physical = 1.0 - float(ls_possible[1:].mean())
    physical = _physical_region(ident, plants, rng)
    region = "physical" if physical is not None else "least squares"
    pis = physical if physical is not None else ls_pis
    possible, B, eig = positive(pis)
    if not possible.any():
        raise ConfigError(
            "identify: no plant of the confidence region has a positive definite B(q) at the "
            "logged states, not even its centre: the data cannot say what arm this is (more "
            "excitation, or a model family with a physical parametrisation: a URDF tree)"
        )
    B_hat = np.einsum("sjir,r->sij", B_cols, pi_model)
    B_m, B_M = float(1 / eig[..., -1].max()), float(1 / eig[..., 0].min())
    residual = np.eye(n) - np.linalg.solve(B, np.broadcast_to(B_hat, B.shape))
    alpha = float(np.linalg.norm(residual, ord=2, axis=(-2, -1)).max())
    n_tilde = np.einsum("sir,pr->psi", n_cols, pi_model - pis[possible])
    Phi = float(np.linalg.norm(n_tilde, axis=-1).max())
    Phi_residual = float(np.linalg.norm(np.nan_to_num(ident.validation["identified"].rms_residual)))
    Q_M = float(np.linalg.norm(data.ddq, axis=-1).max())
    rho0, rho1 = bound_rho(alpha, Q_M, B_M, Phi + Phi_residual, K_norm)
    kept = int(possible[1:].sum())  # the centre is not a boundary plant
    tau_peak = float(np.linalg.norm(data.tau, axis=-1).max())
    B_hat_max = float(np.linalg.eigvalsh(B_hat)[..., -1].max())
    return Uncertainty(
        alpha, Phi, Phi_residual, B_m, B_M, Q_M, K_norm, rho0, rho1, kept, len(index),
        plants - kept, CONFIDENCE, region, ls_not_physical, tau_peak, B_hat_max,
    )  # fmt: skip


def _ellipsoid(centre: Array, covariance: Array, plants: int, rng: np.random.Generator) -> Array:
    """The centre, then ``plants`` points on the boundary of its CONFIDENCE ellipsoid : (P+1, r)."""
    r = centre.size
    L = np.linalg.cholesky(covariance + 1e-300 * np.eye(r))
    z = rng.standard_normal((plants, r))
    z *= np.sqrt(chi2.ppf(CONFIDENCE, r)) / np.linalg.norm(z, axis=1, keepdims=True)
    return np.vstack([centre, centre + z @ L.T])


def _physical_region(ident: Identification, plants: int, rng: np.random.Generator) -> Array | None:
    """The consistent fit's θ̂, then ``plants`` points on the boundary of θ's CONFIDENCE
    ellipsoid over the observed directions (Σ_θ's eigenvalues above 1e-12 of the largest),
    kept within θ's bounds, as base parameters (P+1, r); None without a parametrisation."""
    param, theta, cov = ident.parametrisation, ident.theta, ident.theta_covariance
    if param is None or theta is None or cov is None:
        return None
    w, V = np.linalg.eigh(0.5 * (cov + cov.T))
    seen = w > 1e-12 * max(float(w.max()), 1e-300)
    if not seen.any():
        return None
    k = int(seen.sum())
    z = rng.standard_normal((plants, k))
    z *= np.sqrt(chi2.ppf(CONFIDENCE, k)) / np.linalg.norm(z, axis=1, keepdims=True)
    thetas = theta + (z * np.sqrt(w[seen])) @ V[:, seen].T
    thetas = np.clip(thetas, param.lower, param.upper)
    base = ident.base
    return np.vstack([base.base_vector(param.pi(t)) for t in (theta, *thetas)])
