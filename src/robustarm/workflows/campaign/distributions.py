"""The distributions a campaign samples plant parameters from: uniform, normal, relative ±x %.

Every distribution maps one uniform variate u ∈ [0, 1) to a value (inverse-CDF sampling), so a
run draws exactly one number per distribution whatever its kind. Two consequences a user can
rely on: adding a distribution leaves the others' draws unchanged, and sweeping a scale
(``percent``, ``std``, ``high``) on the grid moves the *same* draws outwards — the plants at
±10 % and at ±30 % are the same plants, scaled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, Literal

from scipy.special import ndtr, ndtri

from robustarm.config import ConfigError

# u = 0 would map a normal to −∞; keep u inside the open interval (a 2⁻⁵³ event otherwise).
_U_MARGIN = 1e-15


@dataclass(frozen=True)
class UniformDistribution:
    """value = low + (high − low) · u, in the target's units (e.g. a payload range [kg])."""

    type: Literal["uniform"]
    target: str  # the dotted key sampled, e.g. "plant.params.a1" or "plant.payload"
    low: float  # in the target's unit
    high: float  # in the target's unit
    name: str = ""  # grid keys distributions.NAME.FIELD set FIELD of each so named

    needs_nominal: ClassVar[bool] = False

    def __post_init__(self) -> None:
        _check_target(self.target)
        if self.high < self.low:
            raise ConfigError(
                f"distribution on {self.target}: high = {self.high!r} < low = {self.low!r}"
            )

    @property
    def label(self) -> str:
        return self.name or self.target

    def value(self, u: float, nominal: float | None = None) -> float:
        return self.low + (self.high - self.low) * u


@dataclass(frozen=True)
class NormalDistribution:
    """value ~ N(mean, std²), truncated to [low, high] where given (e.g. low = 0 for a mass).

    Truncation is by inverse CDF, not by clipping, so no probability piles up at the bounds.
    """

    type: Literal["normal"]
    target: str  # the dotted key sampled, e.g. "plant.params.m1"
    mean: float  # in the target's unit
    std: float  # in the target's unit, >= 0
    low: float | None = None  # truncation below, in the target's unit (omitted: none)
    high: float | None = None  # truncation above, in the target's unit (omitted: none)
    name: str = ""  # grid keys distributions.NAME.FIELD set FIELD of each so named

    needs_nominal: ClassVar[bool] = False

    def __post_init__(self) -> None:
        _check_target(self.target)
        if self.std < 0:
            raise ConfigError(f"distribution on {self.target}: std = {self.std!r}: expected >= 0")
        low = -math.inf if self.low is None else self.low
        high = math.inf if self.high is None else self.high
        if not low <= self.mean <= high:
            raise ConfigError(
                f"distribution on {self.target}: mean = {self.mean!r} is outside "
                f"[low, high] = [{low!r}, {high!r}]"
            )

    @property
    def label(self) -> str:
        return self.name or self.target

    def value(self, u: float, nominal: float | None = None) -> float:
        if self.std == 0:
            return self.mean
        a = 0.0 if self.low is None else float(ndtr((self.low - self.mean) / self.std))
        b = 1.0 if self.high is None else float(ndtr((self.high - self.mean) / self.std))
        p = min(max(a + (b - a) * u, _U_MARGIN), 1 - _U_MARGIN)
        x = self.mean + self.std * float(ndtri(p))
        # Round-off in ndtr/ndtri may step a hair outside the bounds; the bounds are hard.
        if self.low is not None:
            x = max(x, self.low)
        if self.high is not None:
            x = min(x, self.high)
        return x


@dataclass(frozen=True)
class RelativeDistribution:
    """value = nominal · (1 + percent/100 · (2u − 1)): uniform within ±percent % of the nominal.

    The nominal is the target's value in the grid point's experiment (the family's default for a
    plant parameter the experiment does not set).
    """

    type: Literal["relative"]
    target: str  # the dotted key sampled; its nominal is the base experiment's value
    percent: float  # [%] the half-width, 0 to 100
    name: str = ""  # grid keys distributions.NAME.FIELD set FIELD of each so named

    needs_nominal: ClassVar[bool] = True

    def __post_init__(self) -> None:
        _check_target(self.target)
        if not 0 <= self.percent <= 100:
            raise ConfigError(
                f"distribution on {self.target}: percent = {self.percent!r}: expected 0 to 100"
            )

    @property
    def label(self) -> str:
        return self.name or self.target

    def value(self, u: float, nominal: float | None = None) -> float:
        if nominal is None:
            raise ValueError(f"distribution on {self.target}: a relative draw needs the nominal")
        return nominal * (1 + self.percent / 100 * (2 * u - 1))


Distribution = UniformDistribution | NormalDistribution | RelativeDistribution


def _check_target(target: str) -> None:
    if not target or any(not part for part in target.split(".")):
        raise ConfigError(
            f"distribution target {target!r}: expected a dotted key such as 'plant.params.a1'"
        )
