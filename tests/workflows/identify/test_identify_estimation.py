"""Identification on simulated data: the Done-when figures of issue 14 as tests."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.control import ComputedTorque
from robustarm.models.closed_form.scara import ScaraArm
from robustarm.models.closed_form.two_link import TwoLinkArm
from robustarm.models.regressors import FrictionTerms, friction_values, model_regressor
from robustarm.models.robots import load_robot
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.workflows.identify import Cleaning, IdentifyOptions, identify
from robustarm.workflows.identify.physical import pseudo_inertia
from robustarm.workflows.identify.synthetic import Faults, realistic, sampled_log, tracking_log
from tests.workflows.identify.identify_arms import (
    GEARS,
    exciting,
    panda_true,
    scara_true,
    two_link_true,
)

EXACT = IdentifyOptions(cleaning=Cleaning(cutoff=0.0))
LS_ONLY = IdentifyOptions(cleaning=Cleaning(cutoff=0.0), physical=False)


def _relative_error(estimate: np.ndarray, truth: np.ndarray) -> float:
    """max |π̂_b − π_b| / |π_b|; a base parameter whose true value is zero (a first moment on
    an axis) counts against the largest one's scale instead."""
    scale = np.maximum(np.abs(truth), 1e-6 * np.abs(truth).max())
    return float(np.max(np.abs(estimate - truth) / scale))


def _true_base(ident, true) -> np.ndarray:  # type: ignore[no-untyped-def]
    pi = np.concatenate([model_regressor(true).pi, friction_values(true, ident.terms)])
    return ident.base.base_vector(pi)


@pytest.mark.parametrize(
    "true, start",
    [
        (two_link_true(), TwoLinkArm(GEARS)),
        (scara_true(), ScaraArm()),
    ],
    ids=["two_link_motors", "scara"],
)
def test_noise_free_base_parameters_to_1e6(true, start) -> None:  # type: ignore[no-untyped-def]
    log = sampled_log(true, exciting(start), 20.0)
    ident = identify([log], start, EXACT)
    truth = _true_base(ident, true)
    assert _relative_error(ident.fit.value, truth) < 1e-6
    assert ident.validation["identified"].rms_residual_all < 1e-6


def test_noise_free_panda_base_parameters_to_1e6(panda_start) -> None:  # type: ignore[no-untyped-def]
    true = panda_true()
    ident = identify([sampled_log(true, exciting(panda_start), 20.0)], panda_start, LS_ONLY)  # type: ignore[arg-type]
    truth = _true_base(ident, true)
    assert ident.base.rank > 40  # the tree's base set, not a few lumped combinations
    assert _relative_error(ident.fit.value, truth) < 1e-6


def test_noise_free_closed_loop_two_link_to_1e6() -> None:
    """The exciting trajectory tracked in closed loop (torque held over each 1 ms period, as
    the simulator applies it), viscous friction: the half-period torque shift makes the held
    staircase the smooth torque, and the base parameters come back to 1e-6."""
    true = TwoLinkArm(
        two_link_true().params, two_link_true().joint_friction.__class__((30.0, 20.0))
    )
    start = TwoLinkArm(GEARS)
    log = tracking_log(true, exciting(start), 10.0)
    options = IdentifyOptions(FrictionTerms(coulomb=False), Cleaning(cutoff=0.0, torque_shift=5e-4))
    ident = identify([log], start, options)
    truth = _true_base(ident, true)
    assert _relative_error(ident.fit.value, truth) < 1e-6


@pytest.mark.parametrize(
    "true, start, noise",
    [(two_link_true(), TwoLinkArm(GEARS), 1.0), (scara_true(), ScaraArm(), 0.1)],
    ids=["two_link_motors", "scara"],
)
def test_noisy_real_looking_log_predicts_to_the_noise(true, start, noise) -> None:  # type: ignore[no-untyped-def]
    faults = Faults(noise_tau=noise, noise_q=1e-5, noise_dq=1e-3)
    log = realistic(sampled_log(true, exciting(start), 30.0), faults, np.random.default_rng(1))
    ident = identify([log], start, IdentifyOptions(cleaning=Cleaning(cutoff=2.0)))
    assert ident.train.dropped_repeats > 0.04 * log.t.size  # the 6 % repeats were found
    for label in ("identified", "physical"):
        assert ident.validation[label].rms_residual_all < 1.2 * noise, label
    assert ident.validation["start"].rms_residual_all > 5 * noise


@pytest.mark.slow  # 7 s alone; minutes where other jobs crowd the BLAS threads
def test_noisy_panda_consistent_estimate_is_physical_and_simulates(panda_start) -> None:  # type: ignore[no-untyped-def]
    faults = Faults(noise_tau=0.3, noise_q=1e-5, noise_dq=1e-3)
    log = realistic(
        sampled_log(panda_true(), exciting(panda_start), 20.0), faults, np.random.default_rng(2)
    )  # type: ignore[arg-type]
    ident = identify([log], panda_start, IdentifyOptions(cleaning=Cleaning(cutoff=2.0)))  # type: ignore[arg-type]
    for label in ("identified", "physical"):
        assert ident.validation[label].rms_residual_all < 1.2 * 0.3, label
    assert ident.validation["start"].rms_residual_all > 3 * 0.3
    model = ident.physical
    assert model is not None
    bodies = model.parameter_vector()[:70].reshape(7, 10)  # type: ignore[attr-defined]
    for body in bodies:
        assert body[0] > 0
        assert np.linalg.eigvalsh(pseudo_inertia(body)).min() > 0
    # It simulates: computed torque (which leaves the friction uncompensated) on the identified
    # tree follows the exciting trajectory for half a second.
    traj = exciting(panda_start)
    start = traj(0.0)
    result = simulate(
        Plant(model), ComputedTorque(model, np.full(7, 100.0), np.full(7, 20.0)), traj,
        t_final=0.5, q0=start.q, dq0=start.dq, engine="reference",
    )  # fmt: skip
    assert not result.diverged
    assert np.all(np.isfinite(result.q)) and np.abs(result.e).max() < 0.2


def test_small_tree_consistent_estimate_has_positive_definite_pseudo_inertias() -> None:
    """The SCARA as a Pinocchio tree (4 bodies), the plant its 'wrong' tree: the log-Cholesky fit
    keeps every body physical while it predicts as well as least squares."""
    start = load_robot("scara_pinocchio")
    true = load_robot("scara_pinocchio_wrong")
    faults = Faults(noise_tau=0.05, noise_q=1e-5, noise_dq=1e-3)
    log = realistic(sampled_log(true, exciting(start), 20.0), faults, np.random.default_rng(3))
    ident = identify([log], start, IdentifyOptions(cleaning=Cleaning(cutoff=2.0)))
    assert ident.validation["physical"].rms_residual_all < 1.2 * 0.05
    assert ident.validation["start"].rms_residual_all > 2 * 0.05
    bodies = ident.physical.parameter_vector()[:40].reshape(4, 10)  # type: ignore[union-attr]
    assert all(np.linalg.eigvalsh(pseudo_inertia(b)).min() > 0 for b in bodies)
