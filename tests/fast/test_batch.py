"""simulate_batch: a batch of perturbed plants equals the single runs, metrics while running."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm import (
    AdaptiveRho,
    ComputedTorque,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    TwoLinkParams,
    seed_reference,
    simulate,
)
from robustarm.fast import simulate_batch
from robustarm.metrics import METRIC_NAMES

KP, KD = [49, 68], [15, 28]
WRONG = TwoLinkArm().replace(a1=0.5, a2=0.7)


def _perturbed(rng, B: int) -> np.ndarray:
    theta = np.tile(TwoLinkArm().theta, (B, 1))
    theta[:, 4:8] *= rng.uniform(0.8, 1.2, size=(B, 4))  # masses and inertias ±20 %
    return theta


@pytest.fixture(scope="module")
def batch_and_singles():
    rng = np.random.default_rng(7)
    theta = _perturbed(rng, 4)
    c = RobustInverseDynamics(WRONG, KP, KD, AdaptiveRho(1000), epsilon=0.07)
    batch = simulate_batch(
        Plant(TwoLinkArm()), c, seed_reference(), t_final=2.0, plant_params=theta
    )
    singles = [
        simulate(Plant(TwoLinkArm(TwoLinkParams(*row))), c, seed_reference(), t_final=2.0)
        for row in theta
    ]
    return theta, c, batch, singles


def test_batch_runs_equal_single_runs(batch_and_singles) -> None:
    _theta, _c, batch, singles = batch_and_singles
    assert batch.q is not None and batch.q.shape == (4, 2001, 2)
    for b, single in enumerate(singles):
        run = batch.result(b)
        for name in ("q", "dq", "tau"):
            np.testing.assert_allclose(
                getattr(run, name), getattr(single, name), rtol=0, atol=1e-10
            )
        for key, value in single.signals.items():
            np.testing.assert_allclose(run.signals[key], value, rtol=0, atol=1e-10)


def test_running_metrics_equal_the_stored_series_metrics(batch_and_singles) -> None:
    _theta, _c, batch, singles = batch_and_singles
    for b, single in enumerate(singles):
        expected = single.metrics()
        for name in METRIC_NAMES:
            np.testing.assert_allclose(
                batch.metrics[name][b], expected[name], rtol=1e-10, atol=1e-12, err_msg=name
            )
        assert batch.metrics["rho_final"][b] == pytest.approx(expected["rho_final"], rel=1e-12)
    assert not batch.diverged.any()


def test_decimated_series_and_metrics_only(batch_and_singles) -> None:
    theta, c, full, _singles = batch_and_singles
    kw = dict(t_final=2.0, plant_params=theta)
    every = simulate_batch(Plant(TwoLinkArm()), c, seed_reference(), log_every=10, **kw)
    assert every.q is not None and every.q.shape == (4, 201, 2)
    np.testing.assert_array_equal(every.t, full.t[::10])
    np.testing.assert_array_equal(every.q, full.q[:, ::10])
    np.testing.assert_array_equal(every.signals["rho"], full.signals["rho"][:, ::10])
    bare = simulate_batch(Plant(TwoLinkArm()), c, seed_reference(), keep_series=False, **kw)
    assert bare.q is None and bare.signals["rho"].shape == (4, 0)
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(bare.metrics[name], full.metrics[name])
    with pytest.raises(ValueError, match="log_every"):
        every.result(0)


def test_batched_initial_states_and_controller_models() -> None:
    rng = np.random.default_rng(3)
    q0 = rng.uniform(-0.2, 0.2, size=(3, 2))
    models = np.tile(WRONG.theta, (3, 1))
    models[:, 0] = [0.5, 0.7, 0.9]  # the controller's a1
    c = ComputedTorque(WRONG, KP, KD)
    batch = simulate_batch(
        Plant(TwoLinkArm()), c, seed_reference(), t_final=0.5, q0=q0, model_params=models
    )
    for b in range(3):
        single = simulate(
            Plant(TwoLinkArm()), ComputedTorque(WRONG.replace(a1=models[b, 0]), KP, KD),
            seed_reference(), t_final=0.5, q0=q0[b],
        )  # fmt: skip
        np.testing.assert_allclose(batch.result(b).q, single.q, rtol=0, atol=1e-10)
        np.testing.assert_allclose(batch.signals["y"][b], single.signals["y"], atol=1e-9)


def test_a_diverging_member_is_flagged_and_the_others_run_on() -> None:
    theta = np.tile(TwoLinkArm().theta, (2, 1))
    c = ComputedTorque(TwoLinkArm(), [1e6, 1e6], [2e3, 2e3])
    batch = simulate_batch(
        Plant(TwoLinkArm()), c, seed_reference(), t_final=2.0, dt_control=1e-2,
        plant_params=theta, q0=np.array([[0.0, 0.0], [0.0, 0.0]]), divergence_bound=1e3,
    )  # fmt: skip
    single = simulate(
        Plant(TwoLinkArm()), c, seed_reference(), t_final=2.0, dt_control=1e-2,
        divergence_bound=1e3,
    )  # fmt: skip
    assert batch.diverged.all() and batch.messages[0] == single.message
    assert batch.samples[0] == single.t.size
    assert np.isnan(batch.metrics["late_max_error"]).all()  # no late window: the run stopped
    np.testing.assert_allclose(batch.metrics["max_error"][0], single.metrics()["max_error"])


def test_bad_batches_are_refused() -> None:
    c = ComputedTorque(WRONG, KP, KD)
    plant = Plant(TwoLinkArm())
    with pytest.raises(ValueError, match="batch sizes differ"):
        simulate_batch(
            plant, c, seed_reference(), t_final=0.1, plant_params=np.tile(WRONG.theta, (2, 1)),
            q0=np.zeros((3, 2)),
        )  # fmt: skip
    with pytest.raises(ValueError, match="columns"):
        simulate_batch(plant, c, seed_reference(), t_final=0.1, plant_params=np.zeros((2, 3)))
    with pytest.raises(ValueError, match="compiled engine"):
        simulate_batch(plant, type("C", (ComputedTorque,), {})(WRONG, KP, KD), seed_reference(),
                       t_final=0.1)  # fmt: skip


def test_the_noise_table_is_the_same_whatever_the_thread_count() -> None:
    """Each run's draws come from its own seed, as the reference loop draws them, whichever
    thread fills its row."""
    from robustarm import Sensors
    from robustarm.fast.conditions import Conditions, noise_table

    conditions = Conditions.of(Plant(TwoLinkArm()), Sensors(noise_q=(1e-3, 1e-3),
                                                            noise_dq=(1e-2, 1e-2)), 0)  # fmt: skip
    seeds = [5, 0, 9, 5, 123]
    tables = [noise_table(conditions, 300, seeds, threads=k) for k in (1, 2, 5)]
    for table in tables[1:]:
        assert np.array_equal(table, tables[0])
    for b, seed in enumerate(seeds):
        drawn = np.random.default_rng(seed).standard_normal((301, 4))
        assert np.array_equal(tables[0][b], drawn)
