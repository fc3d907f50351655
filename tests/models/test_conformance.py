"""The conformance suite on every registered model: each built-in robot and each model family's
examples (robustarm.models.registry), with the checks of robustarm.models.conformance: B
symmetric positive definite, Ḃ − 2C skew, C = the Christoffel construction from B, energy kept
with τ = 0 and no friction, forward ∘ inverse dynamics = identity."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robustarm.models.conformance import ConformanceReport, check_model
from robustarm.models.registry import FAMILIES, conformance_cases
from robustarm.models.robots import builtin_robots

CASES = conformance_cases()
# The edit loop (-m "not slow") checks one model of each kind that costs about a second; every
# case runs in the full suite (the Lagrangian chains assemble B body by body: seconds each).
FAST = {"robot/two_link", "robot/two_link_pinocchio", "robot/panda"}


def test_every_robot_and_every_family_is_a_case() -> None:
    assert {f"robot/{name}" for name in builtin_robots()} <= set(CASES)
    for family in FAMILIES.values():
        assert family.examples, family.name  # a family without examples would go unchecked
        assert {f"{family.name}/{key}" for key in family.examples} <= set(CASES)


@pytest.mark.parametrize(
    "key", [k if k in FAST else pytest.param(k, marks=pytest.mark.slow) for k in CASES]
)
def test_conformance(key: str, rng: np.random.Generator) -> None:
    """Every check; the energy over 0.5 s of free motion (most of a case's cost: 500 RK4 steps
    of Python calls; a C that is not the Christoffel form drifts ~1e-2 in 0.2 s, below)."""
    model = CASES[key]()
    report = check_model(model, rng=rng, energy_duration=0.5)
    assert report.failures() == [], report


def test_the_checks_catch_a_broken_model(rng: np.random.Generator) -> None:
    """A model whose C is not the Christoffel form (here 1.5 C) fails the skew, Christoffel and
    energy checks: the suite can fail."""
    model = CASES["closed_form/two_link_odd"]()

    @dataclasses.dataclass(frozen=True)
    class WrongCoriolis:
        inner: object

        def __getattr__(self, name: str):
            return getattr(self.inner, name)

        def coriolis(self, q, dq):
            return 1.5 * self.inner.coriolis(q, dq)

    report = check_model(WrongCoriolis(model), rng=rng, energy_duration=0.2)  # type: ignore[arg-type]
    assert {"skew_error", "christoffel_error", "energy_drift"} <= set(report.failures())
    worst = ConformanceReport(0.0, -1.0, 0.0, 0.0, 1.0, 0.0)
    assert set(worst.failures()) == {"min_eigenvalue", "energy_drift"}
