"""The options of a simulation run, checked once for both engines and for batches."""

from __future__ import annotations

import numpy as np


def check_options(t_final: float, dt_control: float, substeps: int, bound: float) -> int:
    if not (np.isfinite(dt_control) and dt_control > 0):
        raise ValueError(f"dt_control = {dt_control!r}: expected a positive sample period [s]")
    if not (np.isfinite(t_final) and t_final > 0):
        raise ValueError(f"t_final = {t_final!r}: expected a positive duration [s]")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"substeps = {substeps!r}: expected an integer >= 1")
    if not bound > 0:
        raise ValueError(f"divergence_bound = {bound!r}: expected a positive number")
    steps = round(t_final / dt_control)
    if steps < 1 or abs(steps * dt_control - t_final) > 1e-9 * max(1.0, t_final):
        raise ValueError(
            f"t_final = {t_final!r} is not a whole number of sample periods dt_control = "
            f"{dt_control!r}"
        )
    return int(steps)


__all__ = ["check_options"]
