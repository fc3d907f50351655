"""Typed experiment files: load a TOML file, apply ``--set`` overrides, validate, dump.

The schema is the dataclasses of :mod:`.schema`; :func:`parse_section` reads a TOML table into
them and names the key, the value and what was expected when something is wrong
(:class:`ConfigError`).
Numbers may be written as arithmetic expressions in strings (``"pi/4"``), read by
:func:`robustarm.config.expressions.parse_number`. Objects are built from a validated config in
:mod:`robustarm.config.builders`.

The package's parts: :mod:`.schema` (the dataclasses), :mod:`.reader` (tables into them),
:mod:`.files` (files, overrides, dumps) and :mod:`.errors`.
"""

from __future__ import annotations

from robustarm.config.errors import ConfigError
from robustarm.config.files import (
    NAME_PATTERN,
    apply_override,
    check_experiment,
    check_name,
    dump_experiment,
    load_experiment,
    load_table,
    to_table,
)
from robustarm.config.reader import (
    parse_section,
)
from robustarm.config.schema import (
    AdaptiveRhoConfig,
    AnalysisConfig,
    BodyConfig,
    BoundRhoConfig,
    ChainConfig,
    ChainJointConfig,
    ComputedTorqueConfig,
    ConstantGainConfig,
    ControllerConfig,
    ExperimentConfig,
    FixedRhoConfig,
    FourierConfig,
    FrictionConfig,
    HoldConfig,
    ModelConfig,
    NonlinearKdConfig,
    NonlinearKpConfig,
    PayloadChangeConfig,
    PDGravityConfig,
    PDPlusConfig,
    PlantConfig,
    QuinticConfig,
    RaisedCosineConfig,
    RhoConfig,
    RobustConfig,
    SensorsConfig,
    SimulationConfig,
    SinusoidConfig,
    SlidingModeConfig,
    SlotineLiConfig,
    TrajectoryConfig,
    TreeChangeConfig,
)

__all__ = [
    "NAME_PATTERN",
    "AdaptiveRhoConfig",
    "AnalysisConfig",
    "BodyConfig",
    "BoundRhoConfig",
    "ChainConfig",
    "ChainJointConfig",
    "ComputedTorqueConfig",
    "ConfigError",
    "ConstantGainConfig",
    "ControllerConfig",
    "ExperimentConfig",
    "FixedRhoConfig",
    "FourierConfig",
    "FrictionConfig",
    "HoldConfig",
    "ModelConfig",
    "NonlinearKdConfig",
    "NonlinearKpConfig",
    "PDGravityConfig",
    "PDPlusConfig",
    "PayloadChangeConfig",
    "PlantConfig",
    "QuinticConfig",
    "RaisedCosineConfig",
    "RhoConfig",
    "RobustConfig",
    "SensorsConfig",
    "SimulationConfig",
    "SinusoidConfig",
    "SlidingModeConfig",
    "SlotineLiConfig",
    "TrajectoryConfig",
    "TreeChangeConfig",
    "apply_override",
    "check_experiment",
    "check_name",
    "dump_experiment",
    "load_experiment",
    "load_table",
    "parse_section",
    "to_table",
]
