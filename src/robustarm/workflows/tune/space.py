"""What a tuning file tunes: the ``[[parameters]]`` types and how a trial's values become
experiment overrides (the campaign's dotted keys, applied as ``--set`` does).

``float`` / ``int`` : any experiment field at ``target`` (``controller.rho.rate``,
``controller.epsilon``, ``controller.rho.leakage``, ``simulation.dt_control``...), in
``[low, high]``, ``log = true`` for a log-uniform prior; ``per_joint = true`` tunes one value a
joint and writes the list (``controller.Kp = [v_1, ..., v_n]``).

``categorical`` : one of ``choices`` at ``target`` (``controller.vdot_source``).

``natural`` : the PD gains by their natural frequency ω_n [rad/s] and damping ζ of each
joint's error dynamics q̃̈ + K_D q̃̇ + K_P q̃ = 0, K_P = ω_n², K_D = 2ζω_n (written to ``kp`` and
``kd``, by default ``controller.Kp`` and ``controller.Kd``); ω_n log-uniform.

``lyapunov_weight`` : the robust law's P of eq. 3.24 as P = diag(w_1..w_n, 1..1): w_i weighs
joint i's position error against its velocity error. For one joint, Q's z = q_12 q̃ + q_22 q̃̇
puts the sliding surface's decay rate at λ = w K_D / (w + K_P): with P = I (w = 1) and the
seed's K_P = 49, K_D = 15 that is 0.30 s⁻¹; large w pushes it towards K_D. w log-uniform.

A parameter's ``name`` (default: the last part of its target, ``omega_n``/``zeta`` or ``P_w``)
names its Optuna parameters, with ``[i]`` (1-based joint) for per-joint ones.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

from robustarm.config import ConfigError

Override = tuple[str, Any]  # (dotted key, TOML value)


class Suggest(Protocol):
    """What a parameter asks of an Optuna trial (a subset of ``optuna.Trial``)."""

    def suggest_float(self, name: str, low: float, high: float, *, log: bool = False) -> float: ...

    def suggest_int(self, name: str, low: int, high: int, *, log: bool = False) -> int: ...

    def suggest_categorical(self, name: str, choices: Sequence[Any]) -> Any: ...


def _names(stem: str, per_joint: bool, n: int) -> list[str]:
    return [f"{stem}[{i + 1}]" for i in range(n)] if per_joint else [stem]


def _range(low: float, high: float, log: bool, what: str) -> None:
    if not (math.isfinite(low) and math.isfinite(high)) or not low < high:
        raise ConfigError(f"{what}: expected finite low < high, got [{low!r}, {high!r}]")
    if log and low <= 0:
        raise ConfigError(f"{what}: a log range needs low > 0, got {low!r}")


def lookup(table: dict[str, Any], key: str) -> Any:
    """The raw value at the dotted ``key`` of an experiment table, or None where absent."""
    node: Any = table
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node


def _value_at(table: dict[str, Any], key: str) -> float | None:
    value = lookup(table, key)
    if value is None:
        value = schema_default(table, key)
    return float(value) if _numbers(value) else None


def schema_default(table: dict[str, Any], key: str) -> float | None:
    """The number the experiment means at ``key`` where its file does not set it (the
    schema's default: rho.leakage = 0), read as the campaign reads a nominal value."""
    from robustarm.config import ExperimentConfig, parse_experiment
    from robustarm.workflows.campaign.sampling import nominal

    try:
        config: ExperimentConfig = parse_experiment(table)
    except ConfigError:
        return None
    return nominal(config, key)


def _diagonal(value: Any, n: int) -> list[float] | None:
    """A gain's diagonal: (n,) as given, or the diagonal of a diagonal (n, n) matrix."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        return [float(value)] * n
    if not isinstance(value, list) or len(value) != n:
        return None
    if all(isinstance(v, int | float) for v in value):
        return [float(v) for v in value]
    if all(isinstance(row, list) and len(row) == n for row in value):
        off = any(value[i][j] != 0 for i in range(n) for j in range(n) if i != j)
        return None if off else [float(value[i][i]) for i in range(n)]
    return None


def _numbers(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


@dataclass(frozen=True)
class FloatParameter:
    """default : the value the experiment means where it does not set ``target`` (the start's
    value then; e.g. rho_max: no bound, so the high end of its range). times : another dotted
    key; the value written is the tuned value times that key's value in the design (a tuned
    parameter listed before this one) or the base: ``target = "controller.rho.rho_max"``,
    ``times = "controller.epsilon"`` tunes ρ_max/ε, the largest gain of the boundary layer.
    shared : one value for every joint, written as the list [v, …, v] (a 7-joint law's gains
    tuned as one number: a small space for a small budget)."""

    type: Literal["float"]
    target: str
    low: float
    high: float
    log: bool = False
    per_joint: bool = False
    name: str = ""
    default: float | None = None
    times: str = ""
    shared: bool = False

    def __post_init__(self) -> None:
        _range(self.low, self.high, self.log, f"parameter {self.target}")
        if self.shared and (self.per_joint or self.times):
            raise ConfigError(f"parameter {self.target}: shared (one value for every joint) "
                              "goes with neither per_joint nor times")  # fmt: skip

    def stem(self) -> str:
        return self.name or self.target.rsplit(".", 1)[-1]

    def suggest(self, trial: Suggest, n: int) -> dict[str, Any]:
        return {
            k: trial.suggest_float(k, self.low, self.high, log=self.log)
            for k in _names(self.stem(), self.per_joint, n)
        }

    def overrides(self, params: dict[str, Any], n: int) -> list[Override]:
        values = [params[k] for k in _names(self.stem(), self.per_joint, n)]
        if self.shared:
            return [(self.target, values * n)]
        return [(self.target, values if self.per_joint else values[0])]

    def start(self, table: dict[str, Any], n: int) -> dict[str, Any] | None:
        value = lookup(table, self.target)
        if self.shared:
            entries = _diagonal(value, n) if value is not None else None
            if not entries or not all(_numbers(v) and v == entries[0] for v in entries):
                return None  # the start's joints differ: it is no point of this space
            return {self.stem(): float(entries[0])}
        if value is None and not self.per_joint:
            value = schema_default(table, self.target)
        value = self.default if value is None else value
        values = _diagonal(value, n) if self.per_joint else ([value] if _numbers(value) else None)
        if values is None or not all(_numbers(v) for v in values):
            return None
        if self.times:
            factor = _value_at(table, self.times)
            if not factor:
                return None
            values = [float(v) / factor for v in values if v is not None]
        return dict(zip(_names(self.stem(), self.per_joint, n), values, strict=True))


@dataclass(frozen=True)
class IntParameter:
    type: Literal["int"]
    target: str
    low: int
    high: int
    log: bool = False
    per_joint: bool = False
    name: str = ""

    def __post_init__(self) -> None:
        _range(self.low, self.high, self.log, f"parameter {self.target}")

    def stem(self) -> str:
        return self.name or self.target.rsplit(".", 1)[-1]

    def suggest(self, trial: Suggest, n: int) -> dict[str, Any]:
        return {
            k: trial.suggest_int(k, self.low, self.high, log=self.log)
            for k in _names(self.stem(), self.per_joint, n)
        }

    def overrides(self, params: dict[str, Any], n: int) -> list[Override]:
        values = [int(params[k]) for k in _names(self.stem(), self.per_joint, n)]
        return [(self.target, values if self.per_joint else values[0])]

    def start(self, table: dict[str, Any], n: int) -> dict[str, Any] | None:
        value = lookup(table, self.target)
        if self.per_joint:
            values = value if isinstance(value, list) and len(value) == n else None
        else:
            values = [value] if isinstance(value, int) and not isinstance(value, bool) else None
        if values is None or not all(isinstance(v, int) for v in values):
            return None
        return dict(zip(_names(self.stem(), self.per_joint, n), values, strict=True))


@dataclass(frozen=True)
class CategoricalParameter:
    type: Literal["categorical"]
    target: str
    choices: tuple[str, ...] | tuple[float, ...]
    name: str = ""

    def __post_init__(self) -> None:
        if len(self.choices) < 2:
            raise ConfigError(f"parameter {self.target}: expected at least two choices")

    def stem(self) -> str:
        return self.name or self.target.rsplit(".", 1)[-1]

    def suggest(self, trial: Suggest, n: int) -> dict[str, Any]:
        return {self.stem(): trial.suggest_categorical(self.stem(), list(self.choices))}

    def overrides(self, params: dict[str, Any], n: int) -> list[Override]:
        return [(self.target, params[self.stem()])]

    def start(self, table: dict[str, Any], n: int) -> dict[str, Any] | None:
        value = lookup(table, self.target)
        return {self.stem(): value} if value in self.choices else None


@dataclass(frozen=True)
class NaturalParameter:
    """K_P = ω_n², K_D = 2ζω_n per joint (one ω_n, ζ for all where per_joint = false)."""

    type: Literal["natural"]
    omega_n: tuple[float, float]
    zeta: tuple[float, float]
    per_joint: bool = True
    kp: str = "controller.Kp"
    kd: str = "controller.Kd"
    name: str = ""

    def __post_init__(self) -> None:
        for key in ("omega_n", "zeta"):
            pair = getattr(self, key)
            if len(pair) != 2:
                raise ConfigError(f"parameter natural.{key}: expected [low, high]")
            _range(pair[0], pair[1], True, f"parameter natural.{key}")

    def _stems(self) -> tuple[str, str]:
        prefix = f"{self.name}." if self.name else ""
        return f"{prefix}omega_n", f"{prefix}zeta"

    def stem(self) -> str:
        return self.name or "natural"

    def suggest(self, trial: Suggest, n: int) -> dict[str, Any]:
        w, z = self._stems()
        out = {}
        for kw, kz in zip(_names(w, self.per_joint, n), _names(z, self.per_joint, n), strict=True):
            out[kw] = trial.suggest_float(kw, *self.omega_n, log=True)
            out[kz] = trial.suggest_float(kz, *self.zeta, log=True)
        return out

    def overrides(self, params: dict[str, Any], n: int) -> list[Override]:
        w, z = self._stems()
        omegas = [params[k] for k in _names(w, self.per_joint, n)]
        zetas = [params[k] for k in _names(z, self.per_joint, n)]
        if not self.per_joint:
            omegas, zetas = omegas * n, zetas * n
        kp = [om**2 for om in omegas]
        kd = [2 * ze * om for om, ze in zip(omegas, zetas, strict=True)]
        return [(self.kp, kp), (self.kd, kd)]

    def start(self, table: dict[str, Any], n: int) -> dict[str, Any] | None:
        kp = _diagonal(lookup(table, self.kp), n)
        kd = _diagonal(lookup(table, self.kd), n)
        if kp is None or kd is None or min(kp) <= 0:
            return None
        if not self.per_joint and (len(set(kp)) > 1 or len(set(kd)) > 1):
            return None
        w, z = self._stems()
        out: dict[str, Any] = {}
        for i, (p, d) in enumerate(zip(kp, kd, strict=True)):
            if self.per_joint or i == 0:
                om = math.sqrt(p)
                suffix = f"[{i + 1}]" if self.per_joint else ""
                out[w + suffix], out[z + suffix] = om, d / (2 * om)
        return out


@dataclass(frozen=True)
class LyapunovWeightParameter:
    """P = diag(w_1..w_n, 1..1) of eq. 3.24 (one w for all joints where per_joint = false)."""

    type: Literal["lyapunov_weight"]
    low: float
    high: float
    per_joint: bool = True
    target: str = "controller.P"
    name: str = ""

    def __post_init__(self) -> None:
        _range(self.low, self.high, True, "parameter lyapunov_weight")

    def stem(self) -> str:
        return self.name or "P_w"

    def suggest(self, trial: Suggest, n: int) -> dict[str, Any]:
        return {
            k: trial.suggest_float(k, self.low, self.high, log=True)
            for k in _names(self.stem(), self.per_joint, n)
        }

    def overrides(self, params: dict[str, Any], n: int) -> list[Override]:
        weights = [params[k] for k in _names(self.stem(), self.per_joint, n)]
        if not self.per_joint:
            weights = weights * n
        diagonal = [*weights, *([1.0] * n)]
        P = [[diagonal[i] if i == j else 0.0 for j in range(2 * n)] for i in range(2 * n)]
        return [(self.target, P)]

    def start(self, table: dict[str, Any], n: int) -> dict[str, Any] | None:
        value = lookup(table, self.target)
        diagonal = [1.0] * (2 * n) if value is None else _diagonal(value, 2 * n)
        if diagonal is None or any(d != 1.0 for d in diagonal[n:]):
            return None
        names = _names(self.stem(), self.per_joint, n)
        if not self.per_joint and len(set(diagonal[:n])) > 1:
            return None
        return dict(zip(names, diagonal[: len(names)], strict=True))


Parameter = (
    FloatParameter
    | IntParameter
    | CategoricalParameter
    | NaturalParameter
    | LyapunovWeightParameter
)


class _Fixed:
    """A stand-in trial that answers every suggestion with one end of its range."""

    def __init__(self, end: int) -> None:
        self.end = end

    def suggest_float(self, name: str, low: float, high: float, *, log: bool = False) -> float:
        return (low, high)[self.end]

    def suggest_int(self, name: str, low: int, high: int, *, log: bool = False) -> int:
        return (low, high)[self.end]

    def suggest_categorical(self, name: str, choices: Sequence[Any]) -> Any:
        return choices[self.end and -1]


def suggest_all(parameters: Sequence[Parameter], trial: Suggest, n: int) -> dict[str, Any]:
    """Every parameter's values for this trial (name → value)."""
    out: dict[str, Any] = {}
    for p in parameters:
        out |= p.suggest(trial, n)
    return out


def overrides(
    parameters: Sequence[Parameter],
    params: dict[str, Any],
    n: int,
    base: dict[str, Any] | None = None,
) -> list[Override]:
    """The experiment overrides a design ``params`` (name → value) stands for; ``base`` : the
    base experiment's table, where a ``times`` key not tuned before is read."""
    out: list[Override] = []
    for p in parameters:
        pairs = p.overrides(params, n)
        if isinstance(p, FloatParameter) and p.times:
            factor = dict(out).get(p.times)
            if factor is None and base is not None:
                factor = _value_at(base, p.times)
            if not _numbers(factor):
                raise ConfigError(
                    f"parameter {p.target}: times = {p.times!r} is not a number in the design "
                    "(a float parameter listed before this one) or the base experiment"
                )
            pairs = [(k, [x * factor for x in v] if isinstance(v, list) else v * factor)
                     for k, v in pairs]  # fmt: skip
        out += pairs
    return out


def ends(parameters: Sequence[Parameter], n: int) -> list[dict[str, Any]]:
    """The designs with every parameter at its low end, and at its high end (checked to build
    when the file is read)."""
    return [suggest_all(parameters, _Fixed(end), n) for end in (0, 1)]


def start(parameters: Sequence[Parameter], table: dict[str, Any], n: int) -> dict[str, Any] | None:
    """The starting design's values of every parameter (read from the base experiment), or
    None where one is not expressible in its parametrisation."""
    out: dict[str, Any] = {}
    for p in parameters:
        values = p.start(table, n)
        if values is None:
            return None
        out |= values
    return out


def within(parameters: Sequence[Parameter], params: dict[str, Any], n: int) -> bool:
    """Whether a design lies inside every range (the start is enqueued as a trial only then;
    a categorical value is a choice already, or :func:`start` gave None)."""
    for p in parameters:
        if isinstance(p, CategoricalParameter):
            continue
        low, high = p.suggest(_Fixed(0), n), p.suggest(_Fixed(1), n)
        if not all(low[k] <= params[k] <= high[k] for k in low):
            return False
    return True
