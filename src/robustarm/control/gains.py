"""Gain matrices of the PD+ law as objects (eq. 3.53–3.57, 3.98–3.99).

A gain is called as ``K(e, de) -> (n, n)`` with e = q̃ and de = q̃̇ of shape (n,). Its diagonal
may vary with the errors; its off-diagonal part is constant and symmetric (eq. 3.54).
``diagonal_range(e_max, de_max)`` gives the smallest and largest diagonal entries over
|q̃_i| ≤ e_max, |q̃̇_i| ≤ de_max, which the stability conditions of Theorem 1 need. The
diagonal entries are elementwise kernels (:mod:`robustarm.kernels`) the compiled loop runs too.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from robustarm.kernels import boundary, kernel
from robustarm.types import Array


class Gain(Protocol):
    @property
    def n(self) -> int: ...

    @property
    def off_diagonal(self) -> Array:
        """The constant off-diagonal part (n, n), zero on the diagonal."""
        ...

    def __call__(self, e: Array, de: Array) -> Array: ...

    def diagonal_range(self, e_max: float, de_max: float) -> tuple[Array, Array]: ...


@kernel
def proportional_gain_entry(k: Any, c: Any, e: Any) -> Any:
    """K_p,ii = k_i / (c_i + |q̃_i|) (eq. 3.98), elementwise."""
    return k / (c + np.abs(e))


@kernel
def derivative_gain_entry(h: Any, r: Any, s: Any, e: Any, de: Any) -> Any:
    """K_d,ii = h_i / ((r_i + |q̃_i|)(1 + s_i |q̃̇_i|)) (eq. 3.99), elementwise."""
    return h / ((r + np.abs(e)) * (1 + s * np.abs(de)))


@boundary
def gain_into(gain: Gain, e: Array, de: Array, out: Array) -> None:
    """out = K(q̃, q̃̇) : (n, n) (here by the gain object; the compiled loop uses a packed gain)."""
    out[:] = gain(e, de)


def _positive(name: str, values: tuple[float, ...], *, allow_zero: bool = False) -> Array:
    array = np.asarray(values, dtype=float)
    ok = array >= 0 if allow_zero else array > 0
    if array.ndim != 1 or array.size == 0 or not np.all(np.isfinite(array)) or not np.all(ok):
        kind = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} = {list(values)}: expected a list of {kind} numbers")
    return array


def _off_diagonal(values: tuple[tuple[float, ...], ...] | None, n: int) -> Array:
    if values is None:
        return np.zeros((n, n))
    M = np.asarray(values, dtype=float)
    if M.shape != (n, n) or not np.allclose(M, M.T) or not np.all(np.isfinite(M)):
        raise ValueError(f"off_diagonal: expected a finite symmetric {n}x{n} matrix")
    return M - np.diag(np.diag(M))


@dataclass(frozen=True)
class ConstantGain:
    """A constant symmetric positive definite gain (linear PD+); a diagonal or a full matrix."""

    matrix: tuple[tuple[float, ...], ...]
    K: Array = field(init=False, repr=False)

    def __post_init__(self) -> None:
        K = np.asarray(self.matrix, dtype=float)
        if K.ndim == 1:
            K = np.diag(K)
        if K.ndim != 2 or K.shape[0] != K.shape[1] or not np.allclose(K, K.T):
            raise ValueError("a constant gain must be a diagonal or a symmetric square matrix")
        if np.linalg.eigvalsh(K).min() <= 0:
            raise ValueError(f"gain {K.tolist()}: expected a positive definite matrix")
        object.__setattr__(self, "K", K)

    @property
    def n(self) -> int:
        return int(self.K.shape[0])

    @property
    def off_diagonal(self) -> Array:
        return self.K - np.diag(np.diag(self.K))

    def __call__(self, e: Array, de: Array) -> Array:
        return self.K

    def diagonal_range(self, e_max: float, de_max: float) -> tuple[Array, Array]:
        return np.diag(self.K).copy(), np.diag(self.K).copy()


@dataclass(frozen=True)
class NonlinearProportionalGain:
    """K_p,ii(q̃_i) = k_i / (c_i + |q̃_i|) (eq. 3.98): high gain at small errors.

    Defaults are the seed's: k = (194.2, 74.3), c = (0.2, 0.2). ``off_diagonal`` adds the
    constant couplings eq. 3.54 allows.
    """

    k: tuple[float, ...] = (194.2, 74.3)
    c: tuple[float, ...] = (0.2, 0.2)
    off_diagonal_terms: tuple[tuple[float, ...], ...] | None = None

    def __post_init__(self) -> None:
        k, c = _positive("k", self.k), _positive("c", self.c)
        if k.size != c.size:
            raise ValueError(f"k has {k.size} values and c {c.size}: expected one per joint")
        _off_diagonal(self.off_diagonal_terms, k.size)

    @property
    def n(self) -> int:
        return len(self.k)

    @property
    def off_diagonal(self) -> Array:
        return _off_diagonal(self.off_diagonal_terms, self.n)

    def _diagonal(self, e: Array) -> Array:
        return np.asarray(proportional_gain_entry(np.asarray(self.k), np.asarray(self.c), e))

    def __call__(self, e: Array, de: Array) -> Array:
        return np.diag(self._diagonal(e)) + self.off_diagonal

    def diagonal_range(self, e_max: float, de_max: float) -> tuple[Array, Array]:
        return self._diagonal(np.full(self.n, e_max)), self._diagonal(np.zeros(self.n))


@dataclass(frozen=True)
class NonlinearDerivativeGain:
    """K_d,ii(q̃_i, q̃̇_i) = h_i / ((r_i + |q̃_i|)(1 + s_i |q̃̇_i|)) (eq. 3.99).

    Defaults are the seed's: h = (74.4, 7.6), r = (0.5, 0.1), s = (0.07, 0.07).
    """

    h: tuple[float, ...] = (74.4, 7.6)
    r: tuple[float, ...] = (0.5, 0.1)
    s: tuple[float, ...] = (0.07, 0.07)

    def __post_init__(self) -> None:
        sizes = {
            _positive("h", self.h).size,
            _positive("r", self.r).size,
            _positive("s", self.s, allow_zero=True).size,
        }
        if len(sizes) != 1:
            raise ValueError("h, r and s must each have one value per joint")

    @property
    def n(self) -> int:
        return len(self.h)

    @property
    def off_diagonal(self) -> Array:
        return np.zeros((self.n, self.n))

    def _diagonal(self, e: Array, de: Array) -> Array:
        h, r, s = (np.asarray(x) for x in (self.h, self.r, self.s))
        return np.asarray(derivative_gain_entry(h, r, s, e, de))

    def __call__(self, e: Array, de: Array) -> Array:
        return np.diag(self._diagonal(e, de))

    def diagonal_range(self, e_max: float, de_max: float) -> tuple[Array, Array]:
        n = self.n
        return (
            self._diagonal(np.full(n, e_max), np.full(n, de_max)),
            self._diagonal(np.zeros(n), np.zeros(n)),
        )


def gain_bounds(gain: Gain, e_max: float, de_max: float) -> tuple[Array, Array]:
    """K^m and K^M of eq. 3.56–3.57: the constant off-diagonal part plus the smallest (largest)
    diagonal over the stated error range : (n, n) each."""
    lo, hi = gain.diagonal_range(e_max, de_max)
    return gain.off_diagonal + np.diag(lo), gain.off_diagonal + np.diag(hi)
