"""PID with gravity compensation (control/pid.py): its arithmetic, the integral that removes the
offset a wrong ĝ leaves under PD, its gains' checks and its [controller] table."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.control.pd_gravity import PDGravity
from robustarm.control.pid import PIDGravity
from robustarm.experiments import bundled_experiments
from robustarm.models import TwoLinkArm
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.trajectories import Hold, seed_reference

WRONG = TwoLinkArm().replace(a1=0.5, a2=0.7)  # ĝ too small: â1 < a1 (§3.2.2)
KP, KI, KD = np.array([2000.0, 1000.0]), np.array([4000.0, 2000.0]), np.array([500.0, 200.0])


def test_torque_is_kp_e_plus_ki_integral_plus_kd_de_plus_g_hat() -> None:
    pid = PIDGravity(WRONG, KP, KI, KD)
    ref_fn = seed_reference()
    q, dq = np.array([0.1, 0.2]), np.array([0.3, -0.1])
    state = pid.init(q, dq, ref_fn(0.0))
    tau, state = pid(0.0, q, dq, ref_fn(0.0), state)
    # No time has passed at the first sample: the PD-gravity torque.
    pd = PDGravity(WRONG, KP, KD)
    np.testing.assert_array_equal(tau, pd(0.0, q, dq, ref_fn(0.0), pd.init(q, dq, ref_fn(0.0)))[0])
    expected_integral = np.zeros(2)
    for t in (0.002, 0.005):  # uneven sample times: each step adds (t_k − t_{k−1}) q̃_k
        ref = ref_fn(t)
        tau, new = pid(t, q, dq, ref, state)
        expected_integral = expected_integral + (t - state.t) * (ref.q - q)
        np.testing.assert_allclose(new.integral, expected_integral, rtol=1e-15)
        np.testing.assert_allclose(
            tau,
            KP * (ref.q - q) + KI * expected_integral + KD * (ref.dq - dq) + WRONG.gravity(q),
            rtol=1e-13,
        )
        state = new


def test_the_integral_removes_the_offset_of_a_wrong_gravity_model() -> None:
    """Held at rest on the set point, only ĝ's error moves the arm: PD settles where
    K_P q̃ = g − ĝ; the PID's integral takes the difference over, K_I ∫q̃ → g(q_d) − ĝ(q_d)."""
    plant, hold = Plant(TwoLinkArm()), Hold([np.pi / 4, np.pi / 2])
    run = {
        "t_final": 6.0,
        "dt_control": 0.005,
        "q0": np.array(hold.position),
        "engine": "reference",
    }
    pd = simulate(plant, PDGravity(WRONG, KP, KD), hold, **run)
    pid = simulate(plant, PIDGravity(WRONG, KP, KI, KD), hold, **run)
    offset_pd = np.abs(pd.q[-1] - hold.position).max()
    offset_pid = np.abs(pid.q[-1] - hold.position).max()
    assert offset_pd > 0.05
    assert offset_pid < 0.02 * offset_pd
    missing = plant.model.gravity(hold.position) - WRONG.gravity(hold.position)  # (173.4, 0) N·m
    np.testing.assert_allclose(
        KI * pid.signals["integral"][-1], missing, atol=0.01 * np.abs(missing).max()
    )


@pytest.mark.parametrize(
    ("Ki", "words"),
    [
        ([-1.0, 1.0], "positive semidefinite"),
        ([1.0, 2.0, 3.0], "2 values"),
        ([np.nan, 0], "finite"),
    ],
)
def test_bad_integral_gains_are_rejected(Ki, words: str) -> None:
    with pytest.raises(ValueError, match=f"Ki = .*{words}"):
        PIDGravity(WRONG, KP, Ki, KD)


def test_zero_ki_is_pd_gravity() -> None:
    ref_fn, q, dq = seed_reference(), np.array([0.1, 0.2]), np.array([0.3, -0.1])
    pid, pd = PIDGravity(WRONG, KP, [0.0, 0.0], KD), PDGravity(WRONG, KP, KD)
    s_pid, s_pd = pid.init(q, dq, ref_fn(0.0)), pd.init(q, dq, ref_fn(0.0))
    for t in (0.0, 0.001, 0.002):
        tau_pid, s_pid = pid(t, q, dq, ref_fn(t), s_pid)
        tau_pd, s_pd = pd(t, q, dq, ref_fn(t), s_pd)
        np.testing.assert_allclose(tau_pid, tau_pd, rtol=1e-15)


def test_an_experiment_file_names_it() -> None:
    config = load_experiment(
        bundled_experiments()["seed_pd_gravity"],
        ("controller.type=pid_gravity", "controller.Ki=[4000, 2000]"),
    )
    controller = build(config).controller
    assert isinstance(controller, PIDGravity)
    np.testing.assert_array_equal(controller.Ki, np.diag([4000.0, 2000.0]))
