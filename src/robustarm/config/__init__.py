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

from typing import TYPE_CHECKING

from robustarm.lazy import lazy_face

if TYPE_CHECKING:
    from robustarm.config.errors import ConfigError
    from robustarm.config.files import (
        NAME_PATTERN,
        apply_override,
        check_experiment,
        check_name,
        dump_experiment,
        load_experiment,
        load_table,
        overridden_text,
        parse_experiment,
        read_overridden,
        read_toml,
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

# Each public name and the module that defines it, loaded on first use: the schema imports the
# controller registry (and with it the laws, NumPy and SciPy), which a command's parser and a
# ConfigError need not wait for.
_HOMES: dict[str, str] = {
    "ConfigError": "robustarm.config.errors",
    "NAME_PATTERN": "robustarm.config.files",
    "apply_override": "robustarm.config.files",
    "check_experiment": "robustarm.config.files",
    "check_name": "robustarm.config.files",
    "dump_experiment": "robustarm.config.files",
    "load_experiment": "robustarm.config.files",
    "load_table": "robustarm.config.files",
    "parse_experiment": "robustarm.config.files",
    "read_toml": "robustarm.config.files",
    "read_overridden": "robustarm.config.files",
    "overridden_text": "robustarm.config.files",
    "to_table": "robustarm.config.files",
    "parse_section": "robustarm.config.reader",
    "AdaptiveRhoConfig": "robustarm.config.schema",
    "AnalysisConfig": "robustarm.config.schema",
    "BodyConfig": "robustarm.config.schema",
    "BoundRhoConfig": "robustarm.config.schema",
    "ChainConfig": "robustarm.config.schema",
    "ChainJointConfig": "robustarm.config.schema",
    "ComputedTorqueConfig": "robustarm.config.schema",
    "ConstantGainConfig": "robustarm.config.schema",
    "ControllerConfig": "robustarm.config.schema",
    "ExperimentConfig": "robustarm.config.schema",
    "FixedRhoConfig": "robustarm.config.schema",
    "FrictionConfig": "robustarm.config.schema",
    "HoldConfig": "robustarm.config.schema",
    "ModelConfig": "robustarm.config.schema",
    "NonlinearKdConfig": "robustarm.config.schema",
    "NonlinearKpConfig": "robustarm.config.schema",
    "PayloadChangeConfig": "robustarm.config.schema",
    "PDGravityConfig": "robustarm.config.schema",
    "PDPlusConfig": "robustarm.config.schema",
    "PlantConfig": "robustarm.config.schema",
    "QuinticConfig": "robustarm.config.schema",
    "RaisedCosineConfig": "robustarm.config.schema",
    "RhoConfig": "robustarm.config.schema",
    "RobustConfig": "robustarm.config.schema",
    "SensorsConfig": "robustarm.config.schema",
    "SimulationConfig": "robustarm.config.schema",
    "SinusoidConfig": "robustarm.config.schema",
    "SlidingModeConfig": "robustarm.config.schema",
    "SlotineLiConfig": "robustarm.config.schema",
    "FourierConfig": "robustarm.config.schema",
    "TrajectoryConfig": "robustarm.config.schema",
    "TreeChangeConfig": "robustarm.config.schema",
}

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
    "overridden_text",
    "parse_experiment",
    "parse_section",
    "read_overridden",
    "read_toml",
    "to_table",
]

lazy_face(__name__, _HOMES)
