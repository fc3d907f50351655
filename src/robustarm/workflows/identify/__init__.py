"""``robustarm identify`` and ``robustarm excite``: from a logged trajectory to a model and its
uncertainty (docs/identification.md)."""

from __future__ import annotations

from robustarm.workflows.identify.clean import Cleaning, Samples, clean
from robustarm.workflows.identify.data import Log, read_log, write_csv
from robustarm.workflows.identify.pipeline import (
    Identification,
    IdentifyOptions,
    Residuals,
    identify,
)

__all__ = [
    "Cleaning",
    "Identification",
    "IdentifyOptions",
    "Log",
    "Residuals",
    "Samples",
    "clean",
    "identify",
    "read_log",
    "write_csv",
]
