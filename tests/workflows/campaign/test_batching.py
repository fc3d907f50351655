"""A chunk's runs as compiled batches: same metrics as single runs, in order, mixed kinds too."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.experiments import resolve_experiment
from robustarm.simulate import run_simulation
from robustarm.workflows.campaign.batching import batch_key, chunk_metrics


def experiment(name: str, *overrides: str):
    sets = ("simulation.t_final=0.3", *overrides)
    return build(load_experiment(resolve_experiment(name), sets))


def close(a, b) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return bool(np.allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True))


def test_batch_key_groups_runs_that_differ_only_in_their_arms() -> None:
    a = experiment("seed_adaptive_k1000", "plant.params.a1=1.1")
    b = experiment("seed_adaptive_k1000", "plant.params.m_l2=40", "simulation.q0=[0.1, 0]")
    other_gain = experiment("seed_adaptive_k1000", "controller.rho.rate=15")
    other_time = experiment("seed_adaptive_k1000", "simulation.t_final=0.2")
    assert batch_key(a) == batch_key(b)
    assert batch_key(a) != batch_key(other_gain)
    assert batch_key(a) != batch_key(other_time)
    assert batch_key(experiment("seed_pd_gravity")) is not None  # every exported law compiles
    assert batch_key(experiment("seed_noisy")) != batch_key(a)  # conditions: a batch apart


def test_chunk_metrics_equal_single_runs_in_order() -> None:
    experiments = [
        experiment("seed_adaptive_k1000", "plant.params.a1=1.2"),
        experiment("seed_pd_gravity"),  # another law, between two batch members
        experiment("seed_noisy"),  # sensors, limits and a grasp: a batch of its own
        experiment("seed_adaptive_k1000", "plant.params.m_l1=35", "simulation.q0=[0.2, -0.1]"),
        experiment("seed_ct_uncertain", "plant.params.a2=0.8"),  # a batch of its own
        experiment("seed_adaptive_k1000_eps007"),
    ]
    rows = chunk_metrics(experiments)
    assert len(rows) == len(experiments)
    for e, row in zip(experiments, rows, strict=True):
        single = run_simulation(e.plant, e.controller, e.trajectory, e.options).metrics()
        assert set(row) == set(single), (e.config.name, set(row) ^ set(single))
        for key, value in single.items():
            if isinstance(value, str | bool):
                assert row[key] == value, (e.config.name, key)
            else:
                assert close(row[key], value), (e.config.name, key, row[key], value)
    assert rows[0]["rho_final"] != rows[2]["rho_final"]  # different arms, different runs
    assert math.isclose(rows[1]["t_final"], 0.3)


def test_conditions_batch_apart_and_trees_batch() -> None:
    noisy = experiment("seed_noisy", "simulation.t_final=0.05")
    delayed = experiment("seed_adaptive_k1000", "simulation.delay_samples=1")
    other_seed = experiment("seed_noisy", "simulation.t_final=0.05", "simulation.noise_seed=7")
    assert batch_key(noisy) is not None and batch_key(delayed) is not None
    assert batch_key(delayed) != batch_key(experiment("seed_adaptive_k1000"))
    assert batch_key(noisy) == batch_key(other_seed)  # the seed is a per-run row
    panda = [
        experiment("panda_computed_torque", "simulation.t_final=0.05"),
        experiment("panda_computed_torque", "simulation.t_final=0.05", "plant.payload=0.5"),
    ]
    assert batch_key(panda[0]) is not None and batch_key(panda[0]) == batch_key(panda[1])
    rows = chunk_metrics([*panda, noisy, delayed, other_seed])
    for e, row in zip([*panda, noisy, delayed, other_seed], rows, strict=True):
        single = run_simulation(e.plant, e.controller, e.trajectory, e.options).metrics()
        assert close(row["rms_error"], single["rms_error"]), e.config.name
    assert not close(rows[0]["rms_error"], rows[1]["rms_error"])  # the payload mattered


def test_a_runs_seed_seeds_its_sensors() -> None:
    from robustarm.workflows.campaign.grid import expand
    from robustarm.workflows.campaign.sampling import run_spec
    from robustarm.workflows.campaign.schema import parse_campaign

    text = {
        "base": "seed_noisy",
        "samples": 2,
        "grid": {"variants": {"a": {}, "b": {"set": {"controller.rho.leakage": 1.0}}}},
    }
    campaign = expand(parse_campaign(text, folder=Path("."), default_name="c"))
    specs = [run_spec(campaign, i) for i in range(campaign.n_runs)]
    noise = [s.config.simulation.noise_seed for s in specs]  # variant a: runs 0, 1; b: runs 2, 3
    assert noise[0] != noise[1] and noise[0] == noise[2] and noise[1] == noise[3]
    assert noise[0] != specs[0].seed  # a stream apart from the parameter draws
    # A grid over simulation.noise_seed changes the noise (it is not overwritten).
    text["grid"] = {"simulation.noise_seed": [1, 2]}
    swept = expand(parse_campaign(text, folder=Path("."), default_name="c"))
    seeds = [run_spec(swept, i).config.simulation.noise_seed for i in range(swept.n_runs)]
    assert seeds[0] != seeds[2] and seeds[1] != seeds[3]


def test_mujoco_runs_side_by_side_equal_the_runs_in_turn() -> None:
    """MuJoCo plants run one by one in the compiled loop (mj_step with the GIL let go): with two
    threads, two designs of one law (one library, its numbers set per design) on two payloads
    each give, in order, exactly the numbers they give one after the other."""
    import pytest

    pytest.importorskip("mujoco")
    sets = ("plant.engine=mujoco", "simulation.t_final=0.3")
    experiments = [
        build(load_experiment(resolve_experiment("panda_computed_torque"),
                              (*sets, f"plant.payload={m}", f"controller.Kp={[k] * 7}")))
        for k in (100.0, 400.0) for m in (0.0, 1.5)
    ]  # fmt: skip
    in_turn = chunk_metrics(experiments, threads=1)
    side_by_side = chunk_metrics(experiments, threads=2)
    for a, b in zip(in_turn, side_by_side, strict=True):
        for key, value in a.items():
            np.testing.assert_array_equal(np.asarray(value), np.asarray(b[key]), err_msg=key)
    late = [float(np.max(m["late_max_error"])) for m in in_turn]
    assert len(set(late)) == 4  # four different runs, not one four times
