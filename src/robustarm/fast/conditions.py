"""The real-arm conditions of a run as constants of its compiled loop, and the sensors' noise.

:class:`Conditions` gathers what :mod:`robustarm.hardware` adds to a run — the sensors, the
one-sample delay, the actuators' limits, a disturbance, a payload change — in the form the
loop's C reads (:func:`defines`: ``#define`` s and ``static const`` arrays that switch its
``#ifdef`` blocks on) and says which condition signals the run logs, in the reference loop's
order (:data:`robustarm.options.CONDITION_SIGNALS`). An inactive part is absent, as the
reference loop drops it, so a run without conditions compiles the bare loop.

The sensors' noise is not drawn in C: each run's table of standard normal draws
(:func:`noise_table`) comes from NumPy's generator seeded as the reference loop seeds it, in
the order it draws (each sample's position noise, then its velocity noise), so both loops read
the same numbers.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from robustarm.codegen.model_c import c_array, c_number
from robustarm.options import CONDITION_SIGNALS
from robustarm.types import Array


@dataclass(frozen=True)
class Conditions:
    """The active conditions of a run (None / 0 where off)."""

    sensors: Any = None  # hardware.Sensors, active
    delay: int = 0
    actuators: Any = None  # hardware.Actuators, active
    disturbance: Any = None  # hardware.Disturbance, active
    change_time: float | None = None  # the payload change's time [s]

    @classmethod
    def of(cls, plant: Any, sensors: Any = None, delay: int = 0) -> Conditions:
        active: dict[str, Any] = plant._active
        change = plant.payload_change
        return cls(
            sensors if sensors is not None and sensors.active else None,
            int(delay),
            active["actuators"],
            active["disturbance"],
            None if change is None else float(change.time),
        )

    @property
    def noise_columns(self) -> tuple[int, int]:
        """(position, velocity) noise draws per sample."""
        s = self.sensors
        if s is None:
            return 0, 0
        return (len(s.noise_q) if any(s.noise_q) else 0,
                len(s.noise_dq) if any(s.noise_dq) else 0)  # fmt: skip

    def signals(self, n: int) -> tuple[tuple[str, tuple[int, ...]], ...]:
        """The condition signals the reference loop logs for this run, in its order."""
        limited = self.actuators is not None
        wanted = {
            "q_measured": self.sensors is not None,
            "dq_measured": self.sensors is not None,
            "tau_command": limited or self.delay > 0,
            "saturated": limited,
            "tau_disturbance": self.disturbance is not None,
        }
        return tuple((name, (n,)) for name in CONDITION_SIGNALS if wanted[name])


def _array(name: str, values: Any) -> list[str]:
    return [f"static const double {name}_[N] = {c_array(values)};", f"#define {name} {name}_"]


def defines(conditions: Conditions) -> str:
    """The C that switches the loop's conditions on (placed before the loop)."""
    c = conditions
    lines: list[str] = []
    kq, kdq = c.noise_columns
    lines.append(f"#define NOISE_ROW {kq + kdq}")
    if c.sensors is not None:
        s = c.sensors
        if kq:
            lines += _array("NOISE_Q", s.noise_q)
        if kdq:
            lines += _array("NOISE_DQ", s.noise_dq)
            lines.append(f"#define NOISE_DQ_OFFSET {kq}")
        if s.resolution:
            lines += _array("RESOLUTION", s.resolution)
        if s.velocity == "difference":
            lines.append("#define VELOCITY_DIFFERENCE 1")
    if c.delay:
        lines.append("#define DELAY 1")
    if c.actuators is not None:
        if c.actuators.rate_limit:
            lines += _array("RATE_LIMIT", c.actuators.rate_limit)
        if c.actuators.torque_limit:
            lines += _array("TORQUE_LIMIT", c.actuators.torque_limit)
    d = c.disturbance
    if d is not None:
        if d.constant:
            lines += _array("DIST_CONSTANT", d.constant)
        if d.amplitude:
            lines += _array("DIST_AMPLITUDE", d.amplitude)
            lines += _array("DIST_OMEGA", d.omega)
            lines += _array("DIST_PHASE", d.phase if d.phase else [0.0] * len(d.amplitude))
        if d.step:
            lines += _array("DIST_STEP", d.step)
            lines.append(f"#define DIST_STEP_TIME {c_number(d.step_time)}")
    if c.change_time is not None:
        lines.append(f"#define PAYLOAD_CHANGE_TIME {c_number(c.change_time)}")
    return "\n".join(lines)


# What each condition signal logs (C expressions of index i at sample k).
_VALUES = {
    "q_measured": "q_m[i]",
    "dq_measured": "dq_m[i]",
    "tau_command": "command[i]",
    "saturated": "(double)(tau[i] != arriving[i])",
    "tau_disturbance": "disturbance_now[i]",
}


def extra_log(conditions: Conditions, n: int, log_size: str) -> str:
    """The C logging the condition signals after the law's (rows log_size …)."""
    lines = []
    for k, (name, _) in enumerate(conditions.signals(n)):
        row = f"({log_size} + {k * n} + i)"
        lines.append(f"for (i = 0; i < N; ++i) signals[{row} * rows + r] = {_VALUES[name]};")
    return "\n            ".join(lines) if lines else "(void)0;"


def noise_table(conditions: Conditions, steps: int, seeds: Any, threads: int = 1) -> Array:
    """(B, steps + 1, columns) standard normal draws: run b's from ``seeds[b]``, drawn as the
    reference loop draws them (:meth:`robustarm.hardware.Sensors.measure`), each into its row
    in place; ``threads`` fill rows at once (NumPy's draws let go of the GIL: for 1,000 runs
    of 10 s with noise on q and q̇ the table was 0.8-1.2 s of a 3.8 s batch on one core)."""
    kq, kdq = conditions.noise_columns
    seeds = [int(seed) for seed in seeds]
    if not kq + kdq:
        return np.zeros((len(seeds), steps + 1, 0))
    table = np.empty((len(seeds), steps + 1, kq + kdq))

    def fill(b: int) -> None:
        np.random.default_rng(seeds[b]).standard_normal(out=table[b])

    workers = max(1, min(int(threads), len(seeds)))
    if workers == 1:
        for b in range(len(seeds)):
            fill(b)
    else:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(fill, range(len(seeds))))
    return table


__all__ = ["Conditions", "defines", "extra_log", "noise_table"]
