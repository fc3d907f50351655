"""Actuator limits: the torque a drive can give and how fast it can change it.

The commanded torque u_k reaching the drive becomes the applied torque

    τ_k = clip(clip(u_k, τ_{k−1} − r T_s, τ_{k−1} + r T_s), −τ_max, τ_max)

per joint: first the rate limit (|τ_k − τ_{k−1}| ≤ r T_s, a current loop's slew rate), then
the torque limit (|τ_k| ≤ τ_max, the drive's peak current). Since τ_{k−1} already lies within
±τ_max, the torque clip only moves τ_k towards τ_{k−1}, so both limits hold together. The drive
starts at τ_{−1} = 0 (enabled at rest, no current).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robustarm.hardware._checks import check_sizes, per_joint
from robustarm.types import Array


@dataclass(frozen=True)
class Actuators:
    """Per-joint limits; an empty tuple means no limit of that kind.

    torque_limit : (n,) τ_max [N·m, or N for a prismatic joint]; rate_limit : (n,) the largest
    |Δτ| / T_s [N·m/s].
    """

    torque_limit: tuple[float, ...] = ()
    rate_limit: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(
            self,
            "torque_limit",
            per_joint("torque_limit", self.torque_limit, positive=True, unit="N·m"),
        )
        object.__setattr__(
            self,
            "rate_limit",
            per_joint("rate_limit", self.rate_limit, positive=True, unit="N·m/s"),
        )

    @property
    def active(self) -> bool:
        return bool(self.torque_limit or self.rate_limit)

    def check_size(self, n: int) -> None:
        check_sizes(self, ("torque_limit", "rate_limit"), n)

    def apply(self, command: Array, previous: Array, dt: float) -> Array:
        """The applied torque τ_k (n,) for the command u_k (n,) after τ_{k−1} = ``previous``.

        A non-finite command stays non-finite (NaN passes the clips), so the simulator still
        reports it as a divergence rather than a saturated torque.
        """
        tau = np.asarray(command, dtype=float)
        if self.rate_limit:
            step = np.asarray(self.rate_limit) * dt
            tau = np.clip(tau, previous - step, previous + step)
        if self.torque_limit:
            limit = np.asarray(self.torque_limit)
            tau = np.clip(tau, -limit, limit)
        return tau
