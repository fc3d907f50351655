"""The plant's disturbance and payload change, the one-sample delay, and all-off = ideal."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from robustarm import (
    Actuators,
    AdaptiveRho,
    ComputedTorque,
    Disturbance,
    PayloadChange,
    Plant,
    RobustInverseDynamics,
    Sensors,
    TwoLinkArm,
    forward_dynamics,
    seed_reference,
    simulate,
)
from robustarm.fast.packing import compiled_support
from robustarm.trajectories import Reference

KP, KD = [49, 68], [15, 28]
ARM, WRONG = TwoLinkArm(), TwoLinkArm().replace(a1=0.5, a2=0.7)
CT = ComputedTorque(WRONG, KP, KD)
SEED_ROBUST = RobustInverseDynamics(WRONG, KP, KD, AdaptiveRho(1000), epsilon=0.07)
Q, DQ, TAU = np.array([0.3, 1.1]), np.array([0.5, -0.2]), np.array([400.0, 150.0])


@dataclass(frozen=True)
class _State:
    pass


@dataclass(frozen=True)
class OpenLoop:
    """τ(t) whatever the state: shows what the loop does to the torque by itself."""

    needs_plant_acceleration = False

    def init(self, q0: Any, dq0: Any, ref0: Reference) -> _State:
        return _State()

    def __call__(self, t: float, q: Any, dq: Any, ref: Any, state: Any, **_: Any) -> Any:
        return np.array([300.0 + 50 * np.sin(7 * t), 120.0 * np.cos(3 * t)]), state


@dataclass(frozen=True)
class PlusTorque:
    """A controller's torque plus a constant: the disturbance added by hand."""

    inner: ComputedTorque
    extra: Any
    needs_plant_acceleration = False

    def init(self, q0: Any, dq0: Any, ref0: Reference) -> Any:
        return self.inner.init(q0, dq0, ref0)

    def __call__(self, t: float, q: Any, dq: Any, ref: Any, state: Any, **kw: Any) -> Any:
        tau, state = self.inner(t, q, dq, ref, state, **kw)
        return tau + self.extra, state


def test_one_sample_delay_shifts_the_applied_torque_exactly() -> None:
    now = simulate(Plant(ARM), OpenLoop(), seed_reference(), t_final=0.2)
    late = simulate(Plant(ARM), OpenLoop(), seed_reference(), t_final=0.2, delay_samples=1)
    assert np.array_equal(late.tau[0], [0.0, 0.0])  # nothing computed yet: zero torque
    assert np.array_equal(late.tau[1:], now.tau[:-1])
    assert np.array_equal(late.signals["tau_command"], now.tau)
    # In closed loop, the torque applied at t_k is the command of t_{k-1}.
    r = simulate(Plant(ARM), CT, seed_reference(), t_final=0.2, delay_samples=1)
    assert np.array_equal(r.tau[1:], r.signals["tau_command"][:-1])
    with pytest.raises(ValueError, match="delay_samples"):
        simulate(Plant(ARM), CT, seed_reference(), t_final=0.2, delay_samples=2)


def test_delay_then_limits() -> None:
    plant = Plant(ARM, actuators=Actuators(torque_limit=(320.0, 100.0)))
    r = simulate(plant, OpenLoop(), seed_reference(), t_final=0.1, delay_samples=1)
    command = r.signals["tau_command"]
    assert np.array_equal(r.tau[1:], np.clip(command[:-1], [-320, -100], [320, 100]))
    # "saturated" compares the applied torque with the command that reached the drive.
    assert np.array_equal(r.signals["saturated"][1:], (r.tau[1:] != command[:-1]).astype(float))


def test_payload_change_switches_the_acceleration_at_its_time_and_not_before() -> None:
    plant = Plant(ARM, payload_change=PayloadChange(time=0.1, model=ARM.with_payload(10.0)))
    before = plant.acceleration(Q, DQ, TAU, t=0.1 - 1e-12)
    after = plant.acceleration(Q, DQ, TAU, t=0.1)
    assert np.array_equal(before, forward_dynamics(ARM, Q, DQ, TAU))
    assert np.array_equal(after, forward_dynamics(ARM.with_payload(10.0), Q, DQ, TAU))
    assert not np.allclose(before, after)
    # In a run: identical up to the sample at t = 0.1 s, different from the next one on (the
    # ideal runs take the reference loop too: the compiled one may differ in the last bit).
    switched = simulate(plant, CT, seed_reference(), t_final=0.2, engine="reference")
    bare = simulate(Plant(ARM), CT, seed_reference(), t_final=0.2, engine="reference")
    fast = simulate(plant, CT, seed_reference(), t_final=0.2, engine="compiled")
    np.testing.assert_allclose(fast.q, switched.q, rtol=0, atol=1e-12)  # the C switches alike
    k = 100
    assert np.array_equal(switched.q[: k + 1], bare.q[: k + 1])
    assert np.array_equal(switched.tau[: k + 1], bare.tau[: k + 1])
    assert not np.array_equal(switched.q[k + 1], bare.q[k + 1])
    # A change at t = 0 is the loaded arm from the start.
    at_zero = Plant(ARM, payload_change=PayloadChange(time=0.0, model=ARM.with_payload(10.0)))
    loaded = simulate(
        Plant(ARM.with_payload(10.0)), CT, seed_reference(), t_final=0.1, engine="reference"
    )
    assert np.array_equal(
        simulate(at_zero, CT, seed_reference(), t_final=0.1, engine="reference").q, loaded.q
    )


@pytest.mark.parametrize("delay", [0, 1])
def test_the_law_that_reads_the_plants_acceleration_runs_compiled_as_in_the_reference(
    delay: int,
) -> None:
    """V̇ from the plant's q̈ under every condition at once: the compiled loop prepares each
    sample's true state once for that q̈ and RK4's first stage (plant_prepare / plant_finish),
    across the payload change (the other plant's halves from its time on), the limits, the
    disturbance, noisy quantized sensors and two RK4 substeps."""
    plant = Plant(
        ARM,
        actuators=Actuators(torque_limit=(900.0, 400.0), rate_limit=(2e5, 1e5)),
        disturbance=Disturbance(constant=(5.0, -3.0), amplitude=(20.0, 10.0), omega=(6.0, 4.0)),
        payload_change=PayloadChange(time=0.15, model=ARM.with_payload(8.0)),
    )
    sensors = Sensors(noise_q=(1e-4, 1e-4), resolution=(1e-5, 1e-5), seed=4)
    runs = {
        engine: simulate(plant, SEED_ROBUST, seed_reference(), t_final=0.3, substeps=2,
                         sensors=sensors, delay_samples=delay, engine=engine)
        for engine in ("reference", "compiled")
    }  # fmt: skip
    ref, fast = runs["reference"], runs["compiled"]
    assert not ref.diverged and np.ptp(ref.signals["rho"]) > 0  # ρ adapted: V̇ was read
    np.testing.assert_allclose(fast.q, ref.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(fast.tau, ref.tau, rtol=1e-10, atol=1e-8)
    np.testing.assert_allclose(fast.signals["Vdot"], ref.signals["Vdot"], rtol=1e-8, atol=1e-8)


def test_disturbance_enters_as_an_additive_torque() -> None:
    d = Disturbance(
        constant=(40.0, -15.0),
        amplitude=(20.0, 5.0),
        omega=(6.0, 9.0),
        phase=(0.3, 0.0),
        step=(10.0, 10.0),
        step_time=0.05,
    )
    plant = Plant(ARM, disturbance=d)
    for t in (0.0, 0.049, 0.05, 0.3):
        expected = np.array([40 + 20 * np.sin(6 * t + 0.3), -15 + 5 * np.sin(9 * t)])
        expected += 10.0 * (t >= 0.05)
        assert np.allclose(d(t), expected, rtol=1e-14, atol=1e-12)
        ddq = plant.acceleration(Q, DQ, TAU, t=t)
        assert np.array_equal(ddq, forward_dynamics(ARM, Q, DQ, TAU + d(t)))
    # A constant disturbance does to the arm what the same torque added by the controller does.
    const = Plant(ARM, disturbance=Disturbance(constant=(40.0, -15.0)))
    r = simulate(const, CT, seed_reference(), t_final=0.3, engine="reference")
    by_hand = simulate(
        Plant(ARM), PlusTorque(CT, np.array([40.0, -15.0])), seed_reference(), t_final=0.3
    )
    fast = simulate(const, CT, seed_reference(), t_final=0.3, engine="compiled")
    np.testing.assert_allclose(fast.q, r.q, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(fast.signals["tau_disturbance"], r.signals["tau_disturbance"])
    assert np.array_equal(r.q, by_hand.q)
    assert np.array_equal(
        r.tau + np.array([40.0, -15.0]), by_hand.tau
    )  # tau stays the applied torque
    assert np.array_equal(r.signals["tau_disturbance"], np.tile([40.0, -15.0], (r.t.size, 1)))
    with pytest.raises(ValueError, match="amplitude and omega"):
        Disturbance(amplitude=(1.0, 1.0))


@pytest.mark.slow
def test_all_off_is_bit_identical_to_the_ideal_run() -> None:
    off = Plant(ARM, actuators=Actuators(), disturbance=Disturbance(constant=(0.0, 0.0)))
    assert off.conditions == ()
    for engine in ("auto", "reference"):
        ideal = simulate(Plant(ARM), SEED_ROBUST, seed_reference(), t_final=1.0, engine=engine)
        run = simulate(
            off,
            SEED_ROBUST,
            seed_reference(),
            t_final=1.0,
            engine=engine,
            sensors=Sensors(seed=5),
            delay_samples=0,
        )
        assert set(run.signals) == set(ideal.signals)
        for key, value in ideal.series().items():
            assert np.array_equal(run.series()[key], value), key
    if compiled_support(Plant(ARM), SEED_ROBUST) is None:
        assert compiled_support(off, SEED_ROBUST) is None  # still the compiled engine


def test_plant_conditions_name_what_is_on() -> None:
    plant = Plant(
        ARM,
        actuators=Actuators(torque_limit=(1.0, 1.0), rate_limit=(1.0, 1.0)),
        disturbance=Disturbance(step=(1.0, 0.0), step_time=2.0),
        payload_change=PayloadChange(time=5.0, model=ARM.with_payload(1.0)),
    )
    assert plant.conditions == (
        "actuator torque and rate limits",
        "a torque disturbance",
        "a payload change at t = 5 s",
    )
    with pytest.raises(ValueError, match=r"payload_change\.model has"):
        Plant(ARM, payload_change=PayloadChange(time=1.0, model=_ThreeJoints()))
    with pytest.raises(ValueError, match="time"):
        PayloadChange(time=-1.0, model=ARM)


class _ThreeJoints:
    n = 3
