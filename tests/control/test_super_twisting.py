"""Super-twisting sliding mode (control/super_twisting.py): its arithmetic against the equations
on a hand-made state, the continuity that defines it (no jump of u where s changes sign, unlike
the first-order sliding mode), the integral term summed per sample, and what it exists for: on
the seed's arm under the wrong model of §3.2.2 it drives s to zero where the saturated sliding
mode, at more torque, leaves an error of the layer's width."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.control.sliding_mode import SlidingMode
from robustarm.control.super_twisting import SuperTwisting, SuperTwistingState
from robustarm.models import TwoLinkArm
from robustarm.plant import Plant
from robustarm.simulate import simulate
from robustarm.trajectories import Reference, seed_reference

MODEL = TwoLinkArm().replace(a1=0.5, a2=0.7)  # the wrong model of §3.2.2
LAMBDA, K1, K2 = np.array([5.0, 5.0]), np.array([200.0, 80.0]), np.array([2000.0, 800.0])


def _law() -> SuperTwisting:
    return SuperTwisting(MODEL, LAMBDA, K1, K2)


def test_the_torque_is_the_equation_on_a_hand_made_state() -> None:
    q, dq = np.array([0.3, -0.4]), np.array([0.5, 0.1])
    ref = Reference(np.array([0.35, -0.5]), np.array([0.2, 0.4]), np.array([1.0, -2.0]))
    state = SuperTwistingState(s=np.zeros(2), v=np.array([3.0, -1.0]), t=0.010)
    tau, new = _law()(0.011, q, dq, ref, state)
    e, de = ref.q - q, ref.dq - dq
    s = de + LAMBDA * e
    v = state.v + (0.011 - 0.010) * K2 * np.sign(s)
    expected = (MODEL.mass_matrix(q) @ (ref.ddq + LAMBDA * de)
                + MODEL.coriolis(q, dq) @ (ref.dq + LAMBDA * e) + MODEL.gravity(q)
                + K1 * np.sqrt(np.abs(s)) * np.sign(s) + v)  # fmt: skip
    np.testing.assert_allclose(tau, expected, rtol=1e-14)
    np.testing.assert_allclose(new.s, s, rtol=1e-15)
    np.testing.assert_allclose(new.v, v, rtol=1e-15)
    assert new.t == 0.011


def test_the_first_sample_adds_nothing_to_v() -> None:
    ref = seed_reference()(0.0)
    q, dq = np.array([0.1, 0.2]), np.zeros(2)
    law = _law()
    _, state = law(0.0, q, dq, ref, law.init(q, dq, ref))
    np.testing.assert_array_equal(state.v, 0.0)


@pytest.mark.parametrize("delta", [1e-2, 1e-4, 1e-6, 1e-8])
def test_the_control_is_continuous_where_s_changes_sign(delta: float) -> None:
    """u(s = +δ) − u(s = −δ) → 0 with δ (bounded by 2 k₁ √δ + the model terms' O(δ)), where
    the first-order sliding mode's k ⊙ sgn(s) jumps by 2k however small δ is."""
    q, dq = np.array([0.3, -0.4]), np.array([0.5, 0.1])
    ref_q, ddq = np.array([0.35, -0.5]), np.zeros(2)
    state = SuperTwistingState(s=np.zeros(2), v=np.zeros(2), t=0.0)
    law = _law()
    sign_law = SlidingMode(MODEL, LAMBDA, np.array([1e-9, 1e-9]), K1, np.array([1e-12] * 2))
    jumps, sign_jumps = [], []
    for lw, jump in ((law, jumps), (sign_law, sign_jumps)):
        # s = q̃̇ + Λ q̃ = ±δ with q̃ fixed: move q̇_d only
        base = dq + LAMBDA * (q - ref_q)
        up = lw(0.0, q, dq, Reference(ref_q, base + delta, ddq), state)[0]
        down = lw(0.0, q, dq, Reference(ref_q, base - delta, ddq), state)[0]
        jump.append(np.abs(up - down))
    # the model terms B̂ q̈_r + Ĉ q̇_r move by (B̂ Λ + Ĉ) 2δ: Lipschitz, continuous
    lipschitz = np.abs(MODEL.mass_matrix(q) * LAMBDA).sum(1) + np.abs(MODEL.coriolis(q, dq)).sum(1)
    assert np.all(jumps[0] <= 2 * K1 * np.sqrt(delta) + 2 * lipschitz * delta * 1.001)
    assert np.all(sign_jumps[0] >= 2 * K1 * 0.999)


def test_it_drives_s_to_zero_under_the_wrong_model() -> None:
    plant = Plant(TwoLinkArm())
    st = simulate(plant, _law(), seed_reference(), t_final=10.0)
    sliding = SlidingMode(MODEL, LAMBDA, np.array([500.0, 200.0]), np.array([300.0, 100.0]),
                          np.array([0.2, 0.2]))  # fmt: skip
    sm = simulate(plant, sliding, seed_reference(), t_final=10.0)
    late_st = st.metrics()["late_max_error"]
    late_sm = sm.metrics()["late_max_error"]
    assert not st.diverged
    assert np.all(late_st < 1e-4), late_st
    assert np.all(late_st < 0.01 * late_sm), (late_st, late_sm)
    assert np.all(st.metrics()["max_torque"] < sm.metrics()["max_torque"])
