"""An external torque on the plant's joints: contact forces, cable drag, an unmodelled spring.

τ_d(t) = constant + amplitude · sin(ω t + φ) + step · [t ≥ step_time], per joint [N·m]. It adds
to the applied torque in the plant's equation of motion, B q̈ + C q̇ + F(q̇) + g = τ + τ_d; the
controller does not see it (only its effect on q).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from robustarm.hardware._checks import check_sizes
from robustarm.types import Array

_LISTS = ("constant", "amplitude", "omega", "phase", "step")


@dataclass(frozen=True)
class Disturbance:
    """The terms of τ_d(t); empty tuples are absent terms.

    constant : (n,) [N·m]; amplitude : (n,) [N·m], omega : (n,) [rad/s], phase : (n,) [rad]
    (default 0) of the sinusoid, which starts at 0 for φ = 0 so the disturbance is continuous at
    t = 0; step : (n,) [N·m] switched on at ``step_time`` [s].
    """

    constant: tuple[float, ...] = ()  # (n,) a constant torque [N·m]
    amplitude: tuple[float, ...] = ()  # (n,) the sinusoid's amplitude [N·m]
    omega: tuple[float, ...] = ()  # (n,) the sinusoid's frequency [rad/s]
    phase: tuple[float, ...] = ()  # (n,) the sinusoid's phase [rad] (default 0)
    step: tuple[float, ...] = ()  # (n,) a step [N·m] switched on at step_time
    step_time: float = 0.0  # when the step starts [s]

    def __post_init__(self) -> None:
        for name in _LISTS:
            values = tuple(float(v) for v in getattr(self, name))
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f"{name} = {list(values)}: expected finite numbers")
            object.__setattr__(self, name, values)
        if bool(self.amplitude) != bool(self.omega):
            raise ValueError("amplitude and omega: give both (the sinusoid) or neither")
        if self.phase and not self.amplitude:
            raise ValueError("phase: needs amplitude and omega (the sinusoid it shifts)")
        given = [name for name in _LISTS if getattr(self, name)]
        for name in given[1:]:
            if len(getattr(self, name)) != len(getattr(self, given[0])):
                raise ValueError(
                    f"{name} has {len(getattr(self, name))} values, {given[0]} "
                    f"{len(getattr(self, given[0]))}: expected one value per joint in each"
                )
        if not (math.isfinite(self.step_time) and self.step_time >= 0):
            raise ValueError(f"step_time = {self.step_time!r}: expected a time >= 0 [s]")

    @property
    def active(self) -> bool:
        return any(any(getattr(self, name)) for name in ("constant", "amplitude", "step"))

    def check_size(self, n: int) -> None:
        check_sizes(self, _LISTS, n)

    def __call__(self, t: float) -> Array:
        """τ_d(t) : (n,) [N·m] (a float 0.0 when every list is empty); (n,) zeros before a step
        that is the only term, so the logged series keeps its shape."""
        sizes = [len(getattr(self, name)) for name in _LISTS if getattr(self, name)]
        tau: Array | float = np.zeros(sizes[0]) if sizes else 0.0
        if self.constant:
            tau = tau + np.asarray(self.constant)
        if self.amplitude:
            phase = np.asarray(self.phase) if self.phase else 0.0
            tau = tau + np.asarray(self.amplitude) * np.sin(np.asarray(self.omega) * t + phase)
        if self.step and t >= self.step_time:
            tau = tau + np.asarray(self.step)
        return np.asarray(tau, dtype=float)
