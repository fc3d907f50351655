"""Two robots with motors, with symbolic parameters: the seed's two-link arm
(:func:`robustarm.models.lagrange.robots.two_link_dh_chain`) and the SCARA with motors
(:mod:`robustarm.models.lagrange.motor_scara`).

Each symbol is named after the field of the numeric parameter set it stands for
(:class:`~robustarm.models.closed_form.two_link.TwoLinkParams`,
:class:`~robustarm.models.lagrange.motor_scara.MotorScaraParams`), so :func:`parameter_values`
maps one onto the other, and the geometry (frames at the link tips, the inertia shapes) is the
same as the numeric builders'.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import sympy as sp  # type: ignore[import-untyped]

from robustarm.models.lagrange.symbolic.chain import SymbolicChain, SymJoint, SymLink, SymRotor

SCARA_PARAMETERS = (
    "a1", "a2", "d1", "d4", "l1", "l2", "l3", "l4", "m_l1", "m_l2", "m_l3", "m_l4",
    "I_l1", "I_l2", "I_l3", "I_l4", "k_r1", "k_r2", "k_r3", "k_r4",
    "m_m1", "m_m2", "m_m3", "m_m4", "I_m1", "I_m2", "I_m3", "I_m4", "g",
)  # fmt: skip
"""The symbols of :func:`scara`, named after the fields of MotorScaraParams."""


def _diag(a: sp.Expr, b: sp.Expr, c: sp.Expr) -> sp.ImmutableMatrix:
    return sp.ImmutableMatrix(sp.diag(a, b, c))


def two_link() -> SymbolicChain:
    """The seed's two-link planar arm (§2.2, eq. 2.69), without payload: links as rods along
    x (diag(0, I_l, I_l)), centres of mass at l_i − a_i in the tip frames, g_0 = (0, −g, 0)."""
    names = "a1 a2 l1 l2 m_l1 m_l2 I_l1 I_l2 k_r1 k_r2 m_m1 m_m2 I_m1 I_m2 g"
    a1, a2, l1, l2, m1, m2, I1, I2, kr1, kr2, mm1, mm2, Im1, Im2, g = syms = sp.symbols(
        names, real=True
    )
    zero = sp.Integer(0)
    return SymbolicChain(
        name="two_link",
        joints=(SymJoint("revolute", a=a1), SymJoint("revolute", a=a2)),
        links=(
            SymLink(m1, (l1 - a1, zero, zero), _diag(zero, I1, I1)),
            SymLink(m2, (l2 - a2, zero, zero), _diag(zero, I2, I2)),
        ),
        rotors=(SymRotor(mm1, Im1, kr1), SymRotor(mm2, Im2, kr2)),
        gravity=(zero, -g, zero),
        parameters=tuple(syms),
    )


def scara() -> SymbolicChain:
    """The SCARA (RRPR) with motors of
    :class:`~robustarm.models.lagrange.motor_scara.MotorScaraParams`."""
    p = {name: sp.Symbol(name, real=True) for name in SCARA_PARAMETERS}
    zero = sp.Integer(0)
    quill_t = p["I_l3"] / 2 + p["m_l3"] * p["d4"] ** 2 / 12  # as in motor_scara_inertias
    return SymbolicChain(
        name="scara",
        joints=(
            SymJoint("revolute", a=p["a1"], d=p["d1"]),
            SymJoint("revolute", a=p["a2"]),
            SymJoint("prismatic"),
            SymJoint("revolute", d=-p["d4"]),
        ),
        links=(
            SymLink(p["m_l1"], (p["l1"] - p["a1"], zero, zero), _diag(zero, p["I_l1"], p["I_l1"])),
            SymLink(p["m_l2"], (p["l2"] - p["a2"], zero, zero), _diag(zero, p["I_l2"], p["I_l2"])),
            SymLink(p["m_l3"], (zero, zero, -p["l3"]), _diag(quill_t, quill_t, p["I_l3"])),
            SymLink(
                p["m_l4"], (zero, zero, -p["l4"]), _diag(p["I_l4"] / 2, p["I_l4"] / 2, p["I_l4"])
            ),
        ),
        rotors=tuple(SymRotor(p[f"m_m{i}"], p[f"I_m{i}"], p[f"k_r{i}"]) for i in (1, 2, 3, 4)),
        gravity=(zero, zero, -p["g"]),
        parameters=tuple(p.values()),
    )


def parameter_values(chain: SymbolicChain, params: Any) -> np.ndarray[Any, np.dtype[np.float64]]:
    """The values (len(chain.parameters),) of a numeric parameter dataclass, by field name.

    A field the symbolic chain does not model must be zero (e.g. the two-link's payload m_p):
    dropping a non-zero one would silently give another robot.
    """
    names = {s.name for s in chain.parameters}
    for f in dataclasses.fields(params):
        if f.name not in names and getattr(params, f.name) != 0:
            raise ValueError(f"{type(params).__name__}.{f.name} is not in the {chain.name} model")
    return np.array([float(getattr(params, s.name)) for s in chain.parameters])
