"""Assembling closed-form kernels' outputs: the packed parameters in, broadcast arrays out.

Every closed-form model keeps its parameters packed in ``theta : (..., P)`` so that a batch of
robots is one array; these helpers unpack it and assemble matrices from entries that
broadcast against each other.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robustarm.models.base import Array


def unpack(theta: Array) -> tuple[Array, ...]:
    return tuple(np.moveaxis(np.asarray(theta, dtype=float), -1, 0))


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
