"""Active disturbance rejection control (control/adrc.py): its arithmetic against the equations
on a hand-made state; what defines it — the extended state observer's bandwidth ω_o sets how
fast z₃ finds the total disturbance (doubling ω_o halves the time, all three poles at −ω_o) —
shown on per-joint double integrators q̈ = f + b₀ u, integrated exactly with the torque held;
and that it tracks the seed's reference on the arm knowing nothing of its model but b₀."""

from __future__ import annotations

import numpy as np

from robustarm.control.adrc import ADRC, ADRCState, nominal_input_gain
from robustarm.models import TwoLinkArm
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.trajectories import Reference, seed_reference

ARM = TwoLinkArm()


def test_the_torque_is_the_equations_on_a_hand_made_state() -> None:
    w_c, w_o, b0 = np.array([8.0, 5.0]), np.array([40.0, 30.0]), np.array([0.01, 0.02])
    law = ADRC(ARM, w_c, w_o, b0)
    q, dq = np.array([0.3, -0.4]), np.array([0.5, 0.1])
    ref = Reference(np.array([0.35, -0.5]), np.array([0.2, 0.4]), np.array([1.0, -2.0]))
    state = ADRCState(z1=np.array([0.31, -0.41]), z2=np.array([0.4, 0.2]),
                      z3=np.array([3.0, -1.0]), tau=np.array([10.0, -5.0]), t=0.010)  # fmt: skip
    tau, new = law(0.011, q, dq, ref, state)
    dt, eps = 0.011 - 0.010, state.z1 - q
    z1 = state.z1 + dt * (state.z2 - 3 * w_o * eps)
    z2 = state.z2 + dt * (state.z3 - 3 * w_o**2 * eps + b0 * state.tau)
    z3 = state.z3 - dt * w_o**3 * eps
    u0 = ref.ddq + 2 * w_c * (ref.dq - z2) + w_c**2 * (ref.q - z1)
    for got, want in ((new.z1, z1), (new.z2, z2), (new.z3, z3), (tau, (u0 - z3) / b0)):
        np.testing.assert_allclose(got, want, rtol=1e-13)


def test_b0_defaults_to_the_models_inverse_inertia_at_zero() -> None:
    law = ADRC(ARM, np.array([8.0, 8.0]), np.array([40.0, 40.0]))
    np.testing.assert_allclose(law.b0, 1.0 / np.diag(ARM.mass_matrix(np.zeros(2))))
    np.testing.assert_allclose(nominal_input_gain(ARM), law.b0)


def _time_to_find(omega_o: float, f: np.ndarray, b0: np.ndarray, dt: float = 1e-4) -> float:
    """The time after which z₃ stays within 2 % of the constant disturbance f, the ESO running
    on double integrators q̈ = f + b₀ u held at rest (q_d = 0) by the law itself."""
    law = ADRC(ARM, np.array([2.0, 2.0]), np.array([omega_o, omega_o]), b0)
    q, dq = np.zeros(2), np.zeros(2)
    zero = np.zeros(2)
    state = law.init(q, dq, Reference(zero, zero, zero))
    outside = 0.0
    for k in range(int(2.0 / dt)):
        t = k * dt
        tau, state = law(t, q, dq, Reference(zero, zero, zero), state)
        if np.any(np.abs(state.z3 - f) > 0.02 * np.abs(f)):
            outside = t
        a = f + b0 * tau
        q, dq = q + dt * dq + 0.5 * dt * dt * a, dq + dt * a
    return outside


def test_the_observer_bandwidth_sets_how_fast_the_disturbance_is_found() -> None:
    f, b0 = np.array([3.0, -2.0]), np.array([0.01, 0.02])
    slow, fast = _time_to_find(20.0, f, b0), _time_to_find(40.0, f, b0)
    assert 0.0 < fast < slow < 1.5
    assert 1.8 < slow / fast < 2.2, (slow, fast)  # the error's poles all at −ω_o: time ∝ 1/ω_o


def test_it_tracks_the_seeds_reference_knowing_only_b0() -> None:
    run = simulate(Plant(ARM), ADRC(ARM, np.array([10.0, 10.0]), np.array([60.0, 60.0])),
                   seed_reference(), t_final=10.0)  # fmt: skip
    assert not run.diverged
    assert np.all(run.metrics()["late_max_error"] < 0.02)
