"""The Christoffel-form Coriolis matrix of a packed tree (for PD+ in the compiled loop).

Pinocchio's ``computeCoriolisMatrix`` (Echeandia & Wensing's body-level factorisation), in the
conventions of :mod:`robustarm.models.tree.recursions.rigid_body`, over the world frame so that
subtree sums need
no frame changes.
"""

from __future__ import annotations

from typing import Any

from robustarm.kernels import kernel
from robustarm.models.tree.recursions.spatial import (
    H_INERTIA,
    H_N,
    H_PARENT,
    W_A,
    W_BL,
    W_BR,
    W_F,
    W_P,
    W_R,
    W_V,
    W_YC,
    cross,
    inertia_times,
    inertia_to_parent_add,
    joint_axis,
    joint_placement_into,
)


@kernel
def coriolis_into(theta: Any, q: Any, dq: Any, C: Any, work: Any) -> None:
    """C = C(q, q̇) (n, n) in the Christoffel form (Ḃ − 2C skew), as
    ``pinocchio.computeCoriolisMatrix``.

    In the world frame (o): C = Σ_b J_bᵀ (Y_b J̇_b + B_b J_b) with
    B(Y, v) = ½ (v×* Y − Y v× + (Y v)×̄*) = [[0, −[l]×], [0, ½ (W I − I W − L H − H L − [t]×)]]
    (W = [ω]×, L = [v_lin]×, H = [h]×, (l, t) = Y v); the columns of J_b are S_k^o of b's
    ancestors k and J̇'s are v_k × S_k^o. Grouped by subtrees: C[j, i] = S_jᵀ (Yc_i J̇_i +
    Bc_i S_i) for j an ancestor of i (or i), C[i, k] = (Yc_i S_i)ᵀ J̇_k + (Bc_iᵀ S_i)ᵀ S_k for k
    a strict ancestor, with Yc, Bc summed over the subtree.
    """
    n = int(theta[H_N])
    o_par, o_in = int(theta[H_PARENT]), int(theta[H_INERTIA])
    for i in range(n):
        for j in range(n):
            C[i, j] = 0.0
    # Forward: oMi (into W_R, W_P), ov (W_V), S^o (W_A), J̇ column (W_F), world Y (W_YC), B.
    for i in range(n):
        joint_placement_into(theta, i, q[i], work)
        par = int(theta[o_par + i])
        if par >= 0:
            # oMi = oM_par · liMi, written over liMi.
            l0, l1, l2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
            for c in range(3):
                x0, x1, x2 = work[W_R + c, i], work[W_R + 3 + c, i], work[W_R + 6 + c, i]
                for r in range(3):
                    work[W_R + 3 * r + c, i] = (
                        work[W_R + 3 * r, par] * x0
                        + work[W_R + 3 * r + 1, par] * x1
                        + work[W_R + 3 * r + 2, par] * x2
                    )
            for r in range(3):
                work[W_P + r, i] = work[W_P + r, par] + (
                    work[W_R + 3 * r, par] * l0
                    + work[W_R + 3 * r + 1, par] * l1
                    + work[W_R + 3 * r + 2, par] * l2
                )
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        r0 = work[W_R, i] * u0 + work[W_R + 1, i] * u1 + work[W_R + 2, i] * u2
        r1 = work[W_R + 3, i] * u0 + work[W_R + 4, i] * u1 + work[W_R + 5, i] * u2
        r2 = work[W_R + 6, i] * u0 + work[W_R + 7, i] * u1 + work[W_R + 8, i] * u2
        p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
        if prismatic:
            sl0, sl1, sl2, sw0, sw1, sw2 = r0, r1, r2, 0.0, 0.0, 0.0
        else:
            sl0, sl1, sl2 = cross(p0, p1, p2, r0, r1, r2)
            sw0, sw1, sw2 = r0, r1, r2
        x = dq[i]
        vl0, vl1, vl2, vw0, vw1, vw2 = sl0 * x, sl1 * x, sl2 * x, sw0 * x, sw1 * x, sw2 * x
        if par >= 0:
            vl0, vl1, vl2 = vl0 + work[W_V, par], vl1 + work[W_V + 1, par], vl2 + work[W_V + 2, par]
            vw0, vw1, vw2 = (
                vw0 + work[W_V + 3, par], vw1 + work[W_V + 4, par], vw2 + work[W_V + 5, par]
            )  # fmt: skip
        work[W_V, i], work[W_V + 1, i], work[W_V + 2, i] = vl0, vl1, vl2
        work[W_V + 3, i], work[W_V + 4, i], work[W_V + 5, i] = vw0, vw1, vw2
        work[W_A, i], work[W_A + 1, i], work[W_A + 2, i] = sl0, sl1, sl2
        work[W_A + 3, i], work[W_A + 4, i], work[W_A + 5, i] = sw0, sw1, sw2
        # J̇ column = ov × S^o
        a0, a1, a2 = cross(vw0, vw1, vw2, sl0, sl1, sl2)
        b0, b1, b2 = cross(vl0, vl1, vl2, sw0, sw1, sw2)
        c0, c1, c2 = cross(vw0, vw1, vw2, sw0, sw1, sw2)
        work[W_F, i], work[W_F + 1, i], work[W_F + 2, i] = a0 + b0, a1 + b1, a2 + b2
        work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i] = c0, c1, c2
        # The body's inertia in the world frame.
        for k in range(10):
            work[W_YC + k, i] = 0.0
        inertia_to_parent_add(work, i, theta, o_in + 10 * i, work[:, i], W_YC)
        Y = work[:, i]
        l0, l1, l2, t0, t1, t2 = inertia_times(Y, W_YC, vl0, vl1, vl2, vw0, vw1, vw2)
        work[W_BL, i], work[W_BL + 1, i], work[W_BL + 2, i] = l0, l1, l2
        coriolis_body_block_into(work, i, vl0, vl1, vl2, vw0, vw1, vw2, t0, t1, t2)
    # Backward: the columns of C by subtree, then the subtree's Y and B handed up.
    for i in range(n - 1, -1, -1):
        Y = work[:, i]
        sl0, sl1, sl2 = work[W_A, i], work[W_A + 1, i], work[W_A + 2, i]
        sw0, sw1, sw2 = work[W_A + 3, i], work[W_A + 4, i], work[W_A + 5, i]
        jl0, jl1, jl2 = work[W_F, i], work[W_F + 1, i], work[W_F + 2, i]
        jw0, jw1, jw2 = work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i]
        l0, l1, l2 = work[W_BL, i], work[W_BL + 1, i], work[W_BL + 2, i]
        br = W_BR
        # F1 = Yc J̇_i + Bc S_i, Bc S = (−l × S_w, BR S_w)
        f0, f1, f2, t0, t1, t2 = inertia_times(Y, W_YC, jl0, jl1, jl2, jw0, jw1, jw2)
        c0, c1, c2 = cross(l0, l1, l2, sw0, sw1, sw2)
        f0, f1, f2 = f0 - c0, f1 - c1, f2 - c2
        t0 += work[br, i] * sw0 + work[br + 1, i] * sw1 + work[br + 2, i] * sw2
        t1 += work[br + 3, i] * sw0 + work[br + 4, i] * sw1 + work[br + 5, i] * sw2
        t2 += work[br + 6, i] * sw0 + work[br + 7, i] * sw1 + work[br + 8, i] * sw2
        # G1 = Yc S_i; G2 = Bcᵀ S_i = (0, l × S_l + BRᵀ S_w)
        g0, g1, g2, h0, h1, h2 = inertia_times(Y, W_YC, sl0, sl1, sl2, sw0, sw1, sw2)
        k0, k1, k2 = cross(l0, l1, l2, sl0, sl1, sl2)
        k0 += work[br, i] * sw0 + work[br + 3, i] * sw1 + work[br + 6, i] * sw2
        k1 += work[br + 1, i] * sw0 + work[br + 4, i] * sw1 + work[br + 7, i] * sw2
        k2 += work[br + 2, i] * sw0 + work[br + 5, i] * sw1 + work[br + 8, i] * sw2
        C[i, i] = sl0 * f0 + sl1 * f1 + sl2 * f2 + sw0 * t0 + sw1 * t1 + sw2 * t2
        j = int(theta[o_par + i])
        while j >= 0:
            C[j, i] = (
                work[W_A, j] * f0 + work[W_A + 1, j] * f1 + work[W_A + 2, j] * f2
                + work[W_A + 3, j] * t0 + work[W_A + 4, j] * t1 + work[W_A + 5, j] * t2
            )  # fmt: skip
            C[i, j] = (
                g0 * work[W_F, j] + g1 * work[W_F + 1, j] + g2 * work[W_F + 2, j]
                + h0 * work[W_F + 3, j] + h1 * work[W_F + 4, j] + h2 * work[W_F + 5, j]
                + k0 * work[W_A + 3, j] + k1 * work[W_A + 4, j] + k2 * work[W_A + 5, j]
            )  # fmt: skip
            j = int(theta[o_par + j])
        par = int(theta[o_par + i])
        if par >= 0:
            for k in range(10):
                work[W_YC + k, par] += work[W_YC + k, i]
            for k in range(3):
                work[W_BL + k, par] += work[W_BL + k, i]
            for k in range(9):
                work[W_BR + k, par] += work[W_BR + k, i]


@kernel
def coriolis_body_block_into(work: Any, i: int, vl0: float, vl1: float, vl2: float, w0: float,
                             w1: float, w2: float, t0: float, t1: float,
                             t2: float) -> None:  # fmt: skip
    """BR = ½ (W I − I W − L H − H L − [t]×) of body i into work rows W_BR (row-major), from its
    world inertia (W_YC: h, I) and velocity (v_lin, ω); W = [ω]×, L = [v_lin]×, H = [h]×."""
    h0, h1, h2 = work[W_YC + 1, i], work[W_YC + 2, i], work[W_YC + 3, i]
    i00, i01, i02 = work[W_YC + 4, i], work[W_YC + 5, i], work[W_YC + 6, i]
    i11, i12, i22 = work[W_YC + 7, i], work[W_YC + 8, i], work[W_YC + 9, i]
    # W I: column c = ω × (column c of I)
    a00, a10, a20 = cross(w0, w1, w2, i00, i01, i02)
    a01, a11, a21 = cross(w0, w1, w2, i01, i11, i12)
    a02, a12, a22 = cross(w0, w1, w2, i02, i12, i22)
    # W I − I W = W I + (W I)ᵀ (I symmetric, Wᵀ = −W). L H + H L = h vᵀ + v hᵀ − 2 (v·h) 1.
    vh = vl0 * h0 + vl1 * h1 + vl2 * h2
    work[W_BR, i] = 0.5 * (2.0 * a00 - (2.0 * h0 * vl0 - 2.0 * vh))
    work[W_BR + 4, i] = 0.5 * (2.0 * a11 - (2.0 * h1 * vl1 - 2.0 * vh))
    work[W_BR + 8, i] = 0.5 * (2.0 * a22 - (2.0 * h2 * vl2 - 2.0 * vh))
    # off-diagonal (r, c): (a_rc + a_cr) − (h_r v_c + v_r h_c) − [t]×_rc
    work[W_BR + 1, i] = 0.5 * ((a01 + a10) - (h0 * vl1 + vl0 * h1) + t2)
    work[W_BR + 3, i] = 0.5 * ((a10 + a01) - (h1 * vl0 + vl1 * h0) - t2)
    work[W_BR + 2, i] = 0.5 * ((a02 + a20) - (h0 * vl2 + vl0 * h2) - t1)
    work[W_BR + 6, i] = 0.5 * ((a20 + a02) - (h2 * vl0 + vl2 * h0) + t1)
    work[W_BR + 5, i] = 0.5 * ((a12 + a21) - (h1 * vl2 + vl1 * h2) + t0)
    work[W_BR + 7, i] = 0.5 * ((a21 + a12) - (h2 * vl1 + vl2 * h1) - t0)
