"""Chapter 2 in code: a robot's dynamic model derived symbolically by the Lagrange formulation.

``derive(robot)`` builds the symbolic chain and derives, in sympy,

* B(q) from the links' and rotors' Jacobians (eq. 2.34), U(q) (eq. 2.38), g(q) (eq. 2.45) and
  the Christoffel symbols and C(q, q̇) (eq. 2.50–2.51), hence τ (eq. 2.48; eq. 2.69 for the
  two-link);
* the regressor Y and parameter vector π (eq. 2.64–2.71) by a second, independent route: the
  Lagrangian written linear in the dynamic parameters, the Lagrange equations, Y = ∂τ/∂π.

:func:`derive_text` prints it (what ``robustarm derive ROBOT [--latex]`` shows);
:func:`compiled_model` turns it into a numeric :class:`~robustarm.models.base.Model`.
Derivations are cached: the first call for a robot takes about 0.5 s (two-link) to 2 s (SCARA).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.models.base_parameters import BaseParameters, base_parameters
from robustarm.models.friction import Friction
from robustarm.models.lagrange.regressor import inertia_first_order
from robustarm.models.lagrange.symbolic import robots
from robustarm.models.lagrange.symbolic.chain import SymbolicChain
from robustarm.models.lagrange.symbolic.compile import CompiledChain, compile_matrix
from robustarm.models.lagrange.symbolic.lagrange import (
    Dynamics,
    SymbolicRegressor,
    derive_dynamics,
    derive_regressor,
)
from robustarm.models.lagrange.symbolic.report import render

ROBOTS: dict[str, tuple[Callable[[], SymbolicChain], str]] = {
    "two_link": (robots.two_link, "Two-link planar arm with motors (seed §2.2, eq. 2.69–2.71)"),
    "scara": (robots.scara, "SCARA (RRPR) with motors (robustarm.models.lagrange.motor_scara)"),
}
"""The robots :func:`derive` knows: name → (symbolic chain builder, title)."""


@dataclass(frozen=True)
class Derivation:
    """A robot's symbolic chain, its dynamics (eq. 2.34–2.51) and regressor (eq. 2.64–2.71)."""

    title: str
    chain: SymbolicChain
    dynamics: Dynamics
    regressor: SymbolicRegressor


@functools.cache
def derive(robot: str) -> Derivation:
    """The derivation for ``robot``, one of :data:`ROBOTS` (cached)."""
    if robot not in ROBOTS:
        raise ValueError(f"robot = {robot!r}: expected one of {sorted(ROBOTS)}")
    build, title = ROBOTS[robot]
    chain = build()
    return Derivation(title, chain, derive_dynamics(chain), derive_regressor(chain))


def compiled_model(
    robot: str, params: Any, *, joint_friction: Friction | None = None
) -> CompiledChain:
    """The derived model of ``robot`` with numbers: ``params`` is the parameter dataclass
    whose fields name the chain's symbols (TwoLinkParams for "two_link", MotorScaraParams
    for "scara")."""
    d = derive(robot)
    theta = robots.parameter_values(d.chain, params)
    return CompiledChain(d.chain, d.dynamics, d.regressor, theta, joint_friction or Friction())


def generic_base_parameters(robot: str, *, rng: np.random.Generator) -> BaseParameters:
    """Base parameters of the derived Y with the geometry, gear ratios and g drawn at random
    in [0.5, 2]: the count that holds for almost every robot of this structure (special
    values, e.g. k_r2 = 1 or g = 0, lose more). Inertias represent their groups."""
    d = derive(robot)
    Y = compile_matrix(d.chain, d.regressor.Y, ("q", "dq", "ddq"))
    theta = rng.uniform(0.5, 2.0, len(d.chain.parameters))
    return base_parameters(
        lambda q, dq, ddq: Y(q, dq, ddq, theta),
        d.chain.n,
        rng=rng,
        order=inertia_first_order(d.regressor.names),
    )


def derive_text(robot: str, *, latex: bool) -> str:
    """What ``robustarm derive ROBOT [--latex]`` prints: the derivation of ``robot`` ("two_link"
    or "scara") as plain text or LaTeX."""
    d = derive(robot)
    base = generic_base_parameters(robot, rng=np.random.default_rng(0))
    kept = ", ".join(f"pi{j + 1}" for j in base.independent)
    note = (
        f"Base parameters: {base.rank} of {len(d.regressor.names)} ({kept} represent their "
        "groups), by the numerical rank of Y stacked over 64 random states, at random values "
        "of the geometry, gear ratios and g."
    )
    return render(d.title, d.chain, d.dynamics, d.regressor, base_note=note, latex=latex)
