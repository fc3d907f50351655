"""Sensors: seeded noise, encoder quantization and the differenced velocity, as the controller
reads them (the run's q, dq stay the true state)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robustarm import ComputedTorque, Plant, Sensors, TwoLinkArm, seed_reference, simulate
from robustarm.trajectories import Reference

KP, KD = [49, 68], [15, 28]
ARM = TwoLinkArm()
CT = ComputedTorque(TwoLinkArm().replace(a1=0.5, a2=0.7), KP, KD)
STEP = 2 * math.pi / 2**16  # a 16-bit encoder [rad/count]


def _run(sensors: Sensors, t_final: float = 0.3, engine: str = "reference"):  # type: ignore[no-untyped-def]
    return simulate(Plant(ARM), CT, seed_reference(), t_final=t_final, sensors=sensors,
                    engine=engine)  # type: ignore[arg-type]  # fmt: skip


def test_the_compiled_loop_reads_the_same_noisy_quantized_readings() -> None:
    """The C reads each run's noise table, drawn as the reference loop draws (position noise,
    then velocity noise, per sample), and rounds to the encoder's step half to even."""
    for sensors in (Sensors(noise_q=(1e-4, 2e-4), noise_dq=(1e-3, 1e-3), resolution=(STEP, STEP),
                            seed=3),
                    Sensors(noise_q=(1e-4, 1e-4), velocity="difference", seed=4)):  # fmt: skip
        ref, fast = _run(sensors, 0.5), _run(sensors, 0.5, engine="compiled")
        for name in ("q_measured", "dq_measured"):
            np.testing.assert_allclose(fast.signals[name], ref.signals[name], rtol=0, atol=1e-9)
        np.testing.assert_allclose(fast.q, ref.q, rtol=0, atol=1e-12)


def _readings(sensors: Sensors, samples: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """The readings of a fixed true motion, sample by sample."""
    t = np.arange(samples) * 1e-3
    q = np.stack([np.sin(t), 0.5 * np.cos(2 * t)], axis=1)
    dq = np.stack([np.cos(t), -np.sin(2 * t)], axis=1)
    state = sensors.init()
    out_q, out_dq = [], []
    for k in range(samples):
        q_m, dq_m, state = sensors.measure(q[k], dq[k], 1e-3, state)
        out_q.append(q_m)
        out_dq.append(dq_m)
    return np.array(out_q), np.array(out_dq)


def test_same_seed_same_series_other_seed_different() -> None:
    noisy = dict(noise_q=(1e-4, 2e-4), noise_dq=(1e-3, 1e-3), resolution=(STEP, STEP))
    a, b = _run(Sensors(**noisy, seed=3)), _run(Sensors(**noisy, seed=3))  # type: ignore[arg-type]
    c = _run(Sensors(**noisy, seed=4))  # type: ignore[arg-type]
    for key in ("q_measured", "dq_measured"):
        assert np.array_equal(a.signals[key], b.signals[key])
        assert not np.array_equal(a.signals[key], c.signals[key])
    assert np.array_equal(a.q, b.q) and np.array_equal(a.tau, b.tau)
    assert not np.array_equal(a.tau, c.tau)


def test_noise_has_the_stated_spread_and_no_bias() -> None:
    q_m, dq_m = _readings(Sensors(noise_q=(1e-4, 1e-3), noise_dq=(1e-2, 0.0), seed=0), 4000)
    q_true, dq_true = _readings(Sensors(), 4000)
    dev_q, dev_dq = q_m - q_true, dq_m - dq_true
    assert np.allclose(dev_q.std(axis=0), [1e-4, 1e-3], rtol=0.05)
    assert np.allclose(dev_dq.std(axis=0), [1e-2, 0.0], rtol=0.05)
    assert np.all(np.abs(dev_q.mean(axis=0)) < 4 * np.array([1e-4, 1e-3]) / np.sqrt(4000))


def test_quantized_readings_lie_on_the_grid_within_half_a_step() -> None:
    resolution = (STEP, 1e-3)
    q_m, dq_m = _readings(Sensors(resolution=resolution))
    q_true, dq_true = _readings(Sensors())
    counts = q_m / np.array(resolution)
    assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-6)
    assert np.all(np.abs(q_m - q_true) <= np.array(resolution) / 2 * (1 + 1e-9))
    assert np.array_equal(dq_m, dq_true)  # a measured velocity is not quantized
    # In a run as well, noise first and then the quantizer.
    r = _run(Sensors(noise_q=(1e-4, 1e-4), resolution=resolution, seed=1))
    counts = r.signals["q_measured"] / np.array(resolution)
    assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-6)


def test_differenced_velocity_is_the_backward_difference_of_the_readings() -> None:
    r = _run(Sensors(noise_q=(1e-4, 1e-4), resolution=(STEP, STEP), velocity="difference"))
    q_m, dq_m = r.signals["q_measured"], r.signals["dq_measured"]
    assert np.array_equal(dq_m[0], [0.0, 0.0])  # no earlier reading: the estimate starts at 0
    assert np.array_equal(dq_m[1:], (q_m[1:] - q_m[:-1]) / 1e-3)


def test_the_controller_sees_the_readings_and_the_run_keeps_the_truth() -> None:
    r = _run(Sensors(noise_q=(1e-3, 1e-3), noise_dq=(1e-2, 1e-2), seed=2), t_final=0.05)
    clean = _run(Sensors(), t_final=0.05)
    assert not np.array_equal(r.signals["q_measured"], r.q)
    ref = seed_reference()(r.t)
    state = CT.init(r.q[0], r.dq[0], Reference(ref.q[0], ref.dq[0], ref.ddq[0]))
    for k in range(r.t.size):  # ComputedTorque keeps no state: recompute each torque
        ref_k = Reference(ref.q[k], ref.dq[k], ref.ddq[k])
        tau, _ = CT(r.t[k], r.signals["q_measured"][k], r.signals["dq_measured"][k], ref_k, state)
        assert np.array_equal(tau, r.tau[k])
    # Ideal sensors are no sensors: the same run, without the extra series.
    bare = simulate(Plant(ARM), CT, seed_reference(), t_final=0.05, engine="reference")
    assert np.array_equal(clean.q, bare.q) and set(clean.signals) == set(bare.signals)


def test_bad_sensors_are_refused() -> None:
    with pytest.raises(ValueError, match="noise_q"):
        Sensors(noise_q=(-1e-4, 0.0))
    with pytest.raises(ValueError, match="resolution"):
        Sensors(resolution=(0.0, STEP))
    with pytest.raises(ValueError, match="noise_dq"):
        Sensors(noise_dq=(1e-3, 1e-3), velocity="difference")
    with pytest.raises(ValueError, match="velocity"):
        Sensors(velocity="estimated")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="seed"):
        Sensors(seed=-1)
    with pytest.raises(ValueError, match="noise_q has 3 values"):
        _run(Sensors(noise_q=(1e-4, 1e-4, 1e-4)))
