"""Joint-space reference trajectories: ``trajectory(t) -> Reference(q, dq, ddq)``.

``t`` may be a scalar (giving arrays of shape ``(n,)``) or an array of shape ``(T,)``
(giving ``(T, n)``), so the same object serves the control loop and the plots.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np

from robustarm.types import Array


class Reference(NamedTuple):
    """Desired joint positions [rad or m], velocities and accelerations, each (..., n)."""

    q: Array
    dq: Array
    ddq: Array


class Trajectory(Protocol):
    @property
    def n(self) -> int: ...

    def __call__(self, t: float | Array) -> Reference: ...


def _vector(name: str, values: tuple[float, ...]) -> Array:
    array = np.asarray(values, dtype=float)
    if array.ndim != 1 or array.size == 0 or not np.all(np.isfinite(array)):
        raise ValueError(f"{name} = {values!r}: expected a non-empty list of finite numbers")
    return array


@dataclass(frozen=True)
class Sinusoid:
    """q_d = offset + amplitude · cos(omega · t + phase), per joint (omega in rad/s).

    The seed's references (§3.2.2) are raised cosines q_d = q0 + A (1 − cos ωt); build them
    with :meth:`raised_cosine`.
    """

    offset: tuple[float, ...]
    amplitude: tuple[float, ...]
    omega: tuple[float, ...]
    phase: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        n = len(self.offset)
        phase = self.phase if self.phase is not None else (0.0,) * n
        object.__setattr__(self, "phase", tuple(float(p) for p in phase))
        for name in ("offset", "amplitude", "omega", "phase"):
            values = getattr(self, name)
            _vector(name, values)
            if len(values) != n:
                raise ValueError(f"{name} has {len(values)} values: expected {n} (one per joint)")
            object.__setattr__(self, name, tuple(float(v) for v in values))

    @classmethod
    def raised_cosine(
        cls, start: tuple[float, ...], amplitude: tuple[float, ...], omega: tuple[float, ...]
    ) -> Sinusoid:
        """q_d = start + amplitude (1 − cos(omega t)): at rest at ``start`` when t = 0."""
        if len(start) != len(amplitude):
            raise ValueError(
                f"start has {len(start)} values, amplitude {len(amplitude)}: expected one value "
                "per joint in each"
            )
        return cls(
            offset=tuple(s + a for s, a in zip(start, amplitude, strict=True)),
            amplitude=tuple(-a for a in amplitude),
            omega=tuple(omega),
        )

    @property
    def n(self) -> int:
        return len(self.offset)

    def __call__(self, t: float | Array) -> Reference:
        t = np.asarray(t, dtype=float)
        n = len(self.offset)
        # Computed joint-major, written time-major: numpy's inner loops run along time (with
        # arrays (..., n) each inner loop had n = 2 elements, and a 10 s run's references took
        # 1.3 ms of a 10 ms run), and q, q̇, q̈ come out C-contiguous, as the loops read them.
        # The same operations per element as q = offset + A cos, q̇ = (−A ω) sin, q̈ = (−A ω²) cos.
        column = (-1,) + (1,) * t.ndim
        A, w = np.reshape(self.amplitude, column), np.reshape(self.omega, column)
        angle = w * t + np.reshape(np.asarray(self.phase, dtype=float), column)
        q, dq, ddq = (np.empty((*t.shape, n)) for _ in range(3))
        q_j, dq_j, ddq_j = (np.moveaxis(a, -1, 0) for a in (q, dq, ddq))  # (n, ...) views
        np.cos(angle, out=ddq_j)  # once: a run evaluates every sample's reference up front
        np.multiply(A, ddq_j, out=q_j)
        q_j += np.reshape(self.offset, column)
        np.sin(angle, out=dq_j)
        dq_j *= -A * w
        ddq_j *= -A * w**2
        return Reference(q=q, dq=dq, ddq=ddq)


def seed_reference() -> Sinusoid:
    """The seed's two-link references (§3.2.2).

    q_d1 = π/4 + 0.5 (1 − cos(πt/2)), q_d2 = π/2 + 0.25 (1 − cos(πt)).
    """
    return Sinusoid.raised_cosine(
        start=(np.pi / 4, np.pi / 2), amplitude=(0.5, 0.25), omega=(np.pi / 2, np.pi)
    )


@dataclass(frozen=True)
class Hold:
    """A constant set point q_d = position, q̇_d = q̈_d = 0."""

    position: tuple[float, ...]

    def __post_init__(self) -> None:
        _vector("position", self.position)
        object.__setattr__(self, "position", tuple(float(v) for v in self.position))

    @property
    def n(self) -> int:
        return len(self.position)

    def __call__(self, t: float | Array) -> Reference:
        shape = (*np.shape(t), self.n)
        q = np.broadcast_to(np.asarray(self.position), shape).copy()
        return Reference(q=q, dq=np.zeros(shape), ddq=np.zeros(shape))


@dataclass(frozen=True)
class Quintic:
    """Rest-to-rest quintic segments through waypoints, held at the ends.

    times : (K,) strictly increasing [s]; points : K waypoints of n joint values each.
    Between consecutive waypoints q follows p(s) = 10s³ − 15s⁴ + 6s⁵ with zero velocity and
    acceleration at every waypoint; before the first time and after the last it holds still.
    """

    times: tuple[float, ...]
    points: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        times = _vector("times", self.times)
        if times.size < 2 or np.any(np.diff(times) <= 0):
            raise ValueError(f"times = {self.times!r}: expected at least two increasing values")
        points = np.asarray(self.points, dtype=float)
        if points.ndim != 2 or points.shape[0] != times.size or not np.all(np.isfinite(points)):
            raise ValueError(
                f"points: expected {times.size} waypoints (one per time), each a list of the "
                "same number of finite joint values"
            )
        object.__setattr__(self, "times", tuple(times.tolist()))
        object.__setattr__(self, "points", tuple(tuple(p) for p in points.tolist()))

    @property
    def n(self) -> int:
        return len(self.points[0])

    def __call__(self, t: float | Array) -> Reference:
        times, points = np.asarray(self.times), np.asarray(self.points)
        t = np.clip(np.asarray(t, dtype=float), times[0], times[-1])
        k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
        T = times[k + 1] - times[k]
        s = ((t - times[k]) / T)[..., None]
        T = T[..., None]
        delta = points[k + 1] - points[k]
        p = 10 * s**3 - 15 * s**4 + 6 * s**5
        dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
        ddp = (60 * s - 180 * s**2 + 120 * s**3) / T**2
        return Reference(q=points[k] + delta * p, dq=delta * dp, ddq=delta * ddp)


@dataclass(frozen=True)
class Fourier:
    """A finite Fourier series per joint, periodic in 2π/omega (an exciting trajectory)::

        q_i(t) = offset_i + Σ_{l=1..L} sine_il sin(l ω t) + cosine_il cos(l ω t)

    omega : the fundamental ω [rad/s]; offset : (n,); sine, cosine : n rows of L coefficients
    [rad or m]. ``robustarm excite`` designs them (docs/identification.md).
    """

    omega: float
    offset: tuple[float, ...]
    sine: tuple[tuple[float, ...], ...]
    cosine: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        offset = _vector("offset", self.offset)
        if not (np.isfinite(self.omega) and self.omega > 0):
            raise ValueError(f"omega = {self.omega!r}: expected a frequency > 0 [rad/s]")
        for name in ("sine", "cosine"):
            table = np.asarray(getattr(self, name), dtype=float)
            if table.ndim != 2 or table.shape[0] != offset.size or not np.all(np.isfinite(table)):
                raise ValueError(
                    f"{name}: expected {offset.size} rows (one per joint) of finite coefficients"
                )
            object.__setattr__(self, name, tuple(tuple(r) for r in table.tolist()))
        if np.shape(self.sine) != np.shape(self.cosine):
            raise ValueError("sine and cosine: expected the same number of harmonics")
        object.__setattr__(self, "omega", float(self.omega))
        object.__setattr__(self, "offset", tuple(offset.tolist()))

    @property
    def n(self) -> int:
        return len(self.offset)

    def __call__(self, t: float | Array) -> Reference:
        a, b = np.asarray(self.sine), np.asarray(self.cosine)  # (n, L)
        w = self.omega * np.arange(1, a.shape[1] + 1)  # (L,)
        angle = np.asarray(t, dtype=float)[..., None] * w  # (..., L)
        s, c = np.sin(angle), np.cos(angle)
        q = np.asarray(self.offset) + s @ a.T + c @ b.T
        dq = (c * w) @ a.T - (s * w) @ b.T
        ddq = -(s * w**2) @ a.T - (c * w**2) @ b.T
        return Reference(q=q, dq=dq, ddq=ddq)
