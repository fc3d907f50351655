"""The Lagrange formulation of §2.1 in sympy: B, C, g, U and τ, and the regressor Y with its
parameter vector π, derived (not typed in) for any :class:`SymbolicChain`.

Two independent derivations:

* :func:`derive_dynamics` follows eq. 2.34 (kinetic energy from the links' centre-of-mass
  Jacobians and the rotors' Jacobians), eq. 2.38 and 2.45 (potential energy, gravity) and
  eq. 2.50–2.51 (Christoffel symbols, by symbolic differentiation of B).
* :func:`derive_regressor` writes the Lagrangian as eq. 2.57 and 2.62 do, linear in symbols
  π_i for the 11 parameters of eq. 2.64 of each augmented link, applies the Lagrange equations
  τ_k = d/dt ∂L/∂q̇_k − ∂L/∂q_k (eq. 2.2, 2.66), and reads Y off as ∂τ/∂π (exact: τ is linear
  in π). π in the physical parameters follows from eq. 2.56–2.61 (Steiner, rotor i + 1 joined
  to link i). Columns of Y that vanish, and entries of π that are zero for this robot, are
  dropped — the seed's "non-null parameters" of eq. 2.70.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.lagrange.regressor import PARAMETERS_PER_JOINT
from robustarm.models.lagrange.symbolic.chain import SymbolicChain, skew

_TENSOR_ENTRIES = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


@dataclass(frozen=True)
class Dynamics:
    """The model of eq. 2.48 without friction, in sympy.

    B (n, n) eq. 2.34; christoffel[i][j][k] = c_ijk eq. 2.51; C (n, n) eq. 2.50;
    g (n, 1) eq. 2.45; U eq. 2.38; tau = B q̈ + C q̇ + g (n, 1).
    """

    B: sp.ImmutableMatrix
    christoffel: tuple[tuple[tuple[sp.Expr, ...], ...], ...]
    C: sp.ImmutableMatrix
    g: sp.ImmutableMatrix
    U: sp.Expr
    tau: sp.ImmutableMatrix


def derive_dynamics(chain: SymbolicChain) -> Dynamics:
    """B, C, g, U and τ of ``chain`` (eq. 2.34, 2.38, 2.45, 2.50–2.51), simplified."""
    n = chain.n
    g0 = sp.Matrix(chain.gravity)
    B, g, U = sp.zeros(n, n), sp.zeros(n, 1), sp.Integer(0)
    for i, link in enumerate(chain.links):  # link i + 1, fixed to frame i + 1 (eq. 2.24)
        R, p = chain.frames[i + 1]
        com = p + R * sp.Matrix(link.com)
        JP, JO = chain.jacobian(i + 1, com)
        B += link.mass * JP.T * JP + JO.T * R * link.inertia * R.T * JO
        g -= link.mass * JP.T * g0
        U -= link.mass * (g0.T * com)[0]
    for i, rotor in enumerate(chain.rotors):  # rotor i + 1, on frame i, axis z_i (eq. 2.32)
        p = chain.frames[i][1]
        JP, JO = chain.jacobian(i, p)
        z = chain.axis(i)
        JO[:, i] = JO[:, i] + rotor.gear_ratio * z  # ω_m = ω_i + k_r q̇ z (eq. 2.27, 2.31)
        It = rotor.transverse_inertia
        inertia = It * sp.eye(3) + (rotor.inertia - It) * z * z.T  # axially symmetric rotor
        B += rotor.mass * JP.T * JP + JO.T * inertia * JO
        g -= rotor.mass * JP.T * g0
        U -= rotor.mass * (g0.T * p)[0]
    v = chain.variables
    B = chain.reduce(B)
    dB = [B.applyfunc(lambda e, k=k: v.diff(e, k)) for k in range(n)]  # dB[k][i, j] = ∂b_ij/∂q_k
    c = tuple(
        tuple(
            tuple(v.reduce((dB[k][i, j] + dB[j][i, k] - dB[i][j, k]) / 2) for k in range(n))
            for j in range(n)
        )
        for i in range(n)
    )
    C = sp.ImmutableMatrix(n, n, lambda i, j: sum(c[i][j][k] * chain.dq[k] for k in range(n)))
    tau = chain.reduce(B * sp.Matrix(chain.ddq) + C * sp.Matrix(chain.dq) + g)
    return Dynamics(B, c, C, chain.reduce(g), v.reduce(U), tau)


@dataclass(frozen=True)
class SymbolicRegressor:
    """τ = Y π (eq. 2.68), Y (n, p) in the state and geometry, π (p, 1) in the physical
    parameters; names[j] says which entry of eq. 2.64 column j is (e.g. "Izz_1");
    full_size = 11 n, the count before the null columns and parameters were dropped."""

    Y: sp.ImmutableMatrix
    pi: sp.ImmutableMatrix
    names: tuple[str, ...]
    full_size: int


def standard_parameter_symbols(chain: SymbolicChain) -> list[sp.Expr]:
    """π (11 n entries) of eq. 2.64 in the physical parameters (eq. 2.56–2.61)."""
    out: list[sp.Expr] = []
    for i, link in enumerate(chain.links):
        r = sp.Matrix(link.com)
        mass = link.mass
        inertia = sp.Matrix(link.inertia) + link.mass * ((r.T * r)[0] * sp.eye(3) - r * r.T)
        if i + 1 < chain.n:  # rotor i + 2 rides on link i + 1, at its frame origin
            rotor = chain.rotors[i + 1]
            mass = mass + rotor.mass
            t = rotor.transverse_inertia
            inertia = inertia + sp.diag(t, t, rotor.inertia)
        out += [mass, *(link.mass * r)]
        out += [sp.expand(inertia[a, b]) if a != b else inertia[a, b] for a, b in _TENSOR_ENTRIES]
        out.append(chain.rotors[i].inertia)
    return out


def full_regressor(chain: SymbolicChain) -> sp.ImmutableMatrix:
    """Y (n, 11 n) of ``chain``, every column of eq. 2.64's π (none dropped), from the
    Lagrangian of eq. 2.57, 2.62–2.63 (see module doc)."""
    n = chain.n
    g0 = sp.Matrix(chain.gravity)
    dq = sp.Matrix(chain.dq)
    symbols: list[sp.Symbol] = []
    L = sp.Integer(0)
    for i in range(n):
        pi_i = sp.symbols([f"π_{name}_{i + 1}" for name in PARAMETERS_PER_JOINT], real=True)
        symbols += pi_i
        m, h, entries, I_m = pi_i[0], sp.Matrix(pi_i[1:4]), pi_i[4:10], pi_i[10]
        I_hat = sp.zeros(3, 3)
        for (a, b), value in zip(_TENSOR_ENTRIES, entries, strict=True):
            I_hat[a, b] = I_hat[b, a] = value
        R, p = chain.frames[i + 1]
        JP, JO = chain.jacobian(i + 1, p)
        v, w = JP * dq, JO * dq
        # eq. 2.57 in base axes: ½ m vᵀv + vᵀ S(ω) R h + ½ ωᵀ R Î Rᵀ ω
        T = m * (v.T * v)[0] / 2 + (v.T * skew(w) * R * h)[0] + (w.T * R * I_hat * R.T * w)[0] / 2
        # rotor i + 1 on frame i: k q̇ I_m z_iᵀ ω_i + ½ k² q̇² I_m (the rest is in link i's Î)
        k_r, z = chain.rotors[i].gear_ratio, chain.axis(i)
        w_i = chain.jacobian(i, chain.frames[i][1])[1] * dq
        T += I_m * (k_r * chain.dq[i] * (z.T * w_i)[0] + k_r**2 * chain.dq[i] ** 2 / 2)
        U = -(g0.T * (m * p + R * h))[0]  # eq. 2.62
        L += T - U
    v = chain.variables
    L = v.reduce(L)
    tau = []
    for k in range(n):  # τ_k = d/dt ∂L/∂q̇_k − ∂L/∂q_k, with d/dt = Σ_j (q̇_j ∂/∂q_j + q̈_j ∂/∂q̇_j)
        p_k = sp.diff(L, chain.dq[k])
        dt = sum(v.diff(p_k, j) * chain.dq[j] for j in range(n))
        dt += sum(sp.diff(p_k, dqj) * ddqj for dqj, ddqj in zip(chain.dq, chain.ddq, strict=True))
        tau.append(dt - v.diff(L, k))
    return chain.reduce(sp.Matrix(tau).jacobian(symbols))


def derive_regressor(chain: SymbolicChain) -> SymbolicRegressor:
    """Y and π of ``chain`` from the Lagrangian of eq. 2.57, 2.62–2.63 (see module doc)."""
    Y_full = full_regressor(chain)
    count = Y_full.shape[1]
    pi_full = standard_parameter_symbols(chain)
    keep = [
        j for j in range(count) if any(e != 0 for e in Y_full[:, j]) and sp.expand(pi_full[j]) != 0
    ]
    names = tuple(f"{PARAMETERS_PER_JOINT[j % 11]}_{j // 11 + 1}" for j in keep)
    return SymbolicRegressor(
        sp.ImmutableMatrix(Y_full[:, keep]),
        sp.ImmutableMatrix([pi_full[j] for j in keep]),
        names,
        count,
    )
