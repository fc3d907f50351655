"""A Lagrangian chain's B, C, g as C: the Lagrange formulation of §2.1 derived in sympy.

The numeric chain (DH rows, links, rotors, payload lumped into the last link) becomes a
:class:`~robustarm.models.lagrange.symbolic.chain.SymbolicChain` whose entries are the same
numbers, :func:`~robustarm.models.lagrange.symbolic.lagrange.derive_dynamics` derives B
(eq. 2.34), the Christoffel C (eq. 2.50–2.51) and g (eq. 2.45), and the straight-line C is
printed with common subexpressions shared. A DH angle within 1e-12 rad of a multiple of π/2 is
taken as exact, so the zeros it makes vanish from the code.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import sympy as sp  # type: ignore[import-untyped]

from robustarm.codegen.model_c import ModelCode, expression_functions, friction_parameters
from robustarm.codegen.symbolic import symbols
from robustarm.models.lagrange import LagrangianChain
from robustarm.models.lagrange.dh_chain import DHChain
from robustarm.models.lagrange.symbolic.chain import SymbolicChain, SymJoint, SymLink, SymRotor
from robustarm.models.lagrange.symbolic.lagrange import derive_dynamics, full_regressor


def _number(x: float) -> Any:
    return sp.Integer(0) if x == 0 else sp.Float(float(x))


def _angle(x: float) -> Any:
    quarter = round(x / (math.pi / 2))
    return quarter * sp.pi / 2 if abs(x - quarter * math.pi / 2) < 1e-12 else sp.Float(x)


def symbolic_chain(chain: DHChain) -> SymbolicChain:
    """``chain`` with every number a sympy number (and no free parameters)."""
    joints = tuple(
        SymJoint(j.kind, _number(j.a), _angle(j.alpha), _number(j.d), _angle(j.theta))
        for j in chain.joints
    )
    links = tuple(
        SymLink(
            _number(link.mass),
            tuple(_number(c) for c in link.com),
            sp.ImmutableMatrix(3, 3, [_number(x) for x in np.ravel(link.inertia)]),
        )
        for link in chain.links
    )
    rotors = tuple(
        SymRotor(_number(r.mass), _number(r.inertia), _number(r.gear_ratio),
                 _number(r.transverse_inertia))
        for r in chain.rotors
    )  # fmt: skip
    gravity = tuple(_number(g) for g in chain.gravity_vector)
    return SymbolicChain("exported", joints, links, rotors, gravity, ())


def _parameters(chain: DHChain) -> tuple[tuple[str, float], ...]:
    out: list[tuple[str, float]] = []
    for i, (joint, link, rotor) in enumerate(
        zip(chain.joints, chain.links, chain.rotors, strict=True)
    ):
        k = i + 1
        out += [(f"joint{k}.{f}", getattr(joint, f)) for f in ("a", "alpha", "d", "theta")]
        out.append((f"link{k}.mass", link.mass))
        out += [(f"link{k}.com[{a}]", c) for a, c in enumerate(link.com)]
        out += [(f"link{k}.inertia[{a}][{b}]", link.inertia[a][b])
                for a in range(3) for b in range(a, 3)]  # fmt: skip
        out += [(f"rotor{k}.{f}", getattr(rotor, f))
                for f in ("mass", "inertia", "gear_ratio", "transverse_inertia")]  # fmt: skip
    out += [(f"gravity[{a}]", g) for a, g in enumerate(chain.gravity_vector)]
    return tuple((name, float(v)) for name, v in out)


def lagrange_code(model: LagrangianChain, *, regressor: bool) -> ModelCode:
    """B̂, Ĉ, ĝ of a Lagrangian chain (payload included) as straight-line C."""
    chain = symbolic_chain(model.loaded_chain)
    dynamics = derive_dynamics(chain)
    n = chain.n
    q, dq, ddq = symbols("q", n), symbols("dq", n), symbols("ddq", n)
    v = chain.variables
    subs: dict[Any, Any] = {v.q[i]: q[i] for i in range(n)}
    subs |= {v.dq[i]: dq[i] for i in range(n)}
    subs |= {v.ddq[i]: ddq[i] for i in range(n)}
    subs |= {c: sp.cos(q[i]) for i, c in v.cos.items()}
    subs |= {s: sp.sin(q[i]) for i, s in v.sin.items()}

    def numeric(M: Any) -> Any:
        return np.array(sp.Matrix(M).xreplace(subs).tolist(), dtype=object)

    B, C, g = numeric(dynamics.B), numeric(dynamics.C), numeric(dynamics.g).ravel()
    # Y of eq. 2.64–2.68 (11 columns a joint, none dropped: Slotine–Li adapts every entry)
    Y = numeric(full_regressor(chain)) if regressor else None
    return ModelCode(
        "Lagrangian chain (LagrangianChain, eq. 2.34, 2.45, 2.50–2.51, 2.64–2.68)",
        n,
        _parameters(model.loaded_chain) + friction_parameters(model),
        expression_functions(model, B, C, g, Y),
        0 if Y is None else int(Y.shape[1]),
    )
