"""Shared simulated arms for the identification tests (imported by name: pytest puts this
folder on sys.path for its test modules)."""

from __future__ import annotations

import dataclasses

import numpy as np

from robustarm.models.closed_form.scara import ScaraArm
from robustarm.models.closed_form.two_link import TwoLinkArm, TwoLinkParams
from robustarm.models.friction import Friction
from robustarm.models.robots import load_robot
from robustarm.models.tree.wrong_copy import ParameterChange, wrong_copy
from robustarm.trajectories import Fourier
from robustarm.workflows.identify.excite import Limits, _scaled

GEARS = TwoLinkParams(k_r1=100, k_r2=100)
"""The start model of the two-link with motors: the user knows the gearing, not the masses."""


def two_link_true() -> TwoLinkArm:
    """The two-link with motors of the issue's test, with viscous and Coulomb friction."""
    params = dataclasses.replace(GEARS, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01)
    return TwoLinkArm(params, Friction((30.0, 20.0), (10.0, 5.0)))


def scara_true() -> ScaraArm:
    start = ScaraArm()
    params = dataclasses.replace(start.params, m2=start.params.m2 * 1.3, I3=start.params.I3 * 2)
    return ScaraArm(params, Friction((0.5, 0.4, 2.0, 0.05), (0.3, 0.2, 1.0, 0.02)))


def panda_true() -> object:
    start = load_robot("panda")
    changes = [
        ParameterChange(j, q, "scale", 1.15) for j in start.joint_names for q in ("mass", "inertia")
    ]
    true = wrong_copy(start, changes)
    friction = Friction(tuple(np.linspace(0.5, 1.5, 7)), tuple(np.linspace(0.3, 0.8, 7)))
    return dataclasses.replace(true, joint_friction=friction)


def exciting(model: object, seed: int = 0, harmonics: int = 4) -> Fourier:
    """A random Fourier series scaled to the joints' limits (period 10 s)."""
    limits = Limits.of(model, 1.5, 6.0, 0.7)  # type: ignore[arg-type]
    n = model.n  # type: ignore[attr-defined]
    shape = np.random.default_rng(seed).standard_normal((n, 2 * harmonics))
    return _scaled(shape, 2 * np.pi / 10, limits)
