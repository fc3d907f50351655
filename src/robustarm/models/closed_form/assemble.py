"""Assembling closed-form kernels' outputs: the packed parameters in, broadcast arrays out.

Every closed-form model keeps its parameters packed in ``theta : (..., P)`` so that a batch of
robots is one array; these helpers unpack it and assemble matrices from entries that
broadcast against each other.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, ClassVar

import numpy as np

from robustarm.kernels import components
from robustarm.types import Array


def unpack(theta: Array) -> tuple[Array, ...]:
    theta = np.asarray(theta, dtype=float)
    # One robot (P,): its entries as they are (moveaxis costs microseconds a call, and the
    # reference loop calls this several times per sample).
    return tuple(theta) if theta.ndim == 1 else tuple(components(theta))


def square(rows: Sequence[Sequence[Array | float]]) -> Array:
    """Assemble a (..., m, m) array from m × m entries that broadcast against each other."""
    shape = np.broadcast_shapes(*(np.shape(x) for row in rows for x in row))
    out = np.empty((*shape, len(rows), len(rows)))
    for i, row in enumerate(rows):
        for j, x in enumerate(row):
            out[..., i, j] = x
    return out


def vector(entries: Sequence[Array | float]) -> Array:
    """Assemble a (..., m) array from m entries that broadcast against each other."""
    shape = np.broadcast_shapes(*(np.shape(x) for x in entries))
    out = np.empty((*shape, len(entries)))
    for i, x in enumerate(entries):
        out[..., i] = x
    return out


def _inputs(
    theta: Array, vectors: Sequence[Array]
) -> tuple[tuple[Array, ...], list[Array], tuple[int, ...]]:
    """The kernel's inputs component-first, and the batch shape they broadcast to."""
    p, parts = unpack(theta), [components(v) for v in vectors]
    if np.ndim(p[0]) == 0 and all(v.ndim == 1 for v in parts):
        return p, parts, ()  # one configuration: the simulator's case
    return p, parts, np.broadcast_shapes(np.shape(p[0]), *(v.shape[1:] for v in parts))


def call_matrix_kernel(kernel: Callable[..., None], n: int, theta: Array, *vectors: Array) -> Array:
    """Run an ``*_into(p, *vectors, out)`` kernel that fills an (n, n, ...) output, and return it
    batch-first, (..., n, n): the NumPy face of the kernels the compiled loop also runs."""
    p, parts, shape = _inputs(theta, vectors)
    out: Any = np.empty((n, n, *shape))
    kernel(p, *parts, out)
    # (n, n, ...) → (..., n, n): np.moveaxis(out, (0, 1), (-2, -1)) as one transpose
    return out if not shape else np.ascontiguousarray(out.transpose(*range(2, out.ndim), 0, 1))


def call_vector_kernel(kernel: Callable[..., None], n: int, theta: Array, *vectors: Array) -> Array:
    """As :func:`call_matrix_kernel`, for a kernel that fills an (n, ...) output : (..., n)."""
    p, parts, shape = _inputs(theta, vectors)
    out: Any = np.empty((n, *shape))
    kernel(p, *parts, out)
    return out if not shape else np.ascontiguousarray(out.transpose(*range(1, out.ndim), 0))


class PackedKernelMethods:
    """The Model protocol's methods for a closed-form arm whose arithmetic is a module of
    packed-parameter kernels (``mass_matrix(theta, q)``, ``coriolis``, ``gravity``,
    ``potential_energy``, ``joint_positions``): one set of wrappers for every such arm.

    A subclass sets ``_kernels`` to its kernel module and has ``theta`` and ``joint_friction``.
    """

    _kernels: ClassVar[Any]
    theta: Array
    joint_friction: Any

    def mass_matrix(self, q: Array) -> Array:
        return self._kernels.mass_matrix(self.theta, np.asarray(q, dtype=float))

    def coriolis(self, q: Array, dq: Array) -> Array:
        q_, dq_ = np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        return self._kernels.coriolis(self.theta, q_, dq_)

    def gravity(self, q: Array) -> Array:
        return self._kernels.gravity(self.theta, np.asarray(q, dtype=float))

    def friction(self, dq: Array) -> Array:
        return self.joint_friction(dq)

    def potential_energy(self, q: Array) -> Array:
        return self._kernels.potential_energy(self.theta, np.asarray(q, dtype=float))

    def joint_positions(self, q: Array) -> Array:
        """Forward kinematics : (..., points, 3) [m] (see the kernel module's function)."""
        return self._kernels.joint_positions(self.theta, np.asarray(q, dtype=float))
