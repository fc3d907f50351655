"""Actuator limits: the applied torque never exceeds them, the saturation is logged, and the
robust law's privileged V̇ sees the torque the plant really gets."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm import (
    Actuators,
    AdaptiveRho,
    ComputedTorque,
    FixedRho,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)
from robustarm.fast.packing import compiled_support

KP, KD = [49, 68], [15, 28]
ARM, WRONG = TwoLinkArm(), TwoLinkArm().replace(a1=0.5, a2=0.7)
# The seed's online-ρ case: it asks for up to ~7800 and ~4100 N·m in its first samples.
SEED_ROBUST = RobustInverseDynamics(WRONG, KP, KD, AdaptiveRho(1000), epsilon=0.07)
LIMIT = np.array([1500.0, 800.0])


def test_torque_limits_hold_on_the_seed_case_and_saturation_is_logged() -> None:
    plant = Plant(ARM, actuators=Actuators(torque_limit=tuple(LIMIT)))
    r = simulate(plant, SEED_ROBUST, seed_reference(), t_final=0.6)
    command, saturated = r.signals["tau_command"], r.signals["saturated"]
    assert np.all(np.abs(r.tau) <= LIMIT)
    assert np.abs(command).max(axis=0) == pytest.approx([7837, 4094], rel=0.01)
    assert np.array_equal(saturated, (np.abs(command) > LIMIT).astype(float))
    assert np.array_equal(r.tau, np.clip(command, -LIMIT, LIMIT))  # Result.tau is the applied
    fraction = r.metrics()["saturated_fraction"]
    assert np.all(fraction > 0) and np.all(fraction < 1)
    assert np.array_equal(fraction, saturated.mean(axis=0))


def test_rate_limits_hold_from_a_drive_at_rest() -> None:
    rate = np.array([2e5, 1e5])  # N·m/s: 200 and 100 N·m per 1 ms sample
    plant = Plant(ARM, actuators=Actuators(torque_limit=(3000, 1500), rate_limit=tuple(rate)))
    r = simulate(plant, SEED_ROBUST, seed_reference(), t_final=0.3)
    steps = np.abs(np.diff(np.vstack([np.zeros(2), r.tau]), axis=0))  # the drive starts at 0
    assert np.all(steps <= rate * 1e-3 * (1 + 1e-12))
    assert np.all(np.abs(r.tau) <= [3000, 1500])
    assert r.signals["saturated"][:5].all()  # the first samples ask for a jump


def test_apply_rate_then_torque_keeps_both_limits(rng) -> None:
    actuators = Actuators(torque_limit=(10.0, 5.0), rate_limit=(1000.0, 300.0))
    previous = np.zeros(2)
    for command in rng.normal(0, 40, size=(500, 2)):
        tau = actuators.apply(command, previous, 1e-3)
        assert np.all(np.abs(tau) <= [10.0, 5.0])
        assert np.all(np.abs(tau - previous) <= np.array([1.0, 0.3]) * (1 + 1e-12))
        previous = tau
    assert np.isnan(actuators.apply(np.array([np.nan, 0.0]), previous, 1e-3)[0])


def test_the_privileged_vdot_sees_the_saturated_torque() -> None:
    # A fixed ρ: the torque the law evaluates V̇ with is the one it returns.
    law = RobustInverseDynamics(WRONG, KP, KD, FixedRho(50.0), epsilon=0.07)
    plant = Plant(ARM, actuators=Actuators(torque_limit=tuple(LIMIT)))
    r = simulate(plant, law, seed_reference(), t_final=0.1)
    n = 2
    for k in (0, 10, 50, 100):
        xi = np.concatenate([r.e[k], r.de[k]])
        Qxi = law.Q @ xi
        ddq = plant.acceleration(r.q[k], r.dq[k], r.tau[k], t=r.t[k])
        vdot = 2 * (r.de[k] @ Qxi[:n] + (r.ddq_ref[k] - ddq) @ Qxi[n:])
        assert r.signals["Vdot"][k] == pytest.approx(vdot, rel=1e-9, abs=1e-9)
    assert r.signals["saturated"][0].all()  # the V̇ above was checked where the limits bind


def test_limits_run_compiled_as_in_the_reference_loop() -> None:
    plant = Plant(ARM, actuators=Actuators(torque_limit=(1500, 800), rate_limit=(5e4, 5e4)))
    ct = ComputedTorque(WRONG, KP, KD)
    assert compiled_support(plant, ct) is None
    fast = simulate(plant, ct, seed_reference(), t_final=0.5, engine="compiled")
    ref = simulate(plant, ct, seed_reference(), t_final=0.5, engine="reference")
    np.testing.assert_allclose(fast.q, ref.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.tau, ref.tau, rtol=1e-12, atol=1e-9)
    for name in ("tau_command", "saturated"):
        np.testing.assert_allclose(fast.signals[name], ref.signals[name], rtol=1e-12, atol=1e-9)
    assert ref.signals["saturated"].any()  # the limits bound
    from robustarm.fast import simulate_batch

    batch = simulate_batch(plant, ct, seed_reference(), t_final=0.5, q0=np.zeros((2, 2)))
    np.testing.assert_array_equal(batch.result(1).tau, fast.tau)


def test_bad_limits_are_refused() -> None:
    with pytest.raises(ValueError, match="torque_limit"):
        Actuators(torque_limit=(0.0, 10.0))
    with pytest.raises(ValueError, match="rate_limit"):
        Actuators(rate_limit=(float("inf"), 10.0))
    with pytest.raises(ValueError, match="torque_limit has 1 values"):
        Plant(ARM, actuators=Actuators(torque_limit=(10.0,)))
