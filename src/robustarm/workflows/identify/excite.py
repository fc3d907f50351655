"""An exciting trajectory: a finite Fourier series per joint whose coefficients minimise the
condition number of the stacked base regressor, within position, velocity and acceleration
limits (Swevers et al., 1997: a periodic excitation, so the data can be averaged and
differentiated without end effects).

Each joint's series is scaled to its limits after every change of the coefficients (the
largest scale that keeps q within [low, high], |q̇| ≤ dq_max, |q̈| ≤ ddq_max), so the search
is unconstrained over the shape of the series and every candidate is feasible. The baseline is
a plain sinusoid per joint at the fundamental, scaled to the same limits, phases spread over
the joints; the design starts from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from robustarm.models.base import Model
from robustarm.models.regressors import FrictionTerms, model_regressor
from robustarm.trajectories import Fourier
from robustarm.types import Array
from robustarm.workflows.identify.blas import one_blas_thread
from robustarm.workflows.identify.estimate import base_by_qr, condition_number


@dataclass(frozen=True)
class Limits:
    """Joint limits [rad or m, /s, /s²], each (n,)."""

    low: Array
    high: Array
    velocity: Array
    acceleration: Array

    @classmethod
    def of(cls, model: Model, velocity: float, acceleration: float, margin: float) -> Limits:
        """A tree's position limits where finite (else ±π), shrunk by ``margin`` about their
        middle; its velocity limits where below ``velocity``."""
        n = model.n
        low, high = np.full(n, -np.pi), np.full(n, np.pi)
        vel = np.full(n, velocity)
        tree = getattr(model, "tree", None)
        if tree is not None:
            lo, hi = np.asarray(tree.lowerPositionLimit), np.asarray(tree.upperPositionLimit)
            finite = (np.abs(lo) < 1e3) & (np.abs(hi) < 1e3)  # Pinocchio's "none" is ±1.8e308
            low, high = np.where(finite, lo, low), np.where(finite, hi, high)
            v = np.asarray(tree.velocityLimit)
            vel = np.where((v > 0) & (v < velocity), v, vel)
        mid, half = (low + high) / 2, (high - low) / 2 * margin
        return cls(mid - half, mid + half, vel, np.full(n, acceleration))


@dataclass(frozen=True)
class Excitation:
    """The designed trajectory, the baseline sinusoid and cond(W_b) of each (unit-norm
    columns, over one period of ``samples`` points)."""

    trajectory: Fourier
    baseline: Fourier
    condition: float
    baseline_condition: float


def _scaled(shape: Array, omega: float, limits: Limits) -> Fourier:
    """The series of coefficient ``shape`` (n, 2L: sine then cosine) scaled per joint to the
    limits, centred in the position range."""
    _n, two_l = shape.shape
    L = two_l // 2
    k = np.arange(1, L + 1) * omega
    # Bounds of the series and its derivatives by the sum of the harmonics' amplitudes.
    amp = np.hypot(shape[:, :L], shape[:, L:])
    ratios = np.stack(
        [
            (limits.high - limits.low) / 2 / np.maximum(amp.sum(1), 1e-300),
            limits.velocity / np.maximum((amp * k).sum(1), 1e-300),
            limits.acceleration / np.maximum((amp * k**2).sum(1), 1e-300),
        ]
    )
    scale = ratios.min(axis=0)[:, None]
    sine, cosine = shape[:, :L] * scale, shape[:, L:] * scale
    offset = (limits.high + limits.low) / 2
    return Fourier(omega, tuple(offset), tuple(map(tuple, sine)), tuple(map(tuple, cosine)))


@one_blas_thread()
def design_excitation(
    model: Model,
    limits: Limits,
    *,
    period: float = 10.0,
    harmonics: int = 5,
    samples: int = 200,
    terms: FrictionTerms | None = None,
    iterations: int = 60,
    seed: int = 0,
) -> Excitation:
    """Minimise log cond(W_b) over the Fourier coefficients (L-BFGS-B, numerical gradient)."""
    terms = terms or FrictionTerms()
    n, omega = model.n, 2 * np.pi / period
    reg = model_regressor(model)
    t = np.arange(samples) * period / samples
    rng = np.random.default_rng(seed)
    # The base columns from rich random states (the structure, not this data's accidents).
    q, dq, ddq = (rng.normal(0, s, (4 * samples, n)) for s in (1.0, 2.0, 3.0))
    base = base_by_qr(reg.full(q, dq, ddq, terms).reshape(-1, len(reg.names) + len(terms.names(n))))

    def cond(traj: Fourier) -> float:
        r = traj(t)
        W = reg.full(r.q, r.dq, r.ddq, terms)
        return condition_number(base.reduce(W.reshape(-1, W.shape[-1])))

    start = np.zeros((n, 2 * harmonics))
    phases = 2 * np.pi * np.arange(n) / n
    start[:, 0], start[:, harmonics] = np.cos(phases), np.sin(phases)
    baseline = _scaled(start, omega, limits)

    def objective(x: Array) -> float:
        value = cond(_scaled(x.reshape(n, -1), omega, limits))
        return float(np.log(value)) if np.isfinite(value) else 1e3

    x0 = start.reshape(-1) + 0.3 * rng.standard_normal(start.size)
    result = minimize(
        objective,
        x0,
        method="L-BFGS-B",
        options={"maxiter": iterations, "maxfun": 2 * iterations * (x0.size + 1)},
    )
    best = _scaled(np.asarray(result.x).reshape(n, -1), omega, limits)
    return Excitation(best, baseline, cond(best), cond(baseline))


def trajectory_toml(excitation: Excitation, robot: str) -> str:
    """The ``[trajectory]`` table (``type = "fourier"``) with the design's figures as comments."""
    import tomli_w

    traj = excitation.trajectory
    start = traj(0.0)
    table = {
        "trajectory": {
            "type": "fourier",
            "omega": traj.omega,
            "offset": list(traj.offset),
            "sine": [list(r) for r in traj.sine],
            "cosine": [list(r) for r in traj.cosine],
        }
    }
    head = (
        f"# An exciting trajectory for {robot} (robustarm excite): cond(W_b) = "
        f"{excitation.condition:.4g}, against {excitation.baseline_condition:.4g} for a plain "
        "sinusoid of the same limits.\n"
        f"# It starts at q0 = {np.round(start.q, 6).tolist()}, dq0 = "
        f"{np.round(start.dq, 6).tolist()} (set [simulation] q0, dq0 to these).\n"
    )
    return head + tomli_w.dumps(table)
