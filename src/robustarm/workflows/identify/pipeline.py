"""Logged trajectories → base parameters, a physically consistent model, validation.

:func:`identify` is the whole estimation: clean each log, stack the regressor of the start
model's family (with friction and offset columns), find the base parameters by pivoted QR, fit
them by OLS and WLS, fit a physically consistent model, and validate all of them and the start
model on held-out data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robustarm.config import ConfigError
from robustarm.models.base import Model
from robustarm.models.base_parameters import BaseParameters
from robustarm.models.regressors import (
    FrictionTerms,
    ModelRegressor,
    friction_values,
    model_regressor,
)
from robustarm.types import Array, Mask
from robustarm.workflows.identify.blas import one_blas_thread
from robustarm.workflows.identify.clean import Cleaning, Samples, clean, stack
from robustarm.workflows.identify.data import Log
from robustarm.workflows.identify.estimate import Fit, base_by_qr, least_squares
from robustarm.workflows.identify.physical import Parametrisation, parametrisation, physical_fit


@dataclass(frozen=True)
class IdentifyOptions:
    """terms : friction and offset columns; cleaning : the filter and grid; holdout : the last
    fraction of each log held out for validation (when no validation log is given); weighted :
    WLS (else OLS) for the reported base parameters; physical : also fit a consistent model;
    reversal_margin : with Coulomb columns, samples within this many of a velocity reversal are
    left out of the estimate (sgn(q̇) is ambiguous there; 0 keeps them)."""

    terms: FrictionTerms = field(default_factory=FrictionTerms)
    cleaning: Cleaning = field(default_factory=Cleaning)
    holdout: float = 0.2
    weighted: bool = True
    physical: bool = True
    reversal_margin: int = 3

    def __post_init__(self) -> None:
        if not 0 < self.holdout < 1:
            raise ConfigError(f"holdout = {self.holdout!r}: expected a fraction in (0, 1)")


@dataclass(frozen=True)
class Residuals:
    """Per-joint RMS of τ_measured − τ_predicted [N·m], the same relative to the RMS of τ,
    and the RMS over every joint."""

    rms_residual: Array
    relative_rms: Array
    rms_residual_all: float

    @classmethod
    def of(cls, measured: Array, predicted: Array, live: Mask | None = None) -> Residuals:
        """live : (n,) the joints whose torque channel is read (a dead one's figures: NaN,
        and it is left out of the RMS over every joint)."""
        r = measured - predicted
        rms = np.sqrt(np.mean(r**2, axis=0))
        scale = np.sqrt(np.mean(measured**2, axis=0))
        relative = rms / np.where(scale > 0, scale, 1.0)
        if live is None:
            live = np.ones(rms.size, dtype=bool)
        rms, relative = np.where(live, rms, np.nan), np.where(live, relative, np.nan)
        return cls(rms, relative, float(np.sqrt(np.mean(r[:, live] ** 2))))

    def as_dict(self) -> dict[str, Any]:
        """As JSON: a dead channel's figures are null."""
        return {
            "rms_residual": [None if np.isnan(v) else float(v) for v in self.rms_residual],
            "relative_rms": [None if np.isnan(v) else float(v) for v in self.relative_rms],
            "rms_residual_all": self.rms_residual_all,
        }


DEAD_FRACTION = 0.01
"""A joint's torque channel is dead where its peak |τ| over the logs is below this fraction of
the median of every joint's peak (a sensor that reads 0: the Gen3's joint 7, at most 0.007 N·m
against several N·m on the others)."""


def dead_channels(logs: list[Log]) -> Mask:
    """(n,) True for the joints whose torque channel reads (almost) nothing in every log;
    ConfigError where every channel does (a log whose torque columns are all 0)."""
    peaks = np.max([np.abs(log.tau).max(axis=0) for log in logs], axis=0)
    median = float(np.median(peaks))
    if not median > 0:
        raise ConfigError(
            f"{logs[0].source}: every torque column reads 0 (peak |τ| {peaks.max():.3g} N·m): "
            "nothing to fit; a log with another torque (e.g. from the motor currents) names it "
            "in the [log] table of --columns, tau = 'TorqueCur{i}'"
        )
    return np.asarray(peaks < DEAD_FRACTION * median)


@dataclass(frozen=True)
class Identification:
    """Everything :func:`identify` found.

    names : the standard parameters' names (inertial, then friction/offset); pi_start : their
    values in the start model; base : the base parameters (K, which columns); fit : WLS (or
    OLS) on them, ols : OLS; physical : the consistent model (None for a Lagrangian chain),
    theta, theta_covariance : its parameters and their covariance (observable directions
    only); validation : Residuals on the held-out data per predictor ("identified": the base
    parameters' least squares, "physical", "start").
    """

    start: Model
    terms: FrictionTerms
    names: tuple[str, ...]
    pi_start: Array
    base: BaseParameters
    fit: Fit
    ols: Fit
    physical: Model | None
    parametrisation: Parametrisation | None
    theta: Array | None
    theta_covariance: Array | None
    train: Samples
    test: Samples
    validation: dict[str, Residuals]
    dead: tuple[int, ...] = ()  # joints (0-based) whose torque channel was dead: not fitted

    @property
    def noise_std(self) -> Array:
        """(n,) the per-joint noise std of the fit [N·m] (NaN for a dead channel's joint)."""
        full = np.full(self.start.n, np.nan)
        full[[i for i in range(self.start.n) if i not in self.dead]] = self.fit.sigma
        return full

    @property
    def base_names(self) -> list[str]:
        return self.base.describe(self.names)

    @property
    def base_true(self) -> Array:
        """K π for the start model's π (the base parameters it implies)."""
        return self.base.base_vector(self.pi_start)


def stacked(reg: ModelRegressor, s: Samples, terms: FrictionTerms) -> tuple[Array, Array]:
    """W : (N n, p) and y : (N n,) of the samples (rows sample-major, joint-minor)."""
    Y = reg.full(s.q, s.dq, s.ddq, terms)
    return Y.reshape(-1, Y.shape[-1]), s.tau.reshape(-1)


def _samples(logs: list[Log], cleaning: Cleaning) -> list[Samples]:
    return [clean(log, cleaning) for log in logs]


@one_blas_thread()
def identify(
    logs: list[Log],
    start: Model,
    options: IdentifyOptions | None = None,
    *,
    validate: list[Log] | None = None,
) -> Identification:
    """Identify ``start``'s family from ``logs``; validate on ``validate`` or on the last
    ``options.holdout`` of each log."""
    options = options or IdentifyOptions()
    terms = options.terms
    cleaned = _samples(logs, options.cleaning)
    if validate:
        train, test = stack(cleaned), stack(_samples(validate, options.cleaning))
    else:
        halves = [s.split(options.holdout) for s in cleaned]
        train, test = stack([h[0] for h in halves]), stack([h[1] for h in halves])
    if terms.coulomb and options.reversal_margin > 0:
        train = train.take(np.logical_not(train.near_reversal(options.reversal_margin)))
    reg = model_regressor(start)
    names = reg.names + terms.names(start.n)
    pi_start = np.concatenate([reg.pi, friction_values(start, terms)])
    if train.t.size * start.n < len(names) or test.t.size == 0:
        raise ConfigError(
            f"{train.t.size} samples × {start.n} joints give {train.t.size * start.n} equations "
            f"for {len(names)} parameters: too few samples to identify (after cleaning)"
        )
    dead = dead_channels([*logs, *(validate or [])])
    live = np.logical_not(dead)
    W, y = stacked(reg, train, terms)
    # A dead channel's equations are left out (not fitted to a sensor that reads 0): the rows
    # of the live joints only, sample-major as before.
    rows = np.tile(live, train.t.size)
    W, y = W[rows], y[rows]
    if not (np.all(np.isfinite(W)) and np.all(np.isfinite(y))):
        raise ConfigError(
            "the regressor of the cleaned data is not finite (values too large for the arm's "
            "equations): expected SI units"
        )
    base = base_by_qr(W)
    Wb = base.reduce(W)
    n_live = int(live.sum())
    fit = least_squares(Wb, y, n_live, weighted=options.weighted)
    if not np.all(np.isfinite(fit.value)):
        raise ConfigError("the least-squares fit failed: its parameters are not finite")
    ols = fit if not options.weighted else least_squares(Wb, y, n_live, weighted=False)
    W_test, _ = stacked(reg, test, terms)
    n = start.n
    measured = test.tau
    validation = {
        "identified": Residuals.of(
            measured, (base.reduce(W_test) @ fit.value).reshape(-1, n), live
        ),
        "start": Residuals.of(measured, (W_test @ pi_start).reshape(-1, n), live),
    }
    param = parametrisation(start, terms) if options.physical else None
    physical = theta = cov = None
    if param is not None:
        weights = np.tile(1.0 / np.maximum(fit.sigma, 1e-12) ** 2, train.t.size)
        theta, cov = physical_fit(W, y, weights, param)
        physical = param.model(theta)
        predicted = (W_test @ param.pi(theta)).reshape(-1, n)
        validation["physical"] = Residuals.of(measured, predicted, live)
    return Identification(
        start, terms, names, pi_start, base, fit, ols, physical, param, theta, cov, train, test,
        validation, tuple(int(i) for i in np.flatnonzero(dead)),
    )  # fmt: skip
