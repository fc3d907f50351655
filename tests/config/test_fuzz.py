"""Generated experiment files and --set values: each is read and built or refused with a
ConfigError, never a traceback of another kind (Hypothesis, a bounded number of examples)."""

from __future__ import annotations

import contextlib
import tomllib
from pathlib import Path

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robustarm.config import ConfigError, load_experiment
from robustarm.config.builders import build

BASE = {
    "name": "fuzz",
    "trajectory": {"type": "raised_cosine", "start": [0.1, 0.2], "amplitude": [0.5, 0.25],
                   "omega": [1.0, 2.0]},
    "controller": {"type": "robust", "Kp": [49.0, 64.0], "Kd": [28.0, 48.0],
                   "rho": {"type": "adaptive", "rate": 15.0}},
    "simulation": {"t_final": 0.01},
}  # fmt: skip
KEYS = [
    "name", "notes", "trajectory.type", "trajectory.start", "trajectory.omega", "controller.type",
    "controller.Kp", "controller.Kd", "controller.epsilon", "controller.rho.type",
    "controller.rho.rate", "controller.rho.rho_max", "controller.P", "simulation.t_final",
    "simulation.dt_control", "simulation.substeps", "simulation.q0", "simulation.noise_seed",
    "simulation.delay_samples", "plant.robot", "plant.payload", "plant.params.a1", "model.com",
    "model.params.m_l1", "sensors.noise_q", "sensors.velocity", "actuators.torque_limit",
    "disturbance.amplitude", "disturbance.omega", "analysis.grid_points", "bogus.key",
]  # fmt: skip
FIXTURE = HealthCheck.function_scoped_fixture  # tmp_path_factory is session-wide: fine
scalars = st.one_of(
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(),
    st.text(max_size=30),
    st.sampled_from(["pi/4", "1e400", "sqrt(-1)", "2**2**2**2**2", "radians(30)", "(", "two_link"]),
)
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=5),
    st.lists(st.lists(scalars, max_size=3), max_size=3),
    st.dictionaries(st.text(max_size=8), scalars, max_size=3),
)


def _set(table: dict, key: str, value: object) -> None:
    *parents, last = key.split(".")
    for part in parents:
        child = table.get(part)
        if not isinstance(child, dict):
            child = table[part] = {}
        table = child
    table[last] = value


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.lists(st.tuples(st.sampled_from(KEYS), values), min_size=1, max_size=4))
def test_generated_files_are_built_or_refused_with_a_config_error(tmp_path_factory, edits) -> None:
    table = tomllib.loads(tomli_w.dumps(BASE))
    for key, value in edits:
        _set(table, key, value)
    try:
        text = tomli_w.dumps(table)
    except (TypeError, ValueError):
        return  # not expressible as TOML (e.g. a NaN key): no file to read
    path = Path(tmp_path_factory.mktemp("fuzz")) / "experiment.toml"
    path.write_text(text, encoding="utf-8")
    with contextlib.suppress(ConfigError):
        build(load_experiment(path))


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(st.sampled_from(KEYS), st.text(max_size=40))
def test_generated_set_overrides_are_applied_or_refused_with_a_config_error(
    tmp_path_factory, key, text
) -> None:
    path = Path(tmp_path_factory.mktemp("fuzz")) / "experiment.toml"
    path.write_text(tomli_w.dumps(BASE), encoding="utf-8")
    with contextlib.suppress(ConfigError):
        build(load_experiment(path, (f"{key}={text}",)))
