"""The [sensors], [actuators], [disturbance], [plant.payload_change] tables and the
simulation's delay and seed: built, round-tripped, and refused with the key named."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robustarm.config import ConfigError, dump_experiment, load_experiment
from robustarm.config.builders import build
from robustarm.experiments import bundled_experiments
from robustarm.workflows.run import describe, run_experiment

BASE = """
name = "t"
[model.params]
a1 = 0.5
[trajectory]
type = "raised_cosine"
start = ["pi/4", "pi/2"]
amplitude = [0.5, 0.25]
omega = ["pi/2", "pi"]
[controller]
type = "computed_torque"
Kp = [49, 68]
Kd = [15, 28]
[simulation]
t_final = 0.2
"""

FULL = (
    BASE
    + """delay_samples = 1
noise_seed = 7
[sensors]
noise_q = [1e-4, 1e-4]
resolution = ["2*pi/2**16", "2*pi/2**16"]
velocity = "difference"
[actuators]
torque_limit = [1500, 800]
rate_limit = [2e5, 1e5]
[disturbance]
constant = [10, 0]
amplitude = [5, 5]
omega = [3, 3]
[plant.payload_change]
time = 0.1
payload = 10.0
"""
)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "exp.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_every_condition_is_built_and_round_trips(tmp_path) -> None:
    config = load_experiment(_write(tmp_path, FULL))
    experiment = build(config)
    sensors = experiment.options.sensors
    assert sensors.seed == 7 and sensors.velocity == "difference"
    assert sensors.resolution == (2 * math.pi / 65536,) * 2
    assert experiment.options.delay_samples == 1
    plant = experiment.plant
    assert plant.actuators is not None and plant.actuators.rate_limit == (2e5, 1e5)
    assert plant.payload_change is not None and plant.payload_change.time == 0.1
    assert plant.payload_change.model.params.m_p == 10.0  # type: ignore[attr-defined]
    assert experiment.model.params.m_p == 0.0  # type: ignore[attr-defined]  # not told
    assert len(plant.conditions) == 3
    again = load_experiment(_write(tmp_path, dump_experiment(config)))
    assert again == config
    text = describe(experiment)
    for words in ("encoder step", "q̇ by differencing", "|τ| <=", "payload -> 10 kg", "late"):
        assert words in text, words


def test_absent_or_empty_tables_are_the_ideal_run(tmp_path) -> None:
    config = load_experiment(_write(tmp_path, BASE))
    assert config.sensors is None and config.actuators is None and config.disturbance is None
    assert "sensors" not in dump_experiment(config)  # old resolved configs keep their shape
    empty = load_experiment(_write(tmp_path, BASE + "[sensors]\n[actuators]\n[disturbance]\n"))
    experiment = build(empty)
    assert experiment.options.sensors is None and experiment.plant.conditions == ()


def test_overrides_switch_conditions_on(tmp_path) -> None:
    path = _write(tmp_path, BASE)
    config = load_experiment(
        path,
        (
            "sensors.noise_q=[1e-4, 1e-4]",
            "actuators.torque_limit=[100, 50]",
            "simulation.noise_seed=3",
        ),
    )
    experiment, result = run_experiment(config)
    assert experiment.options.sensors.seed == 3
    assert np.all(np.abs(result.tau) <= [100, 50])
    assert {"q_measured", "tau_command", "saturated"} <= set(result.signals)


@pytest.mark.parametrize(
    ("extra", "key"),
    [
        ("[sensors]\nnoise_q = [-1e-4, 0]\n", "sensors.noise_q"),
        ("[sensors]\nnoise_q = [1e-4]\n", "sensors.noise_q has 1 values"),
        ("[sensors]\nresolution = [0, 1e-4]\n", "sensors.resolution"),
        ("[sensors]\nvelocity = 'estimated'\n", "sensors.velocity"),
        ("[sensors]\nvelocity = 'difference'\nnoise_dq = [1, 1]\n", "sensors.noise_dq"),
        ("[sensors]\nnoise = [1, 1]\n", "sensors.noise: unknown key"),
        ("[actuators]\ntorque_limit = [0, 10]\n", "actuators.torque_limit"),
        ("[actuators]\nrate_limit = [1, 2, 3]\n", "actuators.rate_limit has 3 values"),
        ("[disturbance]\namplitude = [1, 1]\n", "disturbance.amplitude and omega"),
        ("[disturbance]\nstep = [1, 1]\nstep_time = -1\n", "disturbance.step_time"),
        ("[plant.payload_change]\ntime = 1.0\npayload = -2\n", "plant.payload_change.payload"),
        ("[plant.payload_change]\ntime = -1.0\npayload = 2\n", "plant.payload_change.time"),
        ("[plant.payload_change]\npayload = 2\n", "plant.payload_change.time is missing"),
    ],
)
def test_bad_conditions_name_the_key(tmp_path, extra: str, key: str) -> None:
    with pytest.raises(ConfigError, match=key.replace("|", r"\|")):
        build(load_experiment(_write(tmp_path, BASE + extra)))


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("simulation.delay_samples=2", "simulation.delay_samples = 2: expected 0 or 1"),
        ("simulation.noise_seed=-1", "simulation.noise_seed = -1"),
        ("simulation.noise_seed=1.5", "simulation.noise_seed = 1.5: expected an integer"),
    ],
)
def test_bad_simulation_options_name_the_key(tmp_path, override: str, key: str) -> None:
    with pytest.raises(ConfigError, match=key):
        load_experiment(_write(tmp_path, BASE), (override,))


@pytest.mark.slow
def test_the_cli_exits_2_on_a_bad_condition(tmp_path) -> None:
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "robustarm",
            "run",
            str(_write(tmp_path, BASE)),
            "--out",
            str(tmp_path / "run"),
            "--set",
            "actuators.torque_limit=[-1, 1]",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2, out.stderr
    assert "actuators.torque_limit" in out.stderr


@pytest.mark.slow
def test_seed_noisy_runs_under_its_limits() -> None:
    config = load_experiment(bundled_experiments()["seed_noisy"], ("simulation.t_final=0.5",))
    experiment, result = run_experiment(config)
    assert not result.diverged
    assert np.all(np.abs(result.tau) <= [1500, 800])
    assert result.signals["saturated"][:50].all()  # the seed's start asks for far more
    assert np.abs(result.signals["tau_command"]).max() > 5000
    assert experiment.plant.payload_change is not None
    assert experiment.options.sensors.seed == config.simulation.noise_seed
