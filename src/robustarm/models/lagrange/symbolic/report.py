"""A derivation laid out for a person: B, Christoffel symbols, g, τ, π and Y (eq. 2.34–2.71),
as plain text or LaTeX (see :class:`~robustarm.models.lagrange.symbolic.printing.Printer`)."""

from __future__ import annotations

import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.lagrange.symbolic.chain import SymbolicChain
from robustarm.models.lagrange.symbolic.lagrange import Dynamics, SymbolicRegressor
from robustarm.models.lagrange.symbolic.printing import Printer

Lines = list[tuple[str, str]]


def _inertia(p: Printer, dyn: Dynamics, n: int) -> Lines:
    lines = []
    for i in range(n):
        for j in range(i, n):
            names = [p.symbol("b", f"{i + 1}{j + 1}")]
            if j != i:
                names.append(p.symbol("b", f"{j + 1}{i + 1}"))
            lines.append((" = ".join(names), p(p.inertia_form(dyn.B[i, j]))))
    return lines


def _christoffel(p: Printer, dyn: Dynamics, n: int) -> Lines:
    # In text "c_112" keeps the Christoffel symbol apart from the cosine shorthand c12.
    name = "c" if p.latex else "c_"
    lines = []
    for i in range(n):
        for j in range(n):
            for k in range(j, n):  # c_ijk = c_ikj (eq. 2.52)
                value = dyn.christoffel[i][j][k]
                if value != 0:
                    names = [p.symbol(name, f"{i + 1}{j + 1}{k + 1}")]
                    if k != j:
                        names.append(p.symbol(name, f"{i + 1}{k + 1}{j + 1}"))
                    lines.append((" = ".join(names), p(p.factored(value))))
    return lines or [(p.symbol(name, "ijk"), "0")]


def _torques(p: Printer, chain: SymbolicChain, dyn: Dynamics) -> Lines:
    """τ_i = Σ_j b_ij q̈_j + Σ_jk (…) q̇_j q̇_k + g_i, in that order (eq. 2.46, 2.69)."""
    lines = []
    for i in range(chain.n):
        terms = [
            p.term(p.inertia_form(dyn.B[i, j]), chain.ddq[j])
            for j in range(chain.n)
            if dyn.B[i, j] != 0
        ]
        velocity = chain.variables.reduce((dyn.C * sp.Matrix(chain.dq))[i])
        if velocity != 0:
            for monomial, coefficient in sp.Poly(velocity, *chain.dq).terms():
                factor = sp.Mul(*(x**e for x, e in zip(chain.dq, monomial, strict=True)))
                terms.append(p.term(p.factored(coefficient), factor))
        gravity = p.gravity_form(dyn.g[i])
        if gravity != 0:
            terms += [p.term(t, None) for t in sp.Add.make_args(gravity)]
        lines.append((p.symbol(r"\tau" if p.latex else "tau", str(i + 1)), p.join(terms)))
    return lines


def _parameters(p: Printer, reg: SymbolicRegressor) -> Lines:
    lines = []
    for j, name in enumerate(reg.names):
        value = p(reg.pi[j])
        lines.append((p.symbol(r"\pi" if p.latex else "pi", str(j + 1)), value))
        if not p.latex:
            lines[-1] = (lines[-1][0], f"{value}    ({name} of eq. 2.64)")
    return lines


def _regressor(p: Printer, reg: SymbolicRegressor) -> Lines:
    rows, cols = reg.Y.shape
    sep = "" if cols < 10 else ","  # y_{1,12} rather than the ambiguous y112
    return [
        (p.symbol("y", f"{i + 1}{sep}{j + 1}"), p(p.shorthand(reg.Y[i, j])))
        for i in range(rows)
        for j in range(cols)
    ]


def render(
    title: str,
    chain: SymbolicChain,
    dyn: Dynamics,
    reg: SymbolicRegressor,
    *,
    base_note: str,
    latex: bool,
) -> str:
    """The whole derivation as one string; ``base_note`` reports the base-parameter count."""
    p = Printer(chain, latex=latex)
    units = ", ".join(
        f"q{i + 1} [{'rad' if i in chain.variables.cos else 'm'}]" for i in range(chain.n)
    )
    legend = (
        f"{title}\nJoint variables {units}; dq, ddq their rates. c1 = cos(q1), s2 = sin(q2), "
        "c12 = cos(q1 + q2).\nDerived by the Lagrange formulation: kinetic energy from the "
        "link and rotor Jacobians, potential energy, Christoffel symbols."
    )
    if latex:
        legend = "\n".join("% " + line for line in legend.splitlines())
    sections = [
        legend,
        p.block("Inertia matrix B(q) (eq. 2.34)", _inertia(p, dyn, chain.n)),
        p.block("Christoffel symbols, non-zero (eq. 2.51)", _christoffel(p, dyn, chain.n)),
        p.block(
            "Gravity terms g(q) (eq. 2.45)",
            [(p.symbol("g", str(i + 1)), p(p.gravity_form(dyn.g[i]))) for i in range(chain.n)],
        ),
        p.block("Equations of motion, no friction (eq. 2.46, 2.69)", _torques(p, chain, dyn)),
        p.block(
            f"Parameter vector pi: {len(reg.names)} non-null of {reg.full_size} (eq. 2.64, 2.70)",
            _parameters(p, reg),
        ),
        p.block("Regressor Y, tau = Y pi (eq. 2.68, 2.71)", _regressor(p, reg)),
        ("% " if latex else "") + base_note,
    ]
    return "\n\n".join(sections) + "\n"
