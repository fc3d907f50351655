"""The result of one closed-loop run: time-leading series, controller signals, a divergence flag."""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.metrics import late_window, to_json, tracking_metrics
from robustarm.resources import check_npz, data_limit, json_text
from robustarm.types import Array, Mask

SERIES_NAMES = ("t", "q", "dq", "q_ref", "dq_ref", "ddq_ref", "e", "de", "tau")


def read_npz(path: Path) -> dict[str, Array]:
    """The arrays of a ``.npz`` archive; ValueError "not a NumPy .npz archive" for other files.

    Never unpickles (``allow_pickle=False``). The zip check comes first because ``np.load``
    takes any file that is not a zip or ``.npy`` for a pickle and says so, which misleads.
    """
    if not Path(path).is_file():
        raise FileNotFoundError(f"{path}: no such file")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path}: not a NumPy .npz archive")
    check_npz(path, limit=data_limit())  # sizes from the headers, before any array is read
    with np.load(path, allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


@dataclass(frozen=True)
class Result:
    """Series sampled at t_k = k·T_s : ``t (T,)``; ``q, dq, q_ref, dq_ref, ddq_ref, tau (T, n)``.

    ``tau[k]`` is the torque held over [t_k, t_{k+1}). ``signals`` maps each logged controller
    internal (``rho``, ``V``, ``Vdot``, ``z``, ...) to its series ``(T, ...)``. A diverged run
    keeps the samples up to the divergence, ``diverged = True`` and a ``message``.
    """

    t: Array
    q: Array
    dq: Array
    q_ref: Array
    dq_ref: Array
    ddq_ref: Array
    tau: Array
    signals: dict[str, Array] = field(default_factory=dict)
    joint_units: tuple[str, ...] = ()  # "rad" or "m" per joint, where the model says
    dt_control: float = 1e-3
    diverged: bool = False
    message: str = ""

    @property
    def e(self) -> Array:
        """Position error q̃ = q_d − q : (T, n)."""
        return self.q_ref - self.q

    @property
    def de(self) -> Array:
        """Velocity error q̃̇ = q̇_d − q̇ : (T, n)."""
        return self.dq_ref - self.dq

    def metrics(self, *, late_fraction: float = 0.5) -> dict[str, Any]:
        """The metrics of :func:`robustarm.metrics.tracking_metrics`, plus ``diverged``,
        ``rho_final`` where the controller has ρ and ``saturated_fraction`` (n,), the share of
        samples at which the actuators' limits changed each joint's torque, where they have any."""
        out: dict[str, Any] = dict(
            tracking_metrics(self.t, self.e, self.tau, late_fraction=late_fraction)
        )
        out["diverged"] = self.diverged
        out["message"] = self.message
        out["t_final"] = float(self.t[-1])
        if "rho" in self.signals:
            out["rho_final"] = float(self.signals["rho"][-1])
        if "saturated" in self.signals:
            out["saturated_fraction"] = np.mean(self.signals["saturated"], axis=0)
        return out

    def _repr_html_(self) -> str:
        """In a notebook: the metrics table and the error plot."""
        from robustarm import display

        metrics = {k: v for k, v in self.metrics().items() if k != "message" or v}
        n = self.q.shape[-1] if self.q.ndim == 2 else 0
        title = f"Result: {n} joints, {self.t.size} samples to t = {float(self.t[-1]):g} s"
        if self.diverged:
            title += " (diverged)"
        return display.card(
            title,
            display.metrics_table(metrics, header=("metric", "value (per joint)")),
            display.error_plot(self.t, self.e, title="position error", units=self.joint_units),
        )

    def late_mask(self, fraction: float = 0.5) -> Mask:
        return late_window(self.t, fraction)

    def series(self) -> dict[str, Array]:
        """Every series by name, as written to series.npz."""
        base = {name: np.asarray(getattr(self, name)) for name in SERIES_NAMES}
        clash = set(base) & set(self.signals)
        if clash:
            raise ValueError(f"controller signals {sorted(clash)} clash with the run's series")
        return {**base, **self.signals}

    def save(self, folder: str | Path) -> None:
        """Write ``series.npz`` and ``metrics.json`` into an existing folder."""
        folder = Path(folder)
        arrays = {**self.series(), "joint_units": np.array(self.joint_units, dtype=str)}
        np.savez_compressed(folder / "series.npz", **arrays)  # type: ignore[arg-type]
        text = json_text(to_json(self.metrics()), indent=2)
        (folder / "metrics.json").write_text(text, encoding="utf-8")

    @classmethod
    def load(cls, folder: str | Path) -> Result:
        """Read a run folder written by :meth:`save` (arrays only, never pickles)."""
        folder = Path(folder)
        arrays = read_npz(folder / "series.npz")
        metrics = json.loads((folder / "metrics.json").read_text(encoding="utf-8"))
        t = arrays["t"]
        units = tuple(str(u) for u in arrays.pop("joint_units", np.array([], dtype=str)))
        return cls(
            **{name: arrays[name] for name in SERIES_NAMES if name not in ("e", "de")},
            signals={k: v for k, v in arrays.items() if k not in SERIES_NAMES},
            joint_units=units,
            dt_control=float(t[1] - t[0]) if t.size > 1 else 1e-3,
            diverged=bool(metrics.get("diverged", False)),
            message=str(metrics.get("message", "")),
        )
