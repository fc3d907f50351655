"""Joint sensors: what the controller reads instead of the plant's true q, q̇.

At each sample the encoder reading is q_m = quantize(q + n_q) with n_q ~ N(0, σ_q²) per joint,
and the velocity is either measured, q̇_m = q̇ + n_q̇ (a tachometer or the drive's own
estimate; not quantized), or estimated by the backward difference of the readings,
q̇_m[k] = (q_m[k] − q_m[k−1]) / T_s, the usual choice on an arm with encoders only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from robustarm.hardware._checks import check_sizes, per_joint
from robustarm.types import Array

Velocity = Literal["measured", "difference"]
VELOCITIES: tuple[Velocity, ...] = ("measured", "difference")


@dataclass(frozen=True)
class SensorState:
    """The sensors' memory: their random generator and the previous position reading."""

    rng: np.random.Generator = field(repr=False)
    q_previous: Array | None = None  # (n,) the last reading; None before the first sample


@dataclass(frozen=True)
class Sensors:
    """Noisy, quantized joint sensors; every part is off by default (empty tuple).

    noise_q : (n,) standard deviation of the position noise [rad, or m for a prismatic joint];
    noise_dq : (n,) the same for the measured velocity [rad/s]; must be empty with
    ``velocity = "difference"`` (the estimate's noise comes from the positions'); resolution :
    (n,) the encoder's step [rad/count] (2π / counts per revolution, seen at the joint: after the
    gear, if the encoder sits on the motor divide by the gear ratio), the reading rounded to the
    nearest step (a mid-tread quantizer: no bias, error within ± resolution/2); velocity :
    ``"measured"`` or ``"difference"`` (the first sample's estimate is 0: there is no earlier
    reading, and the arm usually starts at rest); seed : the seed of the noise's
    ``numpy.random.Generator`` (one fresh generator per run, so a run is reproducible from its
    config).
    """

    noise_q: tuple[float, ...] = ()
    noise_dq: tuple[float, ...] = ()
    resolution: tuple[float, ...] = ()
    velocity: Velocity = "measured"
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "noise_q", per_joint("noise_q", self.noise_q, positive=False, unit="rad")
        )
        object.__setattr__(
            self, "noise_dq", per_joint("noise_dq", self.noise_dq, positive=False, unit="rad/s")
        )
        object.__setattr__(
            self,
            "resolution",
            per_joint("resolution", self.resolution, positive=True, unit="rad/count"),
        )
        if self.velocity not in VELOCITIES:
            raise ValueError(f"velocity = {self.velocity!r}: expected one of {VELOCITIES}")
        if self.velocity == "difference" and any(self.noise_dq):
            raise ValueError(
                "noise_dq: must be empty or zero with velocity = 'difference' (the estimate "
                "differences the noisy positions; there is no velocity sensor to add noise to)"
            )
        if isinstance(self.seed, bool) or int(self.seed) != self.seed or self.seed < 0:
            raise ValueError(f"seed = {self.seed!r}: expected an integer >= 0")

    @property
    def active(self) -> bool:
        """Whether the controller reads anything but the true state."""
        return bool(any(self.noise_q) or any(self.noise_dq) or self.resolution) or (
            self.velocity == "difference"
        )

    def check_size(self, n: int) -> None:
        check_sizes(self, ("noise_q", "noise_dq", "resolution"), n)

    def init(self) -> SensorState:
        """A fresh state: the generator seeded from :attr:`seed`, no reading yet."""
        return SensorState(np.random.default_rng(self.seed))

    def measure(
        self, q: Array, dq: Array, dt: float, state: SensorState
    ) -> tuple[Array, Array, SensorState]:
        """(q_m, q̇_m, state) : the readings (n,) of the true q, q̇ (n,); dt : T_s [s].

        The generator draws the position noise, then the velocity noise, each only where its
        list is non-empty: the same seed gives the same readings.
        """
        n = q.shape[-1]
        q_m = np.array(q, dtype=float)
        if any(self.noise_q):
            q_m = q_m + np.asarray(self.noise_q) * state.rng.standard_normal(n)
        if self.resolution:
            step = np.asarray(self.resolution)
            q_m = step * np.round(q_m / step)
        if self.velocity == "difference":
            previous = q_m if state.q_previous is None else state.q_previous
            dq_m = (q_m - previous) / dt
        else:
            dq_m = np.array(dq, dtype=float)
            if any(self.noise_dq):
                dq_m = dq_m + np.asarray(self.noise_dq) * state.rng.standard_normal(n)
        return q_m, dq_m, SensorState(state.rng, q_m)
