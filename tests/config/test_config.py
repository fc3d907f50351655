"""Experiment files: validation with clear messages, overrides, and the resolved round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robustarm.config import (
    AdaptiveRhoConfig,
    ConfigError,
    dump_experiment,
    load_experiment,
)
from robustarm.config.builders import build
from robustarm.control import RobustInverseDynamics
from robustarm.experiments import FIGURES, bundled_experiments

GOOD = """
name = "t"
[model.params]
a1 = 0.5
[trajectory]
type = "raised_cosine"
start = ["pi/4", "pi/2"]
amplitude = [0.5, 0.25]
omega = ["pi/2", "pi"]
[controller]
type = "robust"
Kp = [49, 68]
Kd = [15, 28]
[controller.rho]
type = "adaptive"
rate = 1000
[simulation]
t_final = 0.5
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "exp.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_good_file_builds(tmp_path) -> None:
    config = load_experiment(_write(tmp_path, GOOD))
    assert isinstance(config.controller.rho, AdaptiveRhoConfig)  # type: ignore[union-attr]
    experiment = build(config)
    assert isinstance(experiment.controller, RobustInverseDynamics)
    assert experiment.model.params.a1 == 0.5  # type: ignore[attr-defined]
    assert experiment.plant.model.params.a1 == 1.0  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", sorted(bundled_experiments()))
def test_bundled_experiments_round_trip(name: str, tmp_path) -> None:
    config = load_experiment(bundled_experiments()[name])
    build(config)
    again = load_experiment(_write(tmp_path, dump_experiment(config)))
    assert again == config


def test_every_figure_names_a_bundled_experiment() -> None:
    assert {e for f in FIGURES.values() for e in f.experiments} <= set(bundled_experiments())


def test_overrides(tmp_path) -> None:
    path = _write(tmp_path, GOOD)
    config = load_experiment(
        path,
        (
            "controller.rho.rate=15",
            "model.com=midpoint",
            "controller.Kp=[4, 9]",
            "simulation.q0=[0.1, 0.2]",
        ),
    )
    assert config.controller.rho.rate == 15  # type: ignore[union-attr]
    assert config.model.com == "midpoint"
    experiment = build(config)
    np.testing.assert_array_equal(np.diag(experiment.controller.Kp), [4, 9])  # type: ignore
    # midpoint: l̂_i = â_i / 2 with â1 = 0.5 and â2 = a2 = 1.
    assert experiment.model.params.l1 == 0.25  # type: ignore[attr-defined]
    assert experiment.model.params.l2 == 0.5  # type: ignore[attr-defined]


BAD = [
    # (change to the good file, words the message must contain)
    ('[simulation]\nt_final = 0.5\ncolour = "red"', ["simulation.colour", "unknown key"]),
    ('[simulation]\nt_final = "soon"', ["simulation.t_final", "'soon'", "expected a number"]),
    ("[simulation]\ndt_control = -0.001", ["dt_control", "-0.001", "positive"]),
    ("[simulation]\nsubsteps = 1.5", ["simulation.substeps", "1.5", "integer"]),
    (
        '[controller]\ntype = "robust"\nKp = [49, -68]\nKd = [15, 28]\n'
        '[controller.rho]\ntype = "fixed"\nvalue = 1',
        ["Kp", "positive definite"],
    ),
    (
        '[controller]\ntype = "robust"\nKp = [49, 68]\nKd = [[15, 1], [0, 28]]\n'
        '[controller.rho]\ntype = "fixed"\nvalue = 1',
        ["Kd", "symmetric"],
    ),
    (
        '[controller]\ntype = "pid"\nKp = [1, 1]\nKd = [1, 1]',
        ["controller.type", "'pid'", "computed_torque"],
    ),
    ("[model.params]\na3 = 1.0", ["model.params.a3", "unknown parameter"]),
    ('[model]\ncom = "tip"', ["model.com", "'tip'", "midpoint"]),
    ('[trajectory]\ntype = "hold"\nposition = [1, 2, 3]', ["trajectory", "3 joints"]),
    ("[simulation]\nq0 = [0, \"__import__('os')\"]", ["simulation.q0[1]", "expected a number"]),
    ('[controller.rho]\ntype = "adaptive"\nrate = -5', ["rate", "-5"]),
]


def _replace_section(text: str, change: str) -> str:
    """Swap a section of GOOD (and its subsections) for ``change``, which starts with its header."""
    name = change.split("\n", 1)[0].strip("[]")
    sections = text.split("\n[")
    kept = [s for s in sections if not (s.startswith(name + "]") or s.startswith(name + "."))]
    return "\n[".join(kept) + "\n" + change + "\n"


@pytest.mark.parametrize(("change", "words"), BAD)
def test_bad_files_name_the_problem(tmp_path, change: str, words: list[str]) -> None:
    text = _replace_section(GOOD, change) if change.startswith("[") else GOOD + change
    with pytest.raises(ConfigError) as info:
        build(load_experiment(_write(tmp_path, text)))
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_unreadable_and_invalid_toml(tmp_path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        load_experiment(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_experiment(_write(tmp_path, "this is = = not toml"))
    with pytest.raises(ConfigError, match="trajectory is missing"):
        load_experiment(_write(tmp_path, '[controller]\ntype = "computed_torque"\nKp=[1]\nKd=[1]'))
    with pytest.raises(ConfigError, match="KEY=VALUE"):
        load_experiment(_write(tmp_path, GOOD), ("controller.rho.rate",))


def test_pd_plus_defaults_are_the_seeds_gains(tmp_path) -> None:
    text = GOOD.replace(
        'type = "robust"\nKp = [49, 68]\nKd = [15, 28]\n[controller.rho]\n'
        'type = "adaptive"\nrate = 1000',
        'type = "pd_plus"',
    )
    experiment = build(
        load_experiment(_write(tmp_path, text), ("plant.payload=1.0", "model.payload=0.5"))
    )
    from robustarm.control import NonlinearDerivativeGain, NonlinearProportionalGain, PDPlus

    assert isinstance(experiment.controller, PDPlus)
    assert experiment.controller.Kp == NonlinearProportionalGain()
    assert experiment.controller.Kd == NonlinearDerivativeGain()
    assert experiment.plant.model.params.m_p == 1.0  # type: ignore[attr-defined]
    assert experiment.model.params.m_p == 0.5  # type: ignore[attr-defined]
    with pytest.raises(ConfigError, match=r"model\.payload"):
        build(load_experiment(_write(tmp_path, text), ("model.payload=-1",)))
    with pytest.raises(ConfigError, match=r"plant\.payload"):
        build(load_experiment(_write(tmp_path, text), ("plant.params.m_p=1",)))


@pytest.mark.parametrize(
    ("override", "words"),
    [
        ('name="../evil"', ["name", "'../evil'", "plain name"]),
        ('name="/tmp/abs"', ["name", "plain name"]),
        ("analysis.grid_points=0", ["analysis.grid_points", ">= 1"]),
        ("analysis.error_range=-1", ["analysis.error_range", "positive"]),
        ('trajectory.start=["(-1)**0.5", 1]', ["trajectory.start[0]", "real number"]),
        ("controller.Kp=[1,", ["controller.Kp=[1,", "not valid TOML"]),
        ("controller.Kp=[[1, 2], [3, 4]]", ["Kp = [[1.0, 2.0], [3.0, 4.0]]", "symmetric"]),
    ],
)
def test_names_ranges_and_complex_numbers_are_rejected(tmp_path, override, words) -> None:
    with pytest.raises(ConfigError) as info:
        build(load_experiment(_write(tmp_path, GOOD), (override,)))
    for word in words:
        assert word in str(info.value), str(info.value)


def test_a_file_that_is_not_utf8(tmp_path) -> None:
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(ConfigError, match="not UTF-8"):
        load_experiment(path)


CHAIN = """
name = "chain"
[plant.chain]
gravity = [0.0, -9.81, 0.0]
tip_xyz = [1.0, 0.0, 0.0]
[[plant.chain.joints]]
name = "shoulder"
[[plant.chain.joints.bodies]]
mass = 50.0
com = [0.5, 0.0, 0.0]
inertia = [5.0, 5.0, 10.0]
[[plant.chain.joints]]
name = "elbow"
xyz = [1.0, 0.0, 0.0]
[[plant.chain.joints.bodies]]
mass = 50.0
com = [0.5, 0.0, 0.0]
inertia = [5.0, 5.0, 10.0]
[trajectory]
type = "hold"
position = [0.1, 0.2]
[controller]
type = "computed_torque"
Kp = [49, 68]
Kd = [15, 28]
[simulation]
t_final = 0.1
"""


def test_a_programmatic_chain_in_a_file_is_the_seeds_two_link(tmp_path, rng) -> None:
    from robustarm.models import TwoLinkArm

    experiment = build(load_experiment(_write(tmp_path, CHAIN), ("plant.payload=0.5",)))
    arm = TwoLinkArm().with_payload(0.5)
    q = rng.uniform(-np.pi, np.pi, (10, 2))
    dq = rng.normal(size=(10, 2))
    np.testing.assert_allclose(experiment.plant.model.mass_matrix(q), arm.mass_matrix(q), atol=1e-9)
    np.testing.assert_allclose(experiment.plant.model.gravity(q), arm.gravity(q), atol=1e-9)
    np.testing.assert_allclose(
        experiment.plant.model.coriolis(q, dq), arm.coriolis(q, dq), atol=1e-9
    )
    bad = CHAIN.replace('kind = "revolute"', "").replace('name = "elbow"', 'name = "shoulder"')
    with pytest.raises(ConfigError, match="unique"):
        build(load_experiment(_write(tmp_path, bad)))
