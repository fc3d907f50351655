"""The packed objects of the compiled loop: a NamedTuple class per model family, ρ law and gain.

The class *is* the kind. numba types a NamedTuple by its class, so the compiled boundaries
(:mod:`robustarm.fast.compiled`) choose a family's implementation when they are typed, and a
loop compiled for a two-link plant contains the two-link arithmetic only — no integer kinds
dispatched at run time, no other family's code compiled. Nothing here imports numba.
"""

from __future__ import annotations

from typing import NamedTuple

from robustarm.types import Array


class TwoLinkPacked(NamedTuple):
    """:class:`~robustarm.models.TwoLinkArm`: theta its packed parameters, friction F_v, F_s."""

    theta: Array
    fv: Array
    fs: Array


class ScaraPacked(NamedTuple):
    """:class:`~robustarm.models.closed_form.scara.ScaraArm`, as :class:`TwoLinkPacked`."""

    theta: Array
    fv: Array
    fs: Array


class TreePacked(NamedTuple):
    """A Pinocchio tree packed by :func:`robustarm.fast.tree_pack.pack_tree` (its recursions:
    :mod:`robustarm.fast.rigid_body`), and its friction."""

    theta: Array
    fv: Array
    fs: Array


MODEL_FAMILIES = (TwoLinkPacked, ScaraPacked, TreePacked)


class FixedRhoPacked(NamedTuple):
    """p = [ρ]."""

    p: Array


class BoundRhoPacked(NamedTuple):
    """p = [α, Q_M, Φ, B_M] (eq. 3.34)."""

    p: Array


class AdaptiveRhoPacked(NamedTuple):
    """p = [K, ρ0, dead zone, V̇ threshold, σ, ρ_max]."""

    p: Array


class ConstantGainPacked(NamedTuple):
    """M = K (n, n); P unused (3, n)."""

    M: Array
    P: Array


class ProportionalGainPacked(NamedTuple):
    """P rows k, c; M the constant off-diagonal part."""

    M: Array
    P: Array


class DerivativeGainPacked(NamedTuple):
    """P rows h, r, s; M zero."""

    M: Array
    P: Array


__all__ = [
    "MODEL_FAMILIES",
    "AdaptiveRhoPacked",
    "BoundRhoPacked",
    "ConstantGainPacked",
    "DerivativeGainPacked",
    "FixedRhoPacked",
    "ProportionalGainPacked",
    "ScaraPacked",
    "TreePacked",
    "TwoLinkPacked",
]
