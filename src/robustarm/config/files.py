"""Experiment files: load a TOML file, apply ``--set`` overrides, validate, dump."""

from __future__ import annotations

import dataclasses
import re
import tomllib
import typing
import warnings
from pathlib import Path
from typing import Any

import tomli_w

from robustarm.config.errors import ConfigError, shown
from robustarm.config.reader import parse_section
from robustarm.config.schema import ExperimentConfig
from robustarm.resources import InputError, read_text


def apply_override(table: dict[str, Any], assignment: str) -> None:
    """Apply one ``--set key.path=value`` to a raw TOML table, in place.

    The value is read as a TOML value (``15``, ``[49, 68]``, ``"midpoint"``); text that is not
    valid TOML is taken as a string, so ``--set model.com=midpoint`` works unquoted.
    """
    key, sep, text = assignment.partition("=")
    key = key.strip()
    if not sep or not key or any(not part for part in key.split(".")):
        raise ConfigError(f"--set {assignment!r}: expected KEY=VALUE, e.g. controller.rho.rate=15")
    try:
        value = tomllib.loads(f"v = {text.strip()}")["v"]
    except RecursionError:
        raise ConfigError(f"--set {key}: the value is nested too deeply to be one") from None
    except tomllib.TOMLDecodeError as exc:
        # Plain words are strings (--set model.com=midpoint); text that starts like a TOML
        # array, table or quoted string but does not parse is a typo to report, not a string.
        if text.strip()[:1] in ("[", "{", '"', "'"):
            raise ConfigError(
                f"--set {assignment!r}: the value is not valid TOML ({exc}); expected e.g. "
                '[49, 68] or {type = "fixed", value = 16.0}'
            ) from None
        value = text.strip()
    parts = key.split(".")
    node: Any = table
    for i, part in enumerate(parts[:-1]):
        if isinstance(node, list):
            # An entry of an array of tables by its index (model.changes.0.value): what a
            # campaign or tuning file samples in a list such as a tree's changes.
            node = node[_index(node, part, key, parts[:i])]
            if not isinstance(node, dict):
                raise ConfigError(f"--set {key}: {'.'.join(parts[: i + 1])} is not a table")
            continue
        rest = ".".join(parts[i:])
        if rest in node:
            # A key written quoted with dots in it, as a campaign's grid axes are
            # ("controller.rho.rate" = [15, 100]): --set grid.controller.rho.rate=... replaces it.
            node[rest] = value
            return
        child = node.setdefault(part, {})
        if not isinstance(child, dict | list):
            raise ConfigError(f"--set {key}: {'.'.join(parts[: i + 1])} is not a table")
        node = child
    if isinstance(node, list):
        node[_index(node, parts[-1], key, parts[:-1])] = value
        return
    node[parts[-1]] = value


def _index(items: list[Any], part: str, key: str, above: list[str]) -> int:
    """The index ``part`` names in the array ``items`` (at ``above``), or ConfigError."""
    if not part.isdigit() or int(part) >= len(items):
        raise ConfigError(
            f"--set {key}: {'.'.join(above)} is an array of {len(items)} entries; expected an "
            f"index 0 to {len(items) - 1} after it, got {part!r}"
        )
    return int(part)


# Names become folder names (run folders inside --out), so they are plain file names.
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,99}")


def check_name(key: str, name: str) -> None:
    """Raise ConfigError unless ``name`` is a plain file name (no path separators, no '..')."""
    if not NAME_PATTERN.fullmatch(name) or ".." in name:
        raise ConfigError(
            f"{key} = {shown(name)}: expected a plain name of letters, digits, '_', '-' and '.' "
            "(it names a folder), starting with a letter or digit"
        )


def check_experiment(config: ExperimentConfig) -> None:
    """The checks that span fields of an experiment (types are checked while parsing)."""
    check_name("name", config.name)
    sim = config.simulation
    if sim.delay_samples not in (0, 1):
        raise ConfigError(f"simulation.delay_samples = {sim.delay_samples!r}: expected 0 or 1")
    if sim.noise_seed < 0:
        raise ConfigError(f"simulation.noise_seed = {sim.noise_seed!r}: expected an integer >= 0")
    a = config.analysis
    if a.grid_points < 1:
        raise ConfigError(f"analysis.grid_points = {a.grid_points}: expected an integer >= 1")
    for key in ("error_range", "error_rate_range", "velocity_range"):
        if not getattr(a, key) > 0:
            raise ConfigError(f"analysis.{key} = {getattr(a, key)!r}: expected a positive range")


# Keys renamed so that each name has one meaning (old key -> new key, both "section.field").
RENAMED = {"simulation.seed": "simulation.noise_seed"}  # "seed" is also the thesis


def rename_old_keys(table: dict[str, Any]) -> None:
    """Move each renamed key of ``table`` to its new name, with a one-line FutureWarning."""
    for old, new in RENAMED.items():
        section, key = old.split(".")
        fields = table.get(section)
        if not isinstance(fields, dict) or key not in fields:
            continue
        new_key = new.split(".")[1]
        if new_key in fields:
            raise ConfigError(f"{old} and {new} are the same setting: keep {new} only")
        fields[new_key] = fields.pop(key)
        warnings.warn(f"{old} is now called {new}: rename it in the file", FutureWarning, 2)


def parse_experiment(table: dict[str, Any]) -> ExperimentConfig:
    """An experiment's raw table (renamed keys moved first) read into its config."""
    rename_old_keys(table)
    config: ExperimentConfig = parse_section(ExperimentConfig, table)
    return config


def read_toml(path: str | Path, what: str) -> tuple[str, dict[str, Any]]:
    """The text and table of a TOML file the user gave (``what``: "experiment file", "campaign
    file", ...), or a ConfigError that names the file and what was expected."""
    path = Path(path)
    try:
        text = read_text(path, what=f"the {what}")  # a regular file, size-bounded, UTF-8
    except InputError as exc:
        raise ConfigError(str(exc)) from None
    if not text.strip():
        raise ConfigError(f"{path}: empty (expected a TOML {what})")
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML ({exc})") from None
    except RecursionError:  # arrays or tables nested hundreds deep
        raise ConfigError(
            f"{path}: nested too deeply for a TOML {what} (arrays or tables within each other "
            "hundreds of levels deep)"
        ) from None


def overridden_text(text: str, overrides: tuple[str, ...]) -> str:
    """A file's text with the ``--set`` assignments made on it appended as comments, so that
    the copy an output folder keeps says how it was made."""
    if not overrides:
        return text
    return (
        text
        + "\n# Overridden on the command line:\n"
        + "".join(f"# --set {assignment}\n" for assignment in overrides)
    )


def read_overridden(path: str | Path, what: str, overrides: tuple[str, ...] = ()
                    ) -> tuple[str, dict[str, Any]]:  # fmt: skip
    """:func:`read_toml` with ``KEY=VALUE`` assignments applied to the table (as ``--set``
    does) and recorded in the text (:func:`overridden_text`)."""
    text, table = read_toml(path, what)
    for assignment in overrides:
        apply_override(table, assignment)
    return overridden_text(text, overrides), table


def load_table(path: str | Path) -> dict[str, Any]:
    """The raw TOML table of an experiment file, with a clear error if unreadable."""
    return read_toml(path, "experiment file")[1]


def load_experiment(path: str | Path, overrides: tuple[str, ...] = ()) -> ExperimentConfig:
    """Load, override and validate an experiment file."""
    table = load_table(path)
    for assignment in overrides:
        apply_override(table, assignment)
    config = parse_experiment(table)
    check_experiment(config)
    # A file named in a file is relative to that file, as an include would be.
    urdf = config.plant.urdf
    if urdf is not None and not Path(urdf).is_absolute():
        resolved = str((Path(path).parent / urdf).resolve())
        config = dataclasses.replace(config, plant=dataclasses.replace(config.plant, urdf=resolved))
    file = config.model.file
    if file is not None and not Path(file).is_absolute():
        resolved = str((Path(path).parent / file).resolve())
        config = dataclasses.replace(config, model=dataclasses.replace(config.model, file=resolved))
    return config


def to_table(config: Any) -> dict[str, Any]:
    """The resolved config as a TOML-ready table (defaults filled in, ``None`` left out)."""

    def convert(value: Any) -> Any:
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            return {
                f.name: convert(getattr(value, f.name))
                for f in dataclasses.fields(value)
                if getattr(value, f.name) is not None
            }
        if isinstance(value, tuple | list):
            return [convert(v) for v in value]
        if isinstance(value, dict):
            return {k: convert(v) for k, v in value.items()}
        return value

    return typing.cast(dict[str, Any], convert(config))


def dump_experiment(config: ExperimentConfig) -> str:
    """The resolved experiment as TOML text; :func:`load_experiment` reads it back."""
    return tomli_w.dumps(to_table(config))
