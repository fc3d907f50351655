"""Renamed experiment keys keep working, with one line naming the new key."""

from __future__ import annotations

import subprocess
import sys

import pytest

from robustarm.config import ConfigError, load_experiment
from robustarm.experiments import resolve_experiment

NOISY = resolve_experiment("seed_noisy")


def test_old_seed_key_is_read_as_noise_seed_with_a_warning() -> None:
    with pytest.warns(
        FutureWarning, match=r"simulation\.seed is now called simulation\.noise_seed"
    ):
        config = load_experiment(resolve_experiment("seed_adaptive_k1000"), ("simulation.seed=5",))
    assert config.simulation.noise_seed == 5


def test_old_and_new_key_together_are_refused() -> None:
    with pytest.raises(ConfigError, match=r"keep simulation\.noise_seed only"):
        load_experiment(NOISY, ("simulation.seed=5",))  # the file has noise_seed = 1


def test_cli_prints_the_rename_on_one_line(tmp_path) -> None:
    text = NOISY.read_text(encoding="utf-8").replace("noise_seed = 1", "seed = 1")
    path = tmp_path / "old.toml"
    path.write_text(text, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "robustarm", "info", str(path)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if "noise_seed" in line]
    assert lines == [
        "robustarm info: FutureWarning: simulation.seed is now called simulation.noise_seed: "
        "rename it in the file"
    ]
