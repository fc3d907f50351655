"""Computed torque with a momentum-based disturbance observer (control/disturbance_observer.py):
its arithmetic against the equations on a hand-made state, and what defines it — with the
controller's model exact, its residual r is a first-order filter of an external torque
(ṙ = K_O (τ_d − r)): a step of τ_d is followed as 1 − e^(−K_O t) and r settles on it — and
what it is for: under the seed's wrong model it removes most of computed torque's error."""

from __future__ import annotations

import numpy as np

from robustarm.control.computed_torque import ComputedTorque
from robustarm.control.disturbance_observer import (
    DisturbanceObserver,
    DisturbanceObserverState,
)
from robustarm.hardware.disturbance import Disturbance
from robustarm.models import TwoLinkArm
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.trajectories import Reference, seed_reference

ARM = TwoLinkArm()
KP, KD = np.array([49.0, 68.0]), np.array([15.0, 28.0])


def test_the_torque_is_the_equations_on_a_hand_made_state() -> None:
    law = DisturbanceObserver(ARM, KP, KD, np.array([50.0, 20.0]))
    q, dq = np.array([0.3, -0.4]), np.array([0.5, 0.1])
    ref = Reference(np.array([0.35, -0.5]), np.array([0.2, 0.4]), np.array([1.0, -2.0]))
    state = DisturbanceObserverState(r=np.array([1.0, -2.0]), p0=np.array([3.0, 4.0]),
                                     integral=np.array([0.5, 0.25]), tau=np.array([10.0, 5.0]),
                                     h=np.array([-100.0, 30.0]), t=0.010)  # fmt: skip
    tau, new = law(0.011, q, dq, ref, state)
    B, C, g = ARM.mass_matrix(q), ARM.coriolis(q, dq), ARM.gravity(q)
    f = ARM.friction(dq)
    h = C.T @ dq - f - g
    integral = state.integral + (0.011 - 0.010) * (state.tau + 0.5 * (h + state.h) + state.r)
    r = law.K_O * (B @ dq - state.p0 - integral)
    y = ref.ddq + KD * (ref.dq - dq) + KP * (ref.q - q)
    np.testing.assert_allclose(new.integral, integral, rtol=1e-14)
    np.testing.assert_allclose(new.r, r, rtol=1e-12)
    np.testing.assert_allclose(tau, B @ y + C @ dq + f + g - r, rtol=1e-12)
    np.testing.assert_array_equal(new.tau, tau)


def test_its_residual_is_a_first_order_filter_of_an_external_torque() -> None:
    k_o, step, at = 20.0, np.array([40.0, -15.0]), 1.0
    plant = Plant(ARM, disturbance=Disturbance(step=tuple(step), step_time=at))
    law = DisturbanceObserver(ARM, KP, KD, np.array([k_o, k_o]))
    run = simulate(plant, law, seed_reference(), t_final=3.0)
    r = run.signals["r"]
    before = run.t < at
    # the exact model: nothing to see but the integral's rounding (torques of 12 kN·m at t = 0)
    assert np.abs(r[before]).max() < 1e-4 * np.abs(step).max()
    for tau_after in (0.5 / k_o, 1.0 / k_o, 3.0 / k_o):
        k = int(np.searchsorted(run.t, at + tau_after))
        expected = (1.0 - np.exp(-k_o * (run.t[k] - at))) * step
        np.testing.assert_allclose(r[k], expected, atol=0.02 * np.abs(step).max())
    np.testing.assert_allclose(r[-1], step, rtol=1e-3)  # settled: r = τ_d


def test_it_removes_most_of_computed_torques_error_under_the_wrong_model() -> None:
    wrong = ARM.replace(a1=0.5, a2=0.7)  # the wrong model of §3.2.2
    plant = Plant(ARM)
    ct = simulate(plant, ComputedTorque(wrong, KP, KD), seed_reference(), t_final=10.0)
    dob = simulate(plant, DisturbanceObserver(wrong, KP, KD, np.array([50.0, 50.0])),
                   seed_reference(), t_final=10.0)  # fmt: skip
    late_ct, late_dob = ct.metrics()["late_max_error"], dob.metrics()["late_max_error"]
    assert not dob.diverged
    assert np.all(late_dob < 0.05 * late_ct), (late_dob, late_ct)
