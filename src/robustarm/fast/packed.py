"""The packed objects of the compiled loop: a NamedTuple class per model family, one for the ρ
laws and one for the gains.

A model family's class *is* its kind. numba types a NamedTuple by its class, so the compiled
boundaries (:mod:`robustarm.fast.compiled`) choose a family's implementation when they are
typed, and a loop compiled for a two-link plant contains the two-link arithmetic only — no
other family's code compiled. The ρ laws and the gains are a few lines each: they carry their
kind as a field, branched on at run time, so that one loop serves them all (as classes of their
own, every ρ law and every pair of gains was a loop to compile: 7 of the two-link arm's in the
test suite, 5–10 s each, for code that differs by a few lines). Nothing here imports numba.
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
    """A Pinocchio tree packed by :func:`robustarm.models.tree.recursions.tree_pack.pack_tree` (its
    recursions:
    :mod:`robustarm.models.tree.recursions.rigid_body`), and its friction."""

    theta: Array
    fv: Array
    fs: Array


MODEL_FAMILIES = (TwoLinkPacked, ScaraPacked, TreePacked)


# The kinds of RhoPacked and GainPacked.
FIXED_RHO, BOUND_RHO, ADAPTIVE_RHO = 0, 1, 2
CONSTANT_GAIN, PROPORTIONAL_GAIN, DERIVATIVE_GAIN = 0, 1, 2


class RhoPacked(NamedTuple):
    """A ρ law: p = [ρ] (FIXED_RHO), [α, Q_M, Φ, B_M] (BOUND_RHO, eq. 3.34), or [K, ρ0, dead
    zone, V̇ threshold, σ, ρ_max] (ADAPTIVE_RHO)."""

    kind: int
    p: Array


class GainPacked(NamedTuple):
    """A gain of PD+: M = K (n, n), P unused (CONSTANT_GAIN); P rows k, c and M the constant
    off-diagonal part (PROPORTIONAL_GAIN); P rows h, r, s and M zero (DERIVATIVE_GAIN)."""

    kind: int
    M: Array
    P: Array


__all__ = [
    "ADAPTIVE_RHO",
    "BOUND_RHO",
    "CONSTANT_GAIN",
    "DERIVATIVE_GAIN",
    "FIXED_RHO",
    "MODEL_FAMILIES",
    "PROPORTIONAL_GAIN",
    "GainPacked",
    "RhoPacked",
    "ScaraPacked",
    "TreePacked",
    "TwoLinkPacked",
]
