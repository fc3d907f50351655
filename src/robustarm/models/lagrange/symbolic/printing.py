"""Printing a derivation as plain text or LaTeX, in the seed's notation (§2.2).

c_i = cos q_i, s_i = sin q_i and c_ij… = cos(q_i + q_j + …) as in eq. 2.69; inertia entries
collected on the masses (m_l2 (a1² + l2² + 2 a1 l2 c2)), gravity terms on the cosines.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.lagrange.symbolic.chain import SymbolicChain


class Printer:
    """Formats expressions of one chain, in text or LaTeX."""

    def __init__(self, chain: SymbolicChain, *, latex: bool) -> None:
        self.chain = chain
        self.latex = latex
        v = chain.variables
        names: dict[sp.Symbol, str] = {}
        for i, qi in enumerate(v.q):
            base = r"\vartheta" if i in v.cos else "d"
            names[qi] = f"{base}_{{{i + 1}}}"
            names[v.dq[i]] = rf"\dot{{{base}}}_{{{i + 1}}}"
            names[v.ddq[i]] = rf"\ddot{{{base}}}_{{{i + 1}}}"
        for s in chain.parameters:
            if s.name.startswith("l") and s.name[1:].isdigit():  # centre-of-mass distances ℓ_i
                names[s] = rf"\ell_{{{s.name[1:]}}}"
        self._latex_names = names
        self._masses = [
            m
            for m in [link.mass for link in chain.links] + [r.mass for r in chain.rotors]
            if isinstance(m, sp.Symbol)
        ]

    # --- expressions ----------------------------------------------------------------------
    def shorthand(self, expr: sp.Expr) -> sp.Expr:
        """Folded into angle sums, then cos/sin of sums of joint angles renamed c_ij…, s_ij…."""
        v = self.chain.variables
        expr = v.fold(expr)
        index = {qi: i + 1 for i, qi in enumerate(v.q)}
        subs = {}
        for f in expr.atoms(sp.cos, sp.sin):
            terms = sp.Add.make_args(f.args[0])
            if all(t in index for t in terms):
                label = "".join(str(index[t]) for t in sorted(terms, key=index.__getitem__))
                subs[f] = sp.Symbol(("c" if isinstance(f, sp.cos) else "s") + label, real=True)
        return expr.subs(subs)

    def factored(self, expr: sp.Expr) -> sp.Expr:
        """Shorthand with common factors pulled out: −a1 s2 (a2 m_l3 + … + l2 m_l2)."""
        return sp.factor_terms(self.shorthand(expr))

    def inertia_form(self, expr: sp.Expr) -> sp.Expr:
        """An entry of B collected on the masses, as eq. 2.69 writes it."""
        return sp.collect(self.shorthand(expr), self._masses)

    def gravity_form(self, expr: sp.Expr) -> sp.Expr:
        """A gravity term collected on the cosines (… g c1 + … g c12)."""
        expr = self.shorthand(expr)
        trig = sorted(
            (s for s in expr.free_symbols if s.name[0] in "cs" and s.name[1:].isdigit()),
            key=lambda s: s.name,
        )
        # … then g and the masses' common factors out of each coefficient: (m_l1 l1 + …) g c1.
        groups = sp.collect(expr, trig, evaluate=False)
        return sp.Add(*(sp.factor_terms(coefficient) * key for key, coefficient in groups.items()))

    def __call__(self, expr: sp.Expr) -> str:
        if self.latex:
            return str(sp.latex(expr, symbol_names=self._latex_names))
        return str(sp.sstr(expr))

    def symbol(self, text: str, indices: str) -> str:
        """A name with subscript, e.g. ("b", "12") → b12 or b_{12}."""
        return f"{text}_{{{indices}}}" if self.latex else f"{text}{indices}"

    # --- sums of terms, in order ----------------------------------------------------------
    def term(self, coefficient: sp.Expr, factor: sp.Expr | None) -> str:
        if factor is None:
            return self(coefficient)
        f = self(factor)
        if coefficient == 1:
            return f
        if coefficient == -1:
            return "-" + f
        c = self(coefficient)
        if isinstance(coefficient, sp.Add):
            c = rf"\left({c}\right)" if self.latex else f"({c})"
        return f"{c} {f}" if self.latex else f"{c}*{f}"

    @staticmethod
    def join(terms: Iterable[str]) -> str:
        out = ""
        for t in terms:
            if not out:
                out = t
            elif t.startswith("-"):
                out += " - " + t[1:].lstrip()
            else:
                out += " + " + t
        return out or "0"

    # --- layout -----------------------------------------------------------------------------
    def block(self, title: str, lines: Sequence[tuple[str, str]]) -> str:
        """A titled list of ``name = value`` lines."""
        if self.latex:
            body = " \\\\\n".join(f"  {lhs} &= {rhs}" for lhs, rhs in lines)
            return f"% {title}\n\\begin{{align*}}\n{body}\n\\end{{align*}}"
        return "\n".join([title, *(f"  {lhs} = {rhs}" for lhs, rhs in lines)])
