"""The conformance suite on every registered controller (robustarm.config.controllers): each
example table is read back from a file, built, and run on the seed's two-link arm, and must give
(n,) finite torques, the same ones twice, a frozen state that replays the run from any sample,
logged signals of fixed shape, and read no privileged signal it did not declare."""

from __future__ import annotations

import dataclasses
import tomllib
import typing

import numpy as np
import pytest
import tomli_w

from robustarm.config import ConfigError, ExperimentConfig, load_experiment, parse_section
from robustarm.config.builders import build, build_controller
from robustarm.config.controllers import CONTROLLERS, ControllerConfig
from robustarm.config.files import to_table
from robustarm.control import logged_signals
from robustarm.experiments import bundled_experiments
from robustarm.models import TwoLinkArm
from robustarm.plant import Plant
from robustarm.trajectories import seed_reference

PLANT = Plant(TwoLinkArm())
MODEL = TwoLinkArm().replace(a1=0.5, a2=0.7)  # the wrong model of §3.2.2
EXAMPLES = {
    f"{name}/{i}": example
    for name, entry in CONTROLLERS.items()
    for i, example in enumerate(entry.examples)
}
STEPS = 8


def _controller(key: str):
    return CONTROLLERS[EXAMPLES[key].type].build(EXAMPLES[key], MODEL)


def _drive(controller, steps: int = STEPS, start=None):
    """Run the controller on the plant (explicit Euler, T_s = 1 ms): torques and states."""
    ref_fn = seed_reference()
    if start is None:
        k0, q, dq = 0, np.array([0.1, 0.2]), np.array([0.0, -0.3])
        state = controller.init(q, dq, ref_fn(0.0))
    else:
        k0, q, dq, state = start
    taus, states, points = [], [], []
    for k in range(k0, steps):
        t = k * 1e-3
        points.append((k, q, dq, state))
        oracle = (
            (lambda tau, q=q, dq=dq: PLANT.acceleration(q, dq, tau))
            if controller.needs_plant_acceleration
            else None
        )
        tau, state = controller(t, q, dq, ref_fn(t), state, plant_acceleration=oracle)
        taus.append(tau)
        states.append(state)
        q, dq = q + 1e-3 * dq, dq + 1e-3 * PLANT.acceleration(q, dq, tau)
    return taus, states, points


def test_the_registry_holds_the_seven_controllers_and_is_the_schema() -> None:
    assert set(CONTROLLERS) >= {
        "computed_torque", "robust", "pd_plus", "pd_gravity", "sliding_mode", "slotine_li",
        "pid_gravity",
    }  # fmt: skip
    hints = typing.get_type_hints(ExperimentConfig)
    assert typing.get_args(hints["controller"]) == typing.get_args(ControllerConfig)
    assert typing.get_args(ControllerConfig) == tuple(e.table for e in CONTROLLERS.values())


@pytest.mark.parametrize("key", EXAMPLES)
def test_the_table_reads_back_from_a_file(key: str) -> None:
    """What a run folder's config.toml writes, the reader reads back as the same table."""
    text = tomli_w.dumps({"controller": to_table(EXAMPLES[key])})
    table = tomllib.loads(text)["controller"]
    read = parse_section(ExperimentConfig, {"trajectory": _TRAJECTORY, "controller": table})
    assert read.controller == EXAMPLES[key]


_TRAJECTORY = {"type": "hold", "position": [0.0, 0.0]}


@pytest.mark.parametrize("key", EXAMPLES)
def test_shapes_determinism_and_state(key: str) -> None:
    controller = _controller(key)
    taus, states, _ = _drive(controller)
    taus2, states2, _ = _drive(_controller(key))
    shapes = {k: np.shape(v) for k, v in logged_signals(states[0]).items()}
    for tau, tau2 in zip(taus, taus2, strict=True):
        assert tau.shape == (2,) and np.all(np.isfinite(tau))
        np.testing.assert_array_equal(tau, tau2)
    for a, b in zip(states, states2, strict=True):
        assert {k: np.shape(v) for k, v in logged_signals(a).items()} == shapes
        for name, value in logged_signals(a).items():
            assert np.all(np.isfinite(value)), name
            np.testing.assert_array_equal(value, logged_signals(b)[name])
    # The state is an immutable value: a frozen dataclass.
    assert dataclasses.is_dataclass(states[-1])
    with pytest.raises(dataclasses.FrozenInstanceError):
        states[-1].__setattr__(dataclasses.fields(states[-1])[0].name, 0)


@pytest.mark.parametrize("key", EXAMPLES)
def test_the_state_replays_the_run(key: str) -> None:
    """Started again at sample k from the state it had there, a fresh controller gives the same
    torques: the state holds all the law's memory and the law object holds none."""
    taus, _, points = _drive(_controller(key))
    k = STEPS // 2
    rest, _, _ = _drive(_controller(key), start=points[k])
    for tau, again in zip(taus[k:], rest, strict=True):
        np.testing.assert_array_equal(tau, again)


@pytest.mark.parametrize("key", EXAMPLES)
def test_no_undeclared_privileged_signal(key: str) -> None:
    """A law that does not declare needs_plant_acceleration computes the same torque whether the
    oracle is passed or not; one that declares it refuses to run without it."""
    controller = _controller(key)
    ref = seed_reference()(0.0)
    q, dq = np.array([0.1, 0.2]), np.array([0.0, -0.3])
    state = controller.init(q, dq, ref)
    oracle = lambda tau: PLANT.acceleration(q, dq, tau)  # noqa: E731
    if controller.needs_plant_acceleration:
        with pytest.raises(ValueError, match="plant_acceleration"):
            controller(0.0, q, dq, ref, state)
    else:
        with_oracle, _ = controller(0.0, q, dq, ref, state, plant_acceleration=oracle)
        without, _ = controller(0.0, q, dq, ref, state)
        np.testing.assert_array_equal(with_oracle, without)


def test_an_unknown_controller_type_is_an_error_naming_the_known_ones(tmp_path) -> None:
    @dataclasses.dataclass(frozen=True)
    class Unregistered:
        type: str = "pid2"

    config = load_experiment(bundled_experiments()["seed_ct_uncertain"])
    odd = dataclasses.replace(config, controller=Unregistered())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="'pid2'") as error:
        build_controller(odd, MODEL)
    assert all(repr(name) in str(error.value) for name in CONTROLLERS)
    with pytest.raises(ConfigError, match=r"^controller: type = 'pid2'"):
        build(odd)
    # In a file, the reader says the same before anything is built.
    path = tmp_path / "x.toml"
    text = bundled_experiments()["seed_ct_uncertain"].read_text(encoding="utf-8")
    path.write_text(text.replace('type = "computed_torque"', 'type = "pid2"'), encoding="utf-8")
    with pytest.raises(ConfigError, match=r"controller\.type = 'pid2'") as error:
        load_experiment(path)
    assert all(repr(name) in str(error.value) for name in CONTROLLERS)
