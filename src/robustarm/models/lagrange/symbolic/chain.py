"""A serial chain with symbolic parameters, and its kinematics in sympy (eq. 2.20–2.31).

The same description as :class:`robustarm.models.lagrange.dh_chain.DHChain` (standard DH
frames
at the far end of each link, rotor i on link i − 1 at the origin of frame i − 1 spinning about
z_{i−1}), with every number a sympy expression, so a robot can say "the centre of mass is at
l1 − a1 along x" rather than give a value.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.lagrange.dh_chain import JointKind
from robustarm.models.lagrange.symbolic.trig import JointVariables

ZERO = sp.Integer(0)


@dataclass(frozen=True)
class SymJoint:
    """One DH row: kind, and a, α, d, ϑ (the joint variable is added to ϑ or d)."""

    kind: JointKind
    a: sp.Expr = ZERO
    alpha: sp.Expr = ZERO
    d: sp.Expr = ZERO
    theta: sp.Expr = ZERO


@dataclass(frozen=True)
class SymLink:
    """Link mass, centre of mass (3 entries, frame i) and 3 × 3 inertia about it (frame i)."""

    mass: sp.Expr
    com: tuple[sp.Expr, sp.Expr, sp.Expr]
    inertia: sp.ImmutableMatrix


@dataclass(frozen=True)
class SymRotor:
    """Rotor mass, axial moment I_m, gear ratio k_r and transverse moment (see
    :class:`robustarm.models.lagrange.dh_chain.Rotor`)."""

    mass: sp.Expr = ZERO
    inertia: sp.Expr = ZERO
    gear_ratio: sp.Expr = ZERO
    transverse_inertia: sp.Expr = ZERO


def skew(u: sp.Matrix) -> sp.ImmutableMatrix:
    """S(u) with S(u) v = u × v."""
    return sp.ImmutableMatrix([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])


@dataclass(frozen=True)
class SymbolicChain:
    """A serial chain of n joints with symbolic parameters.

    name : a label; joints, links, rotors : one per joint (rotor i + 1 sits on frame i);
    gravity : g_0 (3 entries) in the base frame; parameters : every symbol the chain's
    quantities use, in the order of a numeric parameter set (their names match its fields).
    """

    name: str
    joints: tuple[SymJoint, ...]
    links: tuple[SymLink, ...]
    rotors: tuple[SymRotor, ...]
    gravity: tuple[sp.Expr, sp.Expr, sp.Expr]
    parameters: tuple[sp.Symbol, ...]

    @property
    def n(self) -> int:
        return len(self.joints)

    @cached_property
    def variables(self) -> JointVariables:
        """q, q̇, q̈ and the c_i, s_i of the revolute joints (see :mod:`.trig`)."""
        return JointVariables.for_joints(tuple(j.kind == "revolute" for j in self.joints))

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        """Joint variables q1 … qn [rad or m]."""
        return self.variables.q

    @property
    def dq(self) -> tuple[sp.Symbol, ...]:
        return self.variables.dq

    @property
    def ddq(self) -> tuple[sp.Symbol, ...]:
        return self.variables.ddq

    def reduce(self, M: sp.Matrix) -> sp.ImmutableMatrix:
        """Every entry in the canonical form of :meth:`JointVariables.reduce`."""
        return sp.ImmutableMatrix(M.applyfunc(self.variables.reduce))

    @cached_property
    def frames(self) -> tuple[tuple[sp.ImmutableMatrix, sp.ImmutableMatrix], ...]:
        """(R_i, p_i) for frames 0 … n: R_i (3, 3), p_i (3, 1), polynomials in c_i, s_i."""
        v = self.variables
        R, p = sp.eye(3), sp.zeros(3, 1)
        out = [(sp.ImmutableMatrix(R), sp.ImmutableMatrix(p))]
        for i, joint in enumerate(self.joints):
            if joint.kind == "revolute":  # cos(q + ϑ) = c cos ϑ − s sin ϑ, and so on
                c, s = v.cos[i], v.sin[i]
                ct = c * sp.cos(joint.theta) - s * sp.sin(joint.theta)
                st = s * sp.cos(joint.theta) + c * sp.sin(joint.theta)
                d = joint.d
            else:
                ct, st, d = sp.cos(joint.theta), sp.sin(joint.theta), joint.d + v.q[i]
            ca, sa = sp.cos(joint.alpha), sp.sin(joint.alpha)
            R_local = sp.Matrix([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
            p = self.reduce(p + R * sp.Matrix([joint.a * ct, joint.a * st, d]))
            R = self.reduce(R * R_local)
            out.append((R, p))
        return tuple(out)

    def axis(self, k: int) -> sp.ImmutableMatrix:
        """z_k (3, 1), the axis of joint k + 1 (0-based k)."""
        return self.frames[k][0][:, 2]

    def jacobian(self, frame: int, point: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix]:
        """(J_P, J_O) : (3, n) each, of ``point`` fixed to ``frame`` (eq. 2.22–2.23)."""
        JP, JO = sp.zeros(3, self.n), sp.zeros(3, self.n)
        for k in range(min(frame, self.n)):
            z, o = self.axis(k), self.frames[k][1]
            if self.joints[k].kind == "revolute":
                JP[:, k] = z.cross(point - o)
                JO[:, k] = z
            else:
                JP[:, k] = z
        return JP, JO
