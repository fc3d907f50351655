"""The recursive rigid-body algorithms of a packed tree, for the compiled loop.

Featherstone's recursive Newton–Euler (inverse dynamics), composite rigid-body (B(q)) and
articulated-body (forward dynamics) algorithms, and
(:mod:`robustarm.models.tree.recursions.rigid_body_coriolis`)
the Christoffel-form Coriolis matrix, over a tree of revolute and prismatic joints packed by
:func:`robustarm.models.tree.recursions.tree_pack.pack_tree` into one flat float64 array ``theta``
(its layout is
described there). They compute what Pinocchio's ``rnea``, ``crba``, ``nonLinearEffects``,
``aba``, ``computeGeneralizedGravity`` and ``computeCoriolisMatrix`` compute, in Pinocchio's
conventions, so that a :class:`~robustarm.models.tree.model.PinocchioModel` runs in the
compiled loop with the dynamics its reference path gets from Pinocchio (equal to rounding).

Conventions (Pinocchio's): a spatial motion is ``(linear, angular)``, a force ``(force,
torque)``; body i's frame is its joint's frame after the joint's motion; ``liMi = (R, p)`` maps
body i's coordinates to its parent's (p: body i's origin in the parent's frame); joint i's motion
subspace S_i is ``(0, u)`` (revolute about the unit axis u) or ``(u, 0)`` (prismatic). Spatial
inertias are kept as ``(m, h, I)``: mass, first moment h = m·c and the rotational inertia about
the frame's origin (xx, xy, xz, yy, yz, zz), so that sums and frame changes need no division
(a massless body is fine). The world's acceleration is −g (Pinocchio's trick for gravity).

Every function is a :func:`~robustarm.kernels.kernel`: plain Python that the tape
(:mod:`robustarm.codegen.tape`) runs once on recorded values to print straight-line C for the
compiled loop and ``export`` (the reference path never runs them: it calls Pinocchio). They
allocate nothing; per-body quantities live in ``work``, at least (:data:`WORK_ROWS`, n):
column i holds body i's, one row per component (the ``W_*`` rows of
:mod:`robustarm.models.tree.recursions.spatial`).
"""

from __future__ import annotations

from typing import Any

from robustarm.kernels import kernel
from robustarm.models.tree.recursions.rigid_body_coriolis import coriolis_into
from robustarm.models.tree.recursions.spatial import (
    H_ARMATURE,
    H_GRAVITY,
    H_INERTIA,
    H_N,
    H_PARENT,
    W_A,
    W_C,
    W_D,
    W_F,
    W_IA_A,
    W_IA_B,
    W_IA_D,
    W_P,
    W_U,
    W_UU,
    W_V,
    W_Y,
    WORK_ROWS,
    cross,
    force_act,
    force_act_add,
    inertia_times,
    inertia_to_parent_add,
    joint_axis,
    joint_placement_into,
    motion_act_inv,
    rotate_full,
    rotate_symmetric,
    work_array,
)

__all__ = [
    "WORK_ROWS",
    "aba_into",
    "bias_into",
    "coriolis_into",
    "crba_into",
    "gravity_into",
    "rnea_into",
    "terms_into",
    "work_array",
]


# -- recursive Newton–Euler --------------------------------------------------------------------


@kernel
def rnea_terms_into(theta: Any, q: Any, dq: Any, ddq: Any, with_dq: bool, with_ddq: bool,
                    out: Any, work: Any) -> None:  # fmt: skip
    """τ = B(q) q̈ + C(q, q̇) q̇ + g(q) (armature on B's diagonal) by the recursive Newton–Euler
    algorithm, q̇ taken as 0 unless ``with_dq`` and q̈ as 0 unless ``with_ddq`` (then dq, ddq
    are not read)."""
    n = int(theta[H_N])
    o_par, o_in = int(theta[H_PARENT]), int(theta[H_INERTIA])
    o_arm, o_g = int(theta[H_ARMATURE]), int(theta[H_GRAVITY])
    for i in range(n):
        joint_placement_into(theta, i, q[i], work)
        par = int(theta[o_par + i])
        if par < 0:
            vl0, vl1, vl2, vw0, vw1, vw2 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
            al0, al1, al2 = -theta[o_g], -theta[o_g + 1], -theta[o_g + 2]
            aw0, aw1, aw2 = -theta[o_g + 3], -theta[o_g + 4], -theta[o_g + 5]
        else:
            vl0, vl1, vl2 = work[W_V, par], work[W_V + 1, par], work[W_V + 2, par]
            vw0, vw1, vw2 = work[W_V + 3, par], work[W_V + 4, par], work[W_V + 5, par]
            al0, al1, al2 = work[W_A, par], work[W_A + 1, par], work[W_A + 2, par]
            aw0, aw1, aw2 = work[W_A + 3, par], work[W_A + 4, par], work[W_A + 5, par]
        vl0, vl1, vl2, vw0, vw1, vw2 = motion_act_inv(work, i, vl0, vl1, vl2, vw0, vw1, vw2)
        al0, al1, al2, aw0, aw1, aw2 = motion_act_inv(work, i, al0, al1, al2, aw0, aw1, aw2)
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        if with_dq:
            x = dq[i]
            # v += S q̇; a += v × (S q̇)
            if prismatic:
                vl0, vl1, vl2 = vl0 + u0 * x, vl1 + u1 * x, vl2 + u2 * x
                c0, c1, c2 = cross(vw0, vw1, vw2, u0 * x, u1 * x, u2 * x)
                al0, al1, al2 = al0 + c0, al1 + c1, al2 + c2
            else:
                vw0, vw1, vw2 = vw0 + u0 * x, vw1 + u1 * x, vw2 + u2 * x
                c0, c1, c2 = cross(vl0, vl1, vl2, u0 * x, u1 * x, u2 * x)
                d0, d1, d2 = cross(vw0, vw1, vw2, u0 * x, u1 * x, u2 * x)
                al0, al1, al2 = al0 + c0, al1 + c1, al2 + c2
                aw0, aw1, aw2 = aw0 + d0, aw1 + d1, aw2 + d2
        if with_ddq:
            x = ddq[i]
            if prismatic:
                al0, al1, al2 = al0 + u0 * x, al1 + u1 * x, al2 + u2 * x
            else:
                aw0, aw1, aw2 = aw0 + u0 * x, aw1 + u1 * x, aw2 + u2 * x
        work[W_V, i], work[W_V + 1, i], work[W_V + 2, i] = vl0, vl1, vl2
        work[W_V + 3, i], work[W_V + 4, i], work[W_V + 5, i] = vw0, vw1, vw2
        work[W_A, i], work[W_A + 1, i], work[W_A + 2, i] = al0, al1, al2
        work[W_A + 3, i], work[W_A + 4, i], work[W_A + 5, i] = aw0, aw1, aw2
        # f = Y a + v ×* (Y v)
        o = o_in + 10 * i
        f0, f1, f2, t0, t1, t2 = inertia_times(theta, o, al0, al1, al2, aw0, aw1, aw2)
        if with_dq:
            y0, y1, y2, z0, z1, z2 = inertia_times(theta, o, vl0, vl1, vl2, vw0, vw1, vw2)
            c0, c1, c2 = cross(vw0, vw1, vw2, y0, y1, y2)
            d0, d1, d2 = cross(vw0, vw1, vw2, z0, z1, z2)
            e0, e1, e2 = cross(vl0, vl1, vl2, y0, y1, y2)
            f0, f1, f2 = f0 + c0, f1 + c1, f2 + c2
            t0, t1, t2 = t0 + d0 + e0, t1 + d1 + e1, t2 + d2 + e2
        work[W_F, i], work[W_F + 1, i], work[W_F + 2, i] = f0, f1, f2
        work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i] = t0, t1, t2
    for i in range(n - 1, -1, -1):
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        f0, f1, f2 = work[W_F, i], work[W_F + 1, i], work[W_F + 2, i]
        t0, t1, t2 = work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i]
        # τ_i = S_iᵀ f_i
        tau = u0 * f0 + u1 * f1 + u2 * f2 if prismatic else u0 * t0 + u1 * t1 + u2 * t2
        if with_ddq:
            tau += theta[o_arm + i] * ddq[i]
        out[i] = tau
        par = int(theta[o_par + i])
        if par >= 0:
            force_act_add(work, i, f0, f1, f2, t0, t1, t2, W_F, par)


@kernel
def rnea_into(theta: Any, q: Any, dq: Any, ddq: Any, out: Any, work: Any) -> None:
    """out = τ = B(q) q̈ + C(q, q̇) q̇ + g(q) (n,), as ``pinocchio.rnea``."""
    rnea_terms_into(theta, q, dq, ddq, True, True, out, work)


@kernel
def bias_into(theta: Any, q: Any, dq: Any, out: Any, work: Any) -> None:
    """out = C(q, q̇) q̇ + g(q) (n,), as ``pinocchio.nonLinearEffects``."""
    rnea_terms_into(theta, q, dq, dq, True, False, out, work)


@kernel
def gravity_into(theta: Any, q: Any, out: Any, work: Any) -> None:
    """out = g(q) (n,), as ``pinocchio.computeGeneralizedGravity``."""
    rnea_terms_into(theta, q, q, q, False, False, out, work)


# -- composite rigid-body algorithm ------------------------------------------------------------


@kernel
def crba_into(theta: Any, q: Any, B: Any, work: Any) -> None:
    """B = B(q) (n, n), both triangles, armature on the diagonal, as ``pinocchio.crba``."""
    n = int(theta[H_N])
    o_par, o_in, o_arm = int(theta[H_PARENT]), int(theta[H_INERTIA]), int(theta[H_ARMATURE])
    for i in range(n):
        joint_placement_into(theta, i, q[i], work)
        for k in range(10):
            work[W_Y + k, i] = theta[o_in + 10 * i + k]
        for j in range(n):
            B[i, j] = 0.0
    for i in range(n - 1, -1, -1):
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        Y = work[:, i]
        if prismatic:
            f0, f1, f2, t0, t1, t2 = inertia_times(Y, W_Y, u0, u1, u2, 0.0, 0.0, 0.0)
            B[i, i] = (u0 * f0 + u1 * f1 + u2 * f2) + theta[o_arm + i]
        else:
            f0, f1, f2, t0, t1, t2 = inertia_times(Y, W_Y, 0.0, 0.0, 0.0, u0, u1, u2)
            B[i, i] = (u0 * t0 + u1 * t1 + u2 * t2) + theta[o_arm + i]
        # F = Ycrb_i S_i carried up the chain of ancestors: B[j, i] = S_jᵀ F.
        j = i
        par = int(theta[o_par + j])
        while par >= 0:
            f0, f1, f2, t0, t1, t2 = force_act(work, j, f0, f1, f2, t0, t1, t2)
            j = par
            pj, v0, v1, v2 = joint_axis(theta, j)
            b = v0 * f0 + v1 * f1 + v2 * f2 if pj else v0 * t0 + v1 * t1 + v2 * t2
            B[j, i] = b
            B[i, j] = b
            par = int(theta[o_par + j])
        par = int(theta[o_par + i])
        if par >= 0:
            inertia_to_parent_add(work, i, Y, W_Y, work[:, par], W_Y)


# -- articulated-body algorithm ----------------------------------------------------------------


@kernel
def aba_into(theta: Any, q: Any, dq: Any, tau: Any, out: Any, work: Any) -> None:
    """out = q̈ = B(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) (n,) by the articulated-body algorithm, as
    ``pinocchio.aba`` (armature in D_i). ``tau`` is read before ``out`` is written: they may be
    the same array."""
    n = int(theta[H_N])
    o_par, o_in = int(theta[H_PARENT]), int(theta[H_INERTIA])
    o_g = int(theta[H_GRAVITY])
    # Pass 1, root to leaves: v_i, c_i = v_i × S q̇_i, Ia_i = Y_i, pA_i = v_i ×* (Y_i v_i).
    for i in range(n):
        joint_placement_into(theta, i, q[i], work)
        par = int(theta[o_par + i])
        if par < 0:
            vl0, vl1, vl2, vw0, vw1, vw2 = 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        else:
            vl0, vl1, vl2 = work[W_V, par], work[W_V + 1, par], work[W_V + 2, par]
            vw0, vw1, vw2 = work[W_V + 3, par], work[W_V + 4, par], work[W_V + 5, par]
            vl0, vl1, vl2, vw0, vw1, vw2 = motion_act_inv(work, i, vl0, vl1, vl2, vw0, vw1, vw2)
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        x = dq[i]
        if prismatic:
            vl0, vl1, vl2 = vl0 + u0 * x, vl1 + u1 * x, vl2 + u2 * x
            c0, c1, c2 = cross(vw0, vw1, vw2, u0 * x, u1 * x, u2 * x)
            d0, d1, d2 = 0.0, 0.0, 0.0
        else:
            vw0, vw1, vw2 = vw0 + u0 * x, vw1 + u1 * x, vw2 + u2 * x
            c0, c1, c2 = cross(vl0, vl1, vl2, u0 * x, u1 * x, u2 * x)
            d0, d1, d2 = cross(vw0, vw1, vw2, u0 * x, u1 * x, u2 * x)
        work[W_V, i], work[W_V + 1, i], work[W_V + 2, i] = vl0, vl1, vl2
        work[W_V + 3, i], work[W_V + 4, i], work[W_V + 5, i] = vw0, vw1, vw2
        work[W_C, i], work[W_C + 1, i], work[W_C + 2, i] = c0, c1, c2
        work[W_C + 3, i], work[W_C + 4, i], work[W_C + 5, i] = d0, d1, d2
        o = o_in + 10 * i
        m, h0, h1, h2 = theta[o], theta[o + 1], theta[o + 2], theta[o + 3]
        work[W_IA_A, i], work[W_IA_A + 1, i], work[W_IA_A + 2, i] = m, 0.0, 0.0
        work[W_IA_A + 3, i], work[W_IA_A + 4, i], work[W_IA_A + 5, i] = m, 0.0, m
        # B = −[h]×
        work[W_IA_B, i], work[W_IA_B + 1, i], work[W_IA_B + 2, i] = 0.0, h2, -h1
        work[W_IA_B + 3, i], work[W_IA_B + 4, i], work[W_IA_B + 5, i] = -h2, 0.0, h0
        work[W_IA_B + 6, i], work[W_IA_B + 7, i], work[W_IA_B + 8, i] = h1, -h0, 0.0
        for k in range(6):
            work[W_IA_D + k, i] = theta[o + 4 + k]
        y0, y1, y2, z0, z1, z2 = inertia_times(theta, o, vl0, vl1, vl2, vw0, vw1, vw2)
        c0, c1, c2 = cross(vw0, vw1, vw2, y0, y1, y2)
        d0, d1, d2 = cross(vw0, vw1, vw2, z0, z1, z2)
        e0, e1, e2 = cross(vl0, vl1, vl2, y0, y1, y2)
        work[W_F, i], work[W_F + 1, i], work[W_F + 2, i] = c0, c1, c2
        work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i] = d0 + e0, d1 + e1, d2 + e2
    # Pass 2, leaves to root: U_i, D_i, u_i; the articulated inertia and bias force handed up.
    for i in range(n - 1, -1, -1):
        aba_backward_step(theta, i, tau[i], work)
    # Pass 3, root to leaves: a_i and q̈_i.
    for i in range(n):
        par = int(theta[o_par + i])
        if par < 0:
            al0, al1, al2 = -theta[o_g], -theta[o_g + 1], -theta[o_g + 2]
            aw0, aw1, aw2 = -theta[o_g + 3], -theta[o_g + 4], -theta[o_g + 5]
        else:
            al0, al1, al2 = work[W_A, par], work[W_A + 1, par], work[W_A + 2, par]
            aw0, aw1, aw2 = work[W_A + 3, par], work[W_A + 4, par], work[W_A + 5, par]
        al0, al1, al2, aw0, aw1, aw2 = motion_act_inv(work, i, al0, al1, al2, aw0, aw1, aw2)
        al0, al1, al2 = al0 + work[W_C, i], al1 + work[W_C + 1, i], al2 + work[W_C + 2, i]
        aw0, aw1, aw2 = aw0 + work[W_C + 3, i], aw1 + work[W_C + 4, i], aw2 + work[W_C + 5, i]
        Ua = (
            work[W_U, i] * al0 + work[W_U + 1, i] * al1 + work[W_U + 2, i] * al2
            + work[W_U + 3, i] * aw0 + work[W_U + 4, i] * aw1 + work[W_U + 5, i] * aw2
        )  # fmt: skip
        x = (work[W_UU, i] - Ua) / work[W_D, i]
        out[i] = x
        prismatic, u0, u1, u2 = joint_axis(theta, i)
        if prismatic:
            al0, al1, al2 = al0 + u0 * x, al1 + u1 * x, al2 + u2 * x
        else:
            aw0, aw1, aw2 = aw0 + u0 * x, aw1 + u1 * x, aw2 + u2 * x
        work[W_A, i], work[W_A + 1, i], work[W_A + 2, i] = al0, al1, al2
        work[W_A + 3, i], work[W_A + 4, i], work[W_A + 5, i] = aw0, aw1, aw2


@kernel
def aba_backward_step(theta: Any, i: int, tau_i: float, work: Any) -> None:
    """Pass 2 of the ABA for body i: U = Ia S, D = Sᵀ U + armature, u = τ − Sᵀ pA; then
    Ia − U Uᵀ/D and pA + (Ia − U Uᵀ/D) c + U u/D go to the parent, in its frame."""
    A0, A1, A2 = work[W_IA_A, i], work[W_IA_A + 1, i], work[W_IA_A + 2, i]
    A3, A4, A5 = work[W_IA_A + 3, i], work[W_IA_A + 4, i], work[W_IA_A + 5, i]
    b00, b01, b02 = work[W_IA_B, i], work[W_IA_B + 1, i], work[W_IA_B + 2, i]
    b10, b11, b12 = work[W_IA_B + 3, i], work[W_IA_B + 4, i], work[W_IA_B + 5, i]
    b20, b21, b22 = work[W_IA_B + 6, i], work[W_IA_B + 7, i], work[W_IA_B + 8, i]
    D0, D1, D2 = work[W_IA_D, i], work[W_IA_D + 1, i], work[W_IA_D + 2, i]
    D3, D4, D5 = work[W_IA_D + 3, i], work[W_IA_D + 4, i], work[W_IA_D + 5, i]
    pf0, pf1, pf2 = work[W_F, i], work[W_F + 1, i], work[W_F + 2, i]
    pt0, pt1, pt2 = work[W_F + 3, i], work[W_F + 4, i], work[W_F + 5, i]
    prismatic, u0, u1, u2 = joint_axis(theta, i)
    if prismatic:  # S = (u, 0): U = (A u, Bᵀ u)
        U0 = A0 * u0 + A1 * u1 + A2 * u2
        U1 = A1 * u0 + A3 * u1 + A4 * u2
        U2 = A2 * u0 + A4 * u1 + A5 * u2
        U3 = b00 * u0 + b10 * u1 + b20 * u2
        U4 = b01 * u0 + b11 * u1 + b21 * u2
        U5 = b02 * u0 + b12 * u1 + b22 * u2
        Dii = u0 * U0 + u1 * U1 + u2 * U2
        ui = tau_i - (u0 * pf0 + u1 * pf1 + u2 * pf2)
    else:  # S = (0, u): U = (B u, D u)
        U0 = b00 * u0 + b01 * u1 + b02 * u2
        U1 = b10 * u0 + b11 * u1 + b12 * u2
        U2 = b20 * u0 + b21 * u1 + b22 * u2
        U3 = D0 * u0 + D1 * u1 + D2 * u2
        U4 = D1 * u0 + D3 * u1 + D4 * u2
        U5 = D2 * u0 + D4 * u1 + D5 * u2
        Dii = u0 * U3 + u1 * U4 + u2 * U5
        ui = tau_i - (u0 * pt0 + u1 * pt1 + u2 * pt2)
    Dii += theta[int(theta[H_ARMATURE]) + i]
    work[W_U, i], work[W_U + 1, i], work[W_U + 2, i] = U0, U1, U2
    work[W_U + 3, i], work[W_U + 4, i], work[W_U + 5, i] = U3, U4, U5
    work[W_D, i], work[W_UU, i] = Dii, ui
    par = int(theta[int(theta[H_PARENT]) + i])
    if par < 0:
        return
    inv = 1.0 / Dii
    # Ia − U Uᵀ/D, by blocks.
    V0, V1, V2, V3, V4, V5 = U0 * inv, U1 * inv, U2 * inv, U3 * inv, U4 * inv, U5 * inv
    A0, A1, A2 = A0 - U0 * V0, A1 - U0 * V1, A2 - U0 * V2
    A3, A4, A5 = A3 - U1 * V1, A4 - U1 * V2, A5 - U2 * V2
    b00, b01, b02 = b00 - V0 * U3, b01 - V0 * U4, b02 - V0 * U5
    b10, b11, b12 = b10 - V1 * U3, b11 - V1 * U4, b12 - V1 * U5
    b20, b21, b22 = b20 - V2 * U3, b21 - V2 * U4, b22 - V2 * U5
    D0, D1, D2 = D0 - U3 * V3, D1 - U3 * V4, D2 - U3 * V5
    D3, D4, D5 = D3 - U4 * V4, D4 - U4 * V5, D5 - U5 * V5
    # pa = pA + Ia_a c + U u/D, handed to the parent.
    c0, c1, c2 = work[W_C, i], work[W_C + 1, i], work[W_C + 2, i]
    d0, d1, d2 = work[W_C + 3, i], work[W_C + 4, i], work[W_C + 5, i]
    x = ui * inv
    f0 = pf0 + (A0 * c0 + A1 * c1 + A2 * c2) + (b00 * d0 + b01 * d1 + b02 * d2) + U0 * x
    f1 = pf1 + (A1 * c0 + A3 * c1 + A4 * c2) + (b10 * d0 + b11 * d1 + b12 * d2) + U1 * x
    f2 = pf2 + (A2 * c0 + A4 * c1 + A5 * c2) + (b20 * d0 + b21 * d1 + b22 * d2) + U2 * x
    t0 = pt0 + (b00 * c0 + b10 * c1 + b20 * c2) + (D0 * d0 + D1 * d1 + D2 * d2) + U3 * x
    t1 = pt1 + (b01 * c0 + b11 * c1 + b21 * c2) + (D1 * d0 + D3 * d1 + D4 * d2) + U4 * x
    t2 = pt2 + (b02 * c0 + b12 * c1 + b22 * c2) + (D2 * d0 + D4 * d1 + D5 * d2) + U5 * x
    force_act_add(work, i, f0, f1, f2, t0, t1, t2, W_F, par)
    # X Ia_a Xᵀ with X = [[R, 0], [P R, R]], P = [p]×: rotate the blocks (A', B', D'), then
    # A'' = A', B'' = B' − A' P, D'' = D' + G + Gᵀ − P A' P with G = P B'.
    a0, a1, a2, a3, a4, a5 = rotate_symmetric(work, i, A0, A1, A2, A3, A4, A5)
    e0, e1, e2, e3, e4, e5 = rotate_symmetric(work, i, D0, D1, D2, D3, D4, D5)
    work[W_IA_B, i], work[W_IA_B + 1, i], work[W_IA_B + 2, i] = b00, b01, b02
    work[W_IA_B + 3, i], work[W_IA_B + 4, i], work[W_IA_B + 5, i] = b10, b11, b12
    work[W_IA_B + 6, i], work[W_IA_B + 7, i], work[W_IA_B + 8, i] = b20, b21, b22
    s00, s01, s02, s10, s11, s12, s20, s21, s22 = rotate_full(work, i, W_IA_B)
    p0, p1, p2 = work[W_P, i], work[W_P + 1, i], work[W_P + 2, i]
    # E = A' P: row r of X P is (row r of X) × p.
    E00, E01, E02 = cross(a0, a1, a2, p0, p1, p2)
    E10, E11, E12 = cross(a1, a3, a4, p0, p1, p2)
    E20, E21, E22 = cross(a2, a4, a5, p0, p1, p2)
    # G = P B': column c of P X is p × (column c of X).
    G00, G10, G20 = cross(p0, p1, p2, s00, s10, s20)
    G01, G11, G21 = cross(p0, p1, p2, s01, s11, s21)
    G02, G12, G22 = cross(p0, p1, p2, s02, s12, s22)
    # H = P E (symmetric): column c of P E.
    H00, _h10, _h20 = cross(p0, p1, p2, E00, E10, E20)
    H01, H11, _h21 = cross(p0, p1, p2, E01, E11, E21)
    H02, H12, H22 = cross(p0, p1, p2, E02, E12, E22)
    work[W_IA_A, par] += a0
    work[W_IA_A + 1, par] += a1
    work[W_IA_A + 2, par] += a2
    work[W_IA_A + 3, par] += a3
    work[W_IA_A + 4, par] += a4
    work[W_IA_A + 5, par] += a5
    work[W_IA_B, par] += s00 - E00
    work[W_IA_B + 1, par] += s01 - E01
    work[W_IA_B + 2, par] += s02 - E02
    work[W_IA_B + 3, par] += s10 - E10
    work[W_IA_B + 4, par] += s11 - E11
    work[W_IA_B + 5, par] += s12 - E12
    work[W_IA_B + 6, par] += s20 - E20
    work[W_IA_B + 7, par] += s21 - E21
    work[W_IA_B + 8, par] += s22 - E22
    work[W_IA_D, par] += e0 + 2.0 * G00 - H00
    work[W_IA_D + 1, par] += e1 + (G01 + G10) - H01
    work[W_IA_D + 2, par] += e2 + (G02 + G20) - H02
    work[W_IA_D + 3, par] += e3 + 2.0 * G11 - H11
    work[W_IA_D + 4, par] += e4 + (G12 + G21) - H12
    work[W_IA_D + 5, par] += e5 + 2.0 * G22 - H22


@kernel
def terms_into(theta: Any, q: Any, dq: Any, B: Any, C: Any, g: Any, work: Any) -> None:
    """B(q), C(q, q̇) (Christoffel form) and g(q) of the tree into B, C (n, n) and g (n,)."""
    crba_into(theta, q, B, work)
    coriolis_into(theta, q, dq, C, work)
    gravity_into(theta, q, g, work)
