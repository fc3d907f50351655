"""A physically consistent estimate: a model robustarm can simulate, fitted to the same data.

Least squares on the base parameters can return a negative mass or an inertia that no body
has. Here the standard parameters are written as a function π(θ) that is physical for every θ,
and θ is fitted by :func:`scipy.optimize.least_squares`:

* a closed form (two-link, SCARA): θ are its own dynamic parameters (masses, centre-of-mass
  distances, inertias, rotors), bounded below by 0, as its dataclass requires;
* a rigid-body tree: each body's 4×4 pseudo-inertia J = [[Σ, h], [hᵀ, m]] (Σ = ½ tr(I) 1 − I,
  h = m c, I about the joint frame's origin) is L Lᵀ with L lower triangular and its diagonal
  exp(θ) (the log-Cholesky parametrisation of Rucker & Wensing, 2022): J is positive definite,
  so m > 0 and the inertia satisfies the triangle inequalities (Wensing, Kim & Slotine, 2017);
  the armatures are bounded below by 0.

Friction coefficients are bounded below by 0 (the model's Friction requires it); offsets are
free. Directions the data cannot see are held near the starting model by a small penalty.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from robustarm.models.base import Model
from robustarm.models.friction import Friction
from robustarm.models.regressors import FrictionTerms
from robustarm.types import Array

_LOWER = np.tril_indices(4, -1)


def pseudo_inertia(body: Array) -> Array:
    """J (4, 4) of a body's π = [m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz] (Pinocchio's
    ``toDynamicParameters`` order, I about the frame origin, tensor entries)."""
    m, h = body[0], body[1:4]
    Ixx, Ixy, Iyy, Ixz, Iyz, Izz = body[4:]
    inertia = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(inertia) * np.eye(3) - inertia
    J[:3, 3] = J[3, :3] = h
    J[3, 3] = m
    return J


def body_parameters(J: Array) -> Array:
    """The inverse of :func:`pseudo_inertia`, of one J (4, 4) or a stack (..., 4, 4)."""
    sigma = J[..., :3, :3]
    inertia = np.trace(sigma, axis1=-2, axis2=-1)[..., None, None] * np.eye(3) - sigma
    return np.stack(
        [J[..., 3, 3], J[..., 0, 3], J[..., 1, 3], J[..., 2, 3], inertia[..., 0, 0],
         inertia[..., 0, 1], inertia[..., 1, 1], inertia[..., 0, 2], inertia[..., 1, 2],
         inertia[..., 2, 2]],
        axis=-1,
    )  # fmt: skip


_DIAGONAL = np.arange(4)


def _cholesky_factors(theta: Array) -> Array:
    """L (..., 4, 4) of log-Cholesky entries θ (..., 10): exp of the first 4 on the diagonal,
    the other 6 below it."""
    L = np.zeros((*theta.shape[:-1], 4, 4))
    L[..., _DIAGONAL, _DIAGONAL] = np.exp(theta[..., :4])
    L[..., _LOWER[0], _LOWER[1]] = theta[..., 4:]
    return L


def _from_log_cholesky(theta: Array) -> Array:
    L = _cholesky_factors(theta)
    return L @ np.swapaxes(L, -1, -2)


def _to_log_cholesky(J: Array) -> Array:
    """θ of the nearest physical body to J: a start model's body that no rigid body is (a
    vendor URDF's inertia breaking the triangle inequality: J not positive semidefinite) starts
    the fit from J's projection onto the positive definite matrices (eigenvalues floored)."""
    scale = max(float(np.abs(np.diag(J)).max()), 1e-6)
    w, V = np.linalg.eigh(0.5 * (J + J.T))
    floor = 1e-9 * scale  # a zero body starts as a tiny one
    J = (V * np.maximum(w, floor)) @ V.T + floor * np.eye(4)
    L = np.linalg.cholesky(J)
    return np.concatenate([np.log(np.diag(L)), L[_LOWER]])


@dataclass(frozen=True)
class Parametrisation:
    """π(θ) (inertial π then friction φ) for a model family, and the model at θ."""

    theta0: Array
    lower: Array
    upper: Array
    pi: Callable[[Array], Array]
    model: Callable[[Array], Model]
    jacobian: Callable[[Array], Array]
    """dπ/dθ : (p, len(θ))."""


def _friction_part(
    model: Model, terms: FrictionTerms
) -> tuple[Array, Array, Callable[[Any, Array], Any]]:
    """φ0 (the model's own friction, zero offsets), φ's lower bounds, and a function that puts
    a fitted φ into a model (offsets are reported, not modelled)."""
    n, kinds = model.n, terms.kinds()
    friction = getattr(model, "joint_friction", Friction())
    phi0 = terms.values(friction.viscous, friction.coulomb, n)
    lower = np.array([-np.inf if k == "off" else 0.0 for k in kinds for _ in range(n)])

    def put(m: Any, phi: Array) -> Any:
        groups = {k: tuple(np.clip(phi[i * n : (i + 1) * n], 0, None)) for i, k in enumerate(kinds)}
        fitted = Friction(groups.get("Fv", friction.viscous), groups.get("Fs", friction.coulomb))
        return dataclasses.replace(m, joint_friction=fitted)

    return phi0, lower, put


def closed_form_parametrisation(
    model: Any, fields: tuple[str, ...], terms: FrictionTerms
) -> Parametrisation:
    """θ = the closed form's ``fields`` (≥ 0), then φ."""
    k = len(fields)
    phi0, phi_lower, put = _friction_part(model, terms)
    theta0 = np.concatenate([[getattr(model.params, f) for f in fields], phi0])

    def inertial(theta: Array) -> Any:
        params = dataclasses.replace(
            model.params, **dict(zip(fields, map(float, np.clip(theta[:k], 0, None)), strict=True))
        )
        return dataclasses.replace(model, params=params)

    def pi(theta: Array) -> Array:
        return np.concatenate([inertial(theta).parameter_vector(), theta[k:]])

    def jacobian(theta: Array) -> Array:
        # A handful of parameters: central differences, each step relative to its value.
        steps = 1e-6 * np.maximum(np.abs(theta), 1e-3)
        cols = []
        for i, h in enumerate(steps):
            e = np.zeros_like(theta)
            e[i] = h
            lo = np.maximum(theta - e, np.concatenate([np.zeros(k), phi_lower]))
            cols.append((pi(theta + e) - pi(lo)) / (theta[i] + h - lo[i]))
        return np.column_stack(cols)

    return Parametrisation(
        theta0, np.concatenate([np.zeros(k), phi_lower]), np.full(theta0.size, np.inf), pi,
        lambda theta: put(inertial(theta), theta[k:]), jacobian,
    )  # fmt: skip


def tree_parametrisation(model: Any, terms: FrictionTerms) -> Parametrisation:
    """θ = 10 log-Cholesky entries per body, the armatures (≥ 0), then φ."""
    import pinocchio as pin

    bodies = model.parameter_vector()[: 10 * model.n].reshape(model.n, 10)
    armature = np.asarray(model.tree.armature, dtype=float)
    phi0, phi_lower, put = _friction_part(model, terms)
    chol = np.concatenate([_to_log_cholesky(pseudo_inertia(b)) for b in bodies])
    theta0 = np.concatenate([chol, armature, phi0])
    nb, n = 10 * model.n, model.n

    def pi(theta: Array) -> Array:
        blocks = body_parameters(_from_log_cholesky(theta[:nb].reshape(n, 10)))
        return np.concatenate([blocks.ravel(), theta[nb:]])

    def build(theta: Array) -> Model:
        tree = model.pinocchio_model()
        values = pi(theta)
        for j in range(n):
            tree.inertias[j + 1] = pin.Inertia.FromDynamicParameters(values[10 * j : 10 * j + 10])
        tree.armature = np.clip(values[nb : nb + n], 0, None)
        return put(type(model)(tree, model.joint_friction, model.tip_frame), theta[nb + n :])

    def jacobian(theta: Array) -> Array:
        # Block-diagonal: each body's 10 parameters depend on its 10 log-Cholesky entries
        # (dJ = dL Lᵀ + L dLᵀ, π_body linear in J); armatures and φ are themselves. All bodies
        # and entries at once (a loop over them was 1.2 s of the Gen3's 2.9 s fit).
        t = theta[:nb].reshape(n, 10)
        L = _cholesky_factors(t)[:, None]  # (n, 1, 4, 4)
        dL = np.zeros((n, 10, 4, 4))  # ∂L/∂θ_a: one entry each
        dL[:, _DIAGONAL, _DIAGONAL, _DIAGONAL] = np.exp(t[:, :4])
        dL[:, 4 + np.arange(6), _LOWER[0], _LOWER[1]] = 1.0
        dJ = dL @ np.swapaxes(L, -1, -2) + L @ np.swapaxes(dL, -1, -2)
        blocks = np.swapaxes(body_parameters(dJ), -1, -2)  # (n, parameter, entry)
        D = np.eye(theta.size)
        for j in range(n):
            D[10 * j : 10 * j + 10, 10 * j : 10 * j + 10] = blocks[j]
        return D

    lower = np.concatenate([np.full(nb, -np.inf), np.zeros(n), phi_lower])
    return Parametrisation(theta0, lower, np.full(theta0.size, np.inf), pi, build, jacobian)


def parametrisation(model: Model, terms: FrictionTerms) -> Parametrisation | None:
    """The family's parametrisation, or None (a Lagrangian chain: least squares only)."""
    from robustarm.models.closed_form import scara, two_link

    if isinstance(model, two_link.TwoLinkArm):
        return closed_form_parametrisation(model, two_link.DYNAMIC_FIELDS, terms)
    if isinstance(model, scara.ScaraArm):
        return closed_form_parametrisation(model, scara.DYNAMIC_FIELDS, terms)
    if type(model).__name__ == "PinocchioModel":
        return tree_parametrisation(model, terms)
    return None


def physical_fit(
    W: Array, y: Array, weights: Array, param: Parametrisation, *, prior: float = 1e-4
) -> tuple[Array, Array]:
    """θ̂ minimising Σ w (y − W π(θ))² + Σ_j λ_j² (π_j(θ) − π_j(θ0))², and its covariance.

    w = 1/σ_i² per joint, so the covariance is (J_dᵀ J_d)⁺ with J_d the data part of the
    Jacobian: pseudo-inverted, it has no variance along the directions the data does not see.
    λ_j = prior · ‖A_j‖ (A = the weighted W, column j) is the small pull toward the start model
    along those directions, scaled per column so that it weighs the same in any units.
    """
    sw = np.sqrt(weights)
    # ‖A π − b‖² = ‖R π − c‖² + const with [R c] the triangle of the QR of [A b]: the fit runs
    # on p rows, not N n.
    p = W.shape[1]
    Rc: Array = np.asarray(np.linalg.qr(np.column_stack([W * sw[:, None], y * sw]), mode="r"))
    R, c = Rc[:p, :p], Rc[:p, p]
    pi0 = param.pi(param.theta0)
    lam = prior * np.linalg.norm(R, axis=0)
    M = np.vstack([R, np.diag(lam)])

    def residual(theta: Array) -> Array:
        value = param.pi(theta)
        return np.concatenate([R @ value - c, lam * (value - pi0)])

    def jacobian(theta: Array) -> Array:
        return M @ param.jacobian(theta)

    theta0 = np.clip(param.theta0, param.lower, param.upper)
    result = least_squares(
        residual, theta0, jac=jacobian, bounds=(param.lower, param.upper), method="trf",
        ftol=1e-10, xtol=1e-10, gtol=1e-10, max_nfev=500,
    )  # fmt: skip
    J = np.asarray(result.jac)[:p]
    covariance = np.linalg.pinv(J.T @ J, rcond=1e-10, hermitian=True)
    return np.asarray(result.x), covariance
