"""Spatial algebra over a packed tree, and the layout of its parameters and work rows.

The helpers of :mod:`robustarm.models.tree.recursions.rigid_body` (where the conventions are
described): 3-vector
and 3×3 arithmetic on scalars, a joint's placement, motions and forces carried between a body's
frame and its parent's, inertias times motions and carried to the parent. Kernels (taped into
the generated C; they allocate nothing), and the index constants of ``theta``
(:func:`robustarm.models.tree.recursions.tree_pack.pack_tree`) and of ``work`` (column i: body i).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from robustarm.kernels import kernel

# The header of theta: where its sections start (see robustarm.models.tree.recursions.tree_pack).
H_N, H_PARENT, H_TYPE, H_AXIS, H_ROTATION, H_TRANSLATION = 0, 1, 2, 3, 4, 5
H_INERTIA, H_ARMATURE, H_GRAVITY, H_SIZE = 6, 7, 8, 9
HEADER = 10
REVOLUTE, PRISMATIC = 0, 1

# Rows of work (column i: body i). Each algorithm uses its own subset.
W_R, W_P = 0, 9  # R (3×3, row-major), p: liMi (oMi in the Coriolis matrix)
W_V, W_A, W_F = 12, 18, 24  # v, a, f (ABA: pA) — 6 each
W_C, W_U, W_D, W_UU = 30, 36, 42, 43  # ABA: c = v × S q̇, U = Ia S, D = Sᵀ U + armature, u
W_IA_A, W_IA_B, W_IA_D = 44, 50, 59  # ABA: Ia = [[A, B], [Bᵀ, D]]: A, D symmetric (6), B (9)
W_Y = 44  # CRBA: the composite inertia (m, h, I) — 10
# The Coriolis matrix: the subtree's world inertia (10) and its B = [[0, −[l]×], [0, BR]]: l, BR.
W_YC, W_BL, W_BR = 30, 40, 44
WORK_ROWS = 65


def work_array(n: int) -> Any:
    """A ``work`` array for a tree of n joints."""
    return np.zeros((WORK_ROWS, n))


# -- small 3-vectors and 3×3 matrices as scalars -----------------------------------------------


@kernel
def cross(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> Any:
    """a × b."""
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@kernel
def rotate_symmetric(work: Any, i: int, x0: float, x1: float, x2: float, x3: float,
                     x4: float, x5: float) -> Any:  # fmt: skip
    """R X Rᵀ for X symmetric (xx, xy, xz, yy, yz, zz) and R = body i's rotation: the same 6."""
    # T = R X (3×3), then the upper triangle of T Rᵀ.
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    t00 = r00 * x0 + r01 * x1 + r02 * x2
    t01 = r00 * x1 + r01 * x3 + r02 * x4
    t02 = r00 * x2 + r01 * x4 + r02 * x5
    t10 = r10 * x0 + r11 * x1 + r12 * x2
    t11 = r10 * x1 + r11 * x3 + r12 * x4
    t12 = r10 * x2 + r11 * x4 + r12 * x5
    t20 = r20 * x0 + r21 * x1 + r22 * x2
    t21 = r20 * x1 + r21 * x3 + r22 * x4
    t22 = r20 * x2 + r21 * x4 + r22 * x5
    return (
        t00 * r00 + t01 * r01 + t02 * r02,
        t00 * r10 + t01 * r11 + t02 * r12,
        t00 * r20 + t01 * r21 + t02 * r22,
        t10 * r10 + t11 * r11 + t12 * r12,
        t10 * r20 + t11 * r21 + t12 * r22,
        t20 * r20 + t21 * r21 + t22 * r22,
    )


@kernel
def rotate_full(work: Any, i: int, row: int) -> Any:
    """R X Rᵀ for the 3×3 matrix X in work[row : row + 9, i] (row-major): 9 values."""
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    x00, x01, x02 = work[row, i], work[row + 1, i], work[row + 2, i]
    x10, x11, x12 = work[row + 3, i], work[row + 4, i], work[row + 5, i]
    x20, x21, x22 = work[row + 6, i], work[row + 7, i], work[row + 8, i]
    t00 = r00 * x00 + r01 * x10 + r02 * x20
    t01 = r00 * x01 + r01 * x11 + r02 * x21
    t02 = r00 * x02 + r01 * x12 + r02 * x22
    t10 = r10 * x00 + r11 * x10 + r12 * x20
    t11 = r10 * x01 + r11 * x11 + r12 * x21
    t12 = r10 * x02 + r11 * x12 + r12 * x22
    t20 = r20 * x00 + r21 * x10 + r22 * x20
    t21 = r20 * x01 + r21 * x11 + r22 * x21
    t22 = r20 * x02 + r21 * x12 + r22 * x22
    return (
        t00 * r00 + t01 * r01 + t02 * r02,
        t00 * r10 + t01 * r11 + t02 * r12,
        t00 * r20 + t01 * r21 + t02 * r22,
        t10 * r00 + t11 * r01 + t12 * r02,
        t10 * r10 + t11 * r11 + t12 * r12,
        t10 * r20 + t11 * r21 + t12 * r22,
        t20 * r00 + t21 * r01 + t22 * r02,
        t20 * r10 + t21 * r11 + t22 * r12,
        t20 * r20 + t21 * r21 + t22 * r22,
    )


# -- placements, motions and forces ------------------------------------------------------------


@kernel
def joint_placement_into(theta: Any, i: int, qi: float, work: Any) -> None:
    """liMi = (joint placement) · (joint i's motion by qi) into work rows W_R, W_P of column i."""
    o_rot = int(theta[H_ROTATION]) + 9 * i
    o_tr = int(theta[H_TRANSLATION]) + 3 * i
    o_ax = int(theta[H_AXIS]) + 3 * i
    u0, u1, u2 = theta[o_ax], theta[o_ax + 1], theta[o_ax + 2]
    p0, p1, p2 = theta[o_tr], theta[o_tr + 1], theta[o_tr + 2]
    if int(theta[int(theta[H_TYPE]) + i]) == PRISMATIC:
        for k in range(9):
            work[W_R + k, i] = theta[o_rot + k]
        for r in range(3):
            o = o_rot + 3 * r
            d = theta[o] * u0 + theta[o + 1] * u1 + theta[o + 2] * u2
            work[W_P + r, i] = theta[o_tr + r] + qi * d
        return
    # Rodrigues: Rj = c I + s [u]× + (1 − c) u uᵀ; liMi's rotation = Rp Rj.
    c, s = np.cos(qi), np.sin(qi)
    t = 1.0 - c
    j00, j01, j02 = c + t * u0 * u0, t * u0 * u1 - s * u2, t * u0 * u2 + s * u1
    j10, j11, j12 = t * u0 * u1 + s * u2, c + t * u1 * u1, t * u1 * u2 - s * u0
    j20, j21, j22 = t * u0 * u2 - s * u1, t * u1 * u2 + s * u0, c + t * u2 * u2
    for r in range(3):
        o = o_rot + 3 * r
        a0, a1, a2 = theta[o], theta[o + 1], theta[o + 2]
        work[W_R + 3 * r, i] = a0 * j00 + a1 * j10 + a2 * j20
        work[W_R + 3 * r + 1, i] = a0 * j01 + a1 * j11 + a2 * j21
        work[W_R + 3 * r + 2, i] = a0 * j02 + a1 * j12 + a2 * j22
    work[W_P, i], work[W_P + 1, i], work[W_P + 2, i] = p0, p1, p2


@kernel
def motion_act_inv(work: Any, i: int, l0: float, l1: float, l2: float, w0: float, w1: float,
                   w2: float) -> Any:  # fmt: skip
    """liMi⁻¹ · (l, w): a motion in the parent's frame expressed in body i's: 6 values."""
    p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
    d0 = l0 - (p1 * w2 - p2 * w1)
    d1 = l1 - (p2 * w0 - p0 * w2)
    d2 = l2 - (p0 * w1 - p1 * w0)
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    return (
        r00 * d0 + r10 * d1 + r20 * d2,
        r01 * d0 + r11 * d1 + r21 * d2,
        r02 * d0 + r12 * d1 + r22 * d2,
        r00 * w0 + r10 * w1 + r20 * w2,
        r01 * w0 + r11 * w1 + r21 * w2,
        r02 * w0 + r12 * w1 + r22 * w2,
    )


@kernel
def force_act_add(work: Any, i: int, f0: float, f1: float, f2: float, t0: float, t1: float,
                  t2: float, row: int, j: int) -> None:  # fmt: skip
    """work[row : row + 6, j] += liMi · (f, t): body i's force in its parent's frame."""
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    g0 = r00 * f0 + r01 * f1 + r02 * f2
    g1 = r10 * f0 + r11 * f1 + r12 * f2
    g2 = r20 * f0 + r21 * f1 + r22 * f2
    p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
    work[row, j] += g0
    work[row + 1, j] += g1
    work[row + 2, j] += g2
    work[row + 3, j] += r00 * t0 + r01 * t1 + r02 * t2 + (p1 * g2 - p2 * g1)
    work[row + 4, j] += r10 * t0 + r11 * t1 + r12 * t2 + (p2 * g0 - p0 * g2)
    work[row + 5, j] += r20 * t0 + r21 * t1 + r22 * t2 + (p0 * g1 - p1 * g0)


@kernel
def force_act(work: Any, i: int, f0: float, f1: float, f2: float, t0: float, t1: float,
              t2: float) -> Any:  # fmt: skip
    """liMi · (f, t): body i's force in its parent's frame, 6 values."""
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    g0 = r00 * f0 + r01 * f1 + r02 * f2
    g1 = r10 * f0 + r11 * f1 + r12 * f2
    g2 = r20 * f0 + r21 * f1 + r22 * f2
    p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
    return (
        g0,
        g1,
        g2,
        r00 * t0 + r01 * t1 + r02 * t2 + (p1 * g2 - p2 * g1),
        r10 * t0 + r11 * t1 + r12 * t2 + (p2 * g0 - p0 * g2),
        r20 * t0 + r21 * t1 + r22 * t2 + (p0 * g1 - p1 * g0),
    )


@kernel
def inertia_times(Y: Any, o: int, l0: float, l1: float, l2: float, w0: float, w1: float,
                  w2: float) -> Any:  # fmt: skip
    """Y · (l, w) for the inertia (m, h, I) at Y[o : o + 10] (a 1-d view): the force, 6 values.

    f = m l − h × w, t = I w + h × l.
    """
    m, h0, h1, h2 = Y[o], Y[o + 1], Y[o + 2], Y[o + 3]
    ixx, ixy, ixz, iyy, iyz, izz = Y[o + 4], Y[o + 5], Y[o + 6], Y[o + 7], Y[o + 8], Y[o + 9]
    return (
        m * l0 - (h1 * w2 - h2 * w1),
        m * l1 - (h2 * w0 - h0 * w2),
        m * l2 - (h0 * w1 - h1 * w0),
        ixx * w0 + ixy * w1 + ixz * w2 + (h1 * l2 - h2 * l1),
        ixy * w0 + iyy * w1 + iyz * w2 + (h2 * l0 - h0 * l2),
        ixz * w0 + iyz * w1 + izz * w2 + (h0 * l1 - h1 * l0),
    )


@kernel
def inertia_to_parent_add(work: Any, i: int, Y: Any, o: int, out: Any, oo: int) -> None:
    """out[oo : oo + 10] += liMi · Y[o : o + 10]: an inertia (m, h, I) of body i's frame in its
    parent's (``work``: body i's placement, rows W_R, W_P).

    h' = R h + m p, I' = R I Rᵀ + 2 (g·p) 1 − (p gᵀ + g pᵀ) + m (|p|² 1 − p pᵀ), g = R h.
    """
    m, h0, h1, h2 = Y[o], Y[o + 1], Y[o + 2], Y[o + 3]
    r00, r01, r02 = work[W_R, i], work[W_R + 1, i], work[W_R + 2, i]
    r10, r11, r12 = work[W_R + 3, i], work[W_R + 4, i], work[W_R + 5, i]
    r20, r21, r22 = work[W_R + 6, i], work[W_R + 7, i], work[W_R + 8, i]
    g0 = r00 * h0 + r01 * h1 + r02 * h2
    g1 = r10 * h0 + r11 * h1 + r12 * h2
    g2 = r20 * h0 + r21 * h1 + r22 * h2
    p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
    x0, x1, x2, x3, x4, x5 = rotate_symmetric(
        work, i, Y[o + 4], Y[o + 5], Y[o + 6], Y[o + 7], Y[o + 8], Y[o + 9]
    )
    gp2 = 2.0 * (g0 * p0 + g1 * p1 + g2 * p2)
    pp = p0 * p0 + p1 * p1 + p2 * p2
    out[oo] += m
    out[oo + 1] += g0 + m * p0
    out[oo + 2] += g1 + m * p1
    out[oo + 3] += g2 + m * p2
    out[oo + 4] += x0 + gp2 - 2.0 * p0 * g0 + m * (pp - p0 * p0)
    out[oo + 5] += x1 - (p0 * g1 + g0 * p1) - m * p0 * p1
    out[oo + 6] += x2 - (p0 * g2 + g0 * p2) - m * p0 * p2
    out[oo + 7] += x3 + gp2 - 2.0 * p1 * g1 + m * (pp - p1 * p1)
    out[oo + 8] += x4 - (p1 * g2 + g1 * p2) - m * p1 * p2
    out[oo + 9] += x5 + gp2 - 2.0 * p2 * g2 + m * (pp - p2 * p2)


@kernel
def joint_axis(theta: Any, i: int) -> Any:
    """(prismatic?, u0, u1, u2) of joint i."""
    o = int(theta[H_AXIS]) + 3 * i
    prismatic = int(theta[int(theta[H_TYPE]) + i]) == PRISMATIC
    return prismatic, theta[o], theta[o + 1], theta[o + 2]
