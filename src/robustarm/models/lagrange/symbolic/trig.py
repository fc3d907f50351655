"""Trigonometric polynomials in the joint angles, kept in a canonical form.

Every kinematic and dynamic quantity of a serial chain is a polynomial in c_i = cos q_i and
s_i = sin q_i (revolute joints), the prismatic q_i, the parameters and the joint rates. Reduced
modulo c_i² + s_i² − 1 (s_i appears at most to the first power), the form is unique, so
"simplifies to zero" is an exact test — and reducing is fast, where sympy's trigsimp on whole
entries of B takes seconds. Only what is shown to a person is folded back into cos(q1 + q2).
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import sympy as sp  # type: ignore[import-untyped]


@dataclass(frozen=True)
class JointVariables:
    """q1 … qn, their rates and accelerations, and c_i, s_i for the revolute ones."""

    q: tuple[sp.Symbol, ...]
    dq: tuple[sp.Symbol, ...]
    ddq: tuple[sp.Symbol, ...]
    cos: dict[int, sp.Symbol]
    sin: dict[int, sp.Symbol]

    @classmethod
    def for_joints(cls, revolute: tuple[bool, ...]) -> JointVariables:
        n = len(revolute)

        def names(prefix: str) -> tuple[sp.Symbol, ...]:
            return tuple(sp.Symbol(f"{prefix}{i + 1}", real=True) for i in range(n))

        rev = [i for i in range(n) if revolute[i]]
        cos = {i: sp.Symbol(f"c{i + 1}", real=True) for i in rev}
        sin = {i: sp.Symbol(f"s{i + 1}", real=True) for i in rev}
        return cls(names("q"), names("dq"), names("ddq"), cos, sin)

    def reduce(self, expr: sp.Expr) -> sp.Expr:
        """The canonical form: expanded, every s_i² replaced by 1 − c_i²."""
        expr = sp.expand(expr)
        for i, s in self.sin.items():
            if not expr.has(s):
                continue
            c = self.cos[i]
            poly = sp.Poly(expr, s)
            expr = sp.expand(
                sum(coeff * s ** (k % 2) * (1 - c**2) ** (k // 2) for (k,), coeff in poly.terms())
            )
        return expr

    def diff(self, expr: sp.Expr, k: int) -> sp.Expr:
        """∂/∂q_k (0-based k), through c_k and s_k for a revolute joint."""
        if k in self.cos:
            c, s = self.cos[k], self.sin[k]
            return self.reduce(-s * sp.diff(expr, c) + c * sp.diff(expr, s))
        return sp.diff(expr, self.q[k])

    def to_functions(self, expr: sp.Expr) -> sp.Expr:
        """c_i → cos(q_i), s_i → sin(q_i)."""
        subs = {c: sp.cos(self.q[i]) for i, c in self.cos.items()}
        subs.update({s: sp.sin(self.q[i]) for i, s in self.sin.items()})
        return expr.subs(subs)

    def fold(self, expr: sp.Expr) -> sp.Expr:
        """In cos/sin of the joint angles, with products folded into angle sums
        (c1 c2 − s1 s2 → cos(q1 + q2)); for display."""
        groups: dict[sp.Expr, list[sp.Expr]] = defaultdict(list)
        for term in sp.Add.make_args(self.to_functions(self.reduce(expr))):
            trig: list[sp.Expr] = []
            rest: list[sp.Expr] = []
            for factor in sp.Mul.make_args(term):
                (trig if factor.is_number or factor.has(sp.sin, sp.cos) else rest).append(factor)
            groups[sp.Mul(*rest)].append(sp.Mul(*trig))
        # Terms that can combine share their non-trigonometric factor: simplify group by group.
        return sp.Add(*(rest * sp.trigsimp(sp.Add(*trig)) for rest, trig in groups.items()))
