"""From a raw log to samples a regressor can use: repeats dropped, a uniform grid, a zero-phase
low-pass, q̇ and q̈ by differentiating the filtered signals, decimation.

Real logs are irregular (records repeated, time stamps that jitter, skipped ticks, a torque
from the neighbouring tick); each step here answers one of those and says what it did in
:attr:`Samples.notes`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.signal import butter, sosfiltfilt

from robustarm.config import ConfigError
from robustarm.types import Array
from robustarm.workflows.identify.data import Log


@dataclass(frozen=True)
class Cleaning:
    """How a log is cleaned.

    cutoff : the low-pass cutoff [Hz] (Butterworth of ``order``, run forwards and backwards by
    ``sosfiltfilt``: zero phase, so q, q̇, q̈ and τ stay aligned); 0 switches the filter off
    (noise-free data: the filter's smoothing of a Coulomb step would be the only error); dt :
    the grid step [s] (default: the median time step); decimate : keep every k-th sample
    after filtering (the filter is the anti-alias); trim : time dropped at each end [s] where
    the filter's start-up transient lives (default 5 / cutoff; 0 without the filter);
    torque_shift : the logged torque stamped t acted at t + torque_shift [s] (half the control
    period for torques held over each period, as a simulation's are: the held staircase is the
    smooth torque delayed by half a period; or a torque sensor's known lag, negative).
    """

    cutoff: float = 10.0
    order: int = 4
    dt: float | None = None
    decimate: int = 1
    trim: float | None = None
    torque_shift: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.cutoff) and self.cutoff >= 0):
            raise ConfigError(f"cutoff = {self.cutoff!r}: expected a frequency >= 0 [Hz]")
        if self.order < 1 or self.decimate < 1:
            raise ConfigError("order and decimate: expected integers >= 1")
        if self.dt is not None and not (np.isfinite(self.dt) and self.dt > 0):
            raise ConfigError(f"dt = {self.dt!r}: expected a step > 0 [s]")
        if self.trim is not None and not (np.isfinite(self.trim) and self.trim >= 0):
            raise ConfigError(f"trim = {self.trim!r}: expected a time >= 0 [s] dropped at each end")
        if not np.isfinite(self.torque_shift):
            raise ConfigError(f"torque_shift = {self.torque_shift!r}: expected a finite time [s]")


@dataclass(frozen=True)
class Samples:
    """Cleaned samples: t (N,); q, dq, ddq (N, n) filtered; tau (N, n) the measured torque on
    the grid, not filtered: its noise sits in the least-squares target only, where the fit
    averages it out, while a low-pass on τ alone would smear the Coulomb steps the regressor
    keeps sharp (a bias, measured: 1.55 against 1.0 N·m of noise on the two-link)."""

    t: Array
    q: Array
    dq: Array
    ddq: Array
    tau: Array
    dropped_repeats: int
    notes: tuple[str, ...]

    @property
    def n(self) -> int:
        return int(self.q.shape[1])

    def split(self, fraction: float) -> tuple[Samples, Samples]:
        """(first 1 − fraction, last fraction) of the samples, in time order."""
        k = round(len(self.t) * (1 - fraction))
        return self.take(slice(0, k)), self.take(slice(k, None))

    def near_reversal(self, margin: int) -> np.ndarray:
        """(N,) True where some joint's q̇ changes sign within ``margin`` samples (where the
        Coulomb term sgn(q̇) of a sampled log is ambiguous: the sign flips inside a tick)."""
        flips = np.any(np.diff(np.sign(self.dq), axis=0) != 0, axis=1)
        mark = np.zeros(len(self.t), dtype=bool)
        for k in np.flatnonzero(flips):
            mark[max(k - margin + 1, 0) : k + margin + 1] = True
        return mark

    def take(self, index: slice | np.ndarray) -> Samples:
        return Samples(
            self.t[index], self.q[index], self.dq[index], self.ddq[index], self.tau[index],
            self.dropped_repeats, self.notes,
        )  # fmt: skip


def stack(parts: list[Samples]) -> Samples:
    """Several files' samples as one set (their time axes kept as they are)."""
    first = parts[0]
    if len(parts) == 1:
        return first
    t, q, dq, ddq, tau = (
        np.concatenate([getattr(p, k) for p in parts]) for k in ("t", "q", "dq", "ddq", "tau")
    )
    notes = tuple(note for p in parts for note in p.notes)
    return Samples(t, q, dq, ddq, tau, sum(p.dropped_repeats for p in parts), notes)


def derivative(x: Array, dt: float) -> Array:
    """dx/dt along axis 0 by the fourth-order central difference (x_{k−2} − 8 x_{k−1} + 8 x_{k+1}
    − x_{k+2}) / 12 dt; the two samples at each end by second-order one-sided differences
    (they fall in the trimmed margin)."""
    d = np.empty_like(x)
    d[2:-2] = (x[:-4] - 8 * x[1:-3] + 8 * x[3:-1] - x[4:]) / (12 * dt)
    d[:2] = (x[1:3] - x[0:2]) / dt
    d[-2:] = (x[-2:] - x[-3:-1]) / dt
    return d


def _drop_repeats(log: Log) -> tuple[Log, int]:
    """Drop records equal to the previous one in every value (a logger that re-sent a stale
    record), then records with the previous one's time stamp."""
    values = [log.q, log.tau] + ([log.dq] if log.dq is not None else [])
    same = np.all(np.hstack([v[1:] == v[:-1] for v in values]), axis=1)
    same |= log.t[1:] == log.t[:-1]
    keep = np.concatenate([[True], ~same])
    dq = log.dq[keep] if log.dq is not None else None
    return Log(log.t[keep], log.q[keep], dq, log.tau[keep], log.source), int((~keep).sum())


def _low_pass(options: Cleaning, dt: float, size: int, source: str) -> Callable[[Array], Array]:
    """The zero-phase filter of ``options`` on a grid of step dt (the identity at cutoff 0)."""
    if not options.cutoff:
        return lambda x: x
    fs = 1.0 / dt
    if options.cutoff >= fs / 2:
        raise ConfigError(
            f"{source}: cutoff {options.cutoff:g} Hz is not below the Nyquist frequency "
            f"{fs / 2:g} Hz of the {dt * 1e3:.4g} ms grid"
        )
    sos = butter(options.order, options.cutoff, fs=fs, output="sos")
    pad = min(size - 1, 3 * (2 * len(sos) + 1))
    return lambda x: np.asarray(sosfiltfilt(sos, x, axis=0, padlen=pad))


def clean(log: Log, options: Cleaning) -> Samples:
    """Drop repeats, resample when the time steps are not uniform, low-pass, differentiate,
    trim the ends, decimate."""
    log, dropped = _drop_repeats(log)
    notes = (
        [f"{log.source}: dropped {dropped} exact repeats of the previous record"] if dropped else []
    )
    t = log.t
    steps = np.diff(t)
    dt = options.dt or float(np.median(steps))
    if not dt > 0:
        raise ConfigError(
            f"{log.source}: the median time step is 0 (more than half the stamps repeat the one "
            "before): expected time that advances at every sample, or pass --dt"
        )
    irregular = np.abs(steps - dt).max() > 1e-3 * dt
    tau = log.tau
    if options.torque_shift:
        # Cubic, not linear: a half-period shift of a held staircase is then exact to O(h⁴).
        tau = CubicSpline(t + options.torque_shift, tau, axis=0, extrapolate=True)(t)
        notes.append(
            f"{log.source}: torque taken as acting {options.torque_shift:g} s after its stamp"
        )
    signals = [log.q, tau] + ([log.dq] if log.dq is not None else [])
    if irregular:
        grid = t[0] + dt * np.arange(int(np.floor((t[-1] - t[0]) / dt + 1e-9)) + 1)
        signals = [
            np.column_stack([np.interp(grid, t, s[:, j]) for j in range(s.shape[1])])
            for s in signals
        ]
        notes.append(
            f"{log.source}: time steps from {steps.min() * 1e3:.3g} to {steps.max() * 1e3:.3g} ms: "
            f"resampled (linear interpolation) onto a uniform {dt * 1e3:.4g} ms grid, "
            f"{len(grid)} samples"
        )
        t = grid
    low_pass = _low_pass(options, dt, len(t), log.source)
    q, tau = low_pass(signals[0]), signals[1]
    if len(signals) == 3:
        dq = low_pass(signals[2])
        source = "the measured q̇" + (" (filtered)" if options.cutoff else "")
    else:
        dq = derivative(q, dt)
        source = "d/dt of the filtered q"
    ddq = derivative(dq, dt)
    trim = (
        options.trim
        if options.trim is not None
        else 5.0 / options.cutoff
        if options.cutoff
        else 0.0
    )
    m = max(2, int(np.ceil(trim / dt)))
    keep = slice(m, len(t) - m, options.decimate)
    if len(t) <= 2 * m:
        raise ConfigError(
            f"{log.source}: {len(t)} samples: the {2 * m} of the filter's margins leave none"
        )
    filtered = (
        f"low-pass Butterworth order {options.order}, cutoff {options.cutoff:g} Hz, zero phase "
        "(sosfiltfilt)"
        if options.cutoff
        else "no low-pass filter"
    )
    notes.append(
        f"{log.source}: {filtered}; q̇ = {source}, q̈ = d/dt of q̇ (4th-order central "
        f"differences); τ not filtered; {trim:g} s trimmed at each end; every "
        f"{options.decimate} sample kept"
    )
    return Samples(t[keep], q[keep], dq[keep], ddq[keep], tau[keep], dropped, tuple(notes))
