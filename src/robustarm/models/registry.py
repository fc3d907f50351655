"""The registry of model families: what each is, where it lives, and the examples of what it can
do that the conformance suite checks beside every built-in robot.

``tests/models/test_conformance.py`` runs :func:`robustarm.models.conformance.check_model` on
every case of :func:`conformance_cases`: each family's examples here and each robot of
:mod:`robustarm.models.robots`. Listing costs nothing; a case is built only when it is called
(the tree family imports Pinocchio). Adding a family is one :class:`ModelFamily` here (the
checklist is in :mod:`robustarm.control.base`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from robustarm.models.base import Model
from robustarm.models.closed_form.two_link import TwoLinkArm, TwoLinkParams
from robustarm.models.robots import builtin_robots, load_robot


@dataclass(frozen=True)
class ModelFamily:
    """A family of models: ``package`` holds it; ``examples`` name → a builder of one instance
    that exercises a feature the built-in robots leave out (motors, payloads, odd parameters,
    prismatic joints, a generic chain)."""

    name: str
    package: str
    description: str
    examples: Mapping[str, Callable[[], Model]]


def _motors() -> TwoLinkParams:
    """The two-link arm's motors of the issue's test: k_r = 100, m_m = 5 kg, I_m = 0.01 kg·m²."""
    return TwoLinkParams(k_r1=100, k_r2=100, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01)


def _closed_form_examples() -> dict[str, Callable[[], Model]]:
    odd: dict[str, float] = dict(a1=0.3, a2=0.8, l1=0.1, l2=0.6, m_l1=2, m_l2=7, I_l1=0.1, I_l2=0.3)
    return {
        "two_link_motors": lambda: TwoLinkArm(_motors()),
        "two_link_wrong": lambda: TwoLinkArm().replace(a1=0.5, a2=0.7),  # §3.2.2
        "two_link_odd": lambda: TwoLinkArm(
            TwoLinkParams(**odd, k_r1=5, k_r2=20, m_m1=1, m_m2=2, I_m1=1e-3, I_m2=2e-3)
        ),
        "two_link_payload": lambda: TwoLinkArm().replace(a2=0.9).with_payload(1.5),  # §3.3
    }


def _tree_examples() -> dict[str, Callable[[], Model]]:
    def motors() -> Model:
        from robustarm.models.tree.two_link import two_link_tree

        return two_link_tree(_motors())

    def payload() -> Model:
        from robustarm.models.tree.two_link import two_link_tree

        return two_link_tree(TwoLinkParams(a2=0.8, m_p=7.0))

    return {"two_link_motors": motors, "two_link_payload": payload}


def six_joint_chain(seed: int | np.random.Generator = 6) -> Any:
    """A generic RRPRRR chain (a LagrangianChain): random DH table, centres of mass, inertia
    tensors and motors, drawn from ``seed`` (a Generator is drawn from as it is)."""
    from robustarm.models.lagrange import LagrangianChain
    from robustarm.models.lagrange.dh_chain import DHChain, DHJoint, Link, Rotor

    rng = np.random.default_rng(seed)

    def inertia() -> Any:  # principal moments obeying the triangle inequality, rotated
        a, b = rng.uniform(0.01, 0.2, 2)
        c = rng.uniform(abs(a - b), a + b)
        Q, _ = np.linalg.qr(rng.standard_normal((3, 3)))
        return Q @ np.diag([a, b, c]) @ Q.T

    kinds: tuple[Literal["revolute", "prismatic"], ...] = (
        "revolute",
        "revolute",
        "prismatic",
        "revolute",
        "revolute",
        "revolute",
    )
    joints = tuple(
        DHJoint(
            kind,
            a=rng.uniform(-0.5, 0.5),
            alpha=rng.uniform(-np.pi, np.pi),
            d=rng.uniform(-0.3, 0.3),
            theta=rng.uniform(-np.pi, np.pi),
        )
        for kind in kinds
    )
    links = tuple(
        Link(rng.uniform(0.5, 5.0), tuple(rng.uniform(-0.2, 0.2, 3)), inertia()) for _ in kinds
    )
    rotors = tuple(
        Rotor(rng.uniform(0.1, 1.0), rng.uniform(1e-4, 1e-3), rng.uniform(-80, 80), 2e-4)
        for _ in kinds
    )
    return LagrangianChain(DHChain(joints, links, rotors, gravity_vector=(0.0, 0.0, -9.81)))


def _lagrange_examples() -> dict[str, Callable[[], Model]]:
    def motors() -> Model:
        from robustarm.models.lagrange import LagrangianChain

        return LagrangianChain.two_link(_motors())

    def motor_scara() -> Model:
        from robustarm.models.lagrange import LagrangianChain

        return LagrangianChain.motor_scara()

    return {"two_link_motors": motors, "motor_scara": motor_scara, "six_joint": six_joint_chain}


FAMILIES: dict[str, ModelFamily] = {
    family.name: family
    for family in (
        ModelFamily(
            "closed_form",
            "robustarm.models.closed_form",
            "the seed's two-link (eq. 2.69) and SCARA (§4.1) in closed form, batched",
            _closed_form_examples(),
        ),
        ModelFamily(
            "tree",
            "robustarm.models.tree",
            "rigid-body trees and URDF files through Pinocchio",
            _tree_examples(),
        ),
        ModelFamily(
            "lagrange",
            "robustarm.models.lagrange",
            "any serial chain by the Lagrange formulation of §2.1 (DH tables, motors)",
            _lagrange_examples(),
        ),
    )
}


def conformance_cases() -> dict[str, Callable[[], Model]]:
    """Every model the conformance suite checks: ``robot/<name>`` for each built-in robot and
    ``<family>/<example>`` for each family's examples (builders; nothing is loaded here)."""
    cases: dict[str, Callable[[], Model]] = {
        f"robot/{name}": (lambda name=name: load_robot(name))  # type: ignore[misc]
        for name in builtin_robots()
    }
    for family in FAMILIES.values():
        cases |= {f"{family.name}/{key}": build for key, build in family.examples.items()}
    return cases


__all__ = ["FAMILIES", "ModelFamily", "conformance_cases", "six_joint_chain"]
