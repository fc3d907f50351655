"""``robustarm identify``: read the logs, identify, write the folder, say what was done."""

from __future__ import annotations

import copy
import dataclasses
import time
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.config import ConfigError, load_experiment
from robustarm.models.base import Model
from robustarm.models.robots import builtin_robots, load_robot
from robustarm.workflows.identify.data import read_columns, read_log
from robustarm.workflows.identify.pipeline import Identification, IdentifyOptions, identify
from robustarm.workflows.identify.uncertainty import Uncertainty, uncertainty

DEFAULT_BASE = {
    "two_link": "seed_adaptive_k1000",
    "scara": "seed_scara_k1000",
    "panda": "panda_robust",
    "ur5": "ur5_robust",
}
"""The bundled experiment whose controller and trajectory the written experiment and campaign
use, per robot (``--base`` names another)."""


def start_model(robot: str, params: dict[str, float], locked: tuple[str, ...] = ()) -> Model:
    """The model the user starts from: a built-in robot (closed-form ``params`` changed) or a
    URDF file (``locked``: its joints held at zero and removed, e.g. a gripper's fingers that
    the log does not have)."""
    if robot.lower().endswith(".urdf"):
        from robustarm.models.tree.build import from_urdf

        if params:
            raise ConfigError("--param: a URDF's parameters are the file's")
        try:
            # the start model may be inconsistent: a warning, and the fit is the answer
            return from_urdf(robot, inconsistent="warn", locked_joints=locked)
        except ValueError as exc:
            raise ConfigError(f"--robot: {exc}") from None
    if locked:
        raise ConfigError(f"--lock: {robot} is a built-in robot (its joints are the ones it "
                          "has); --lock takes the joints of a .urdf")  # fmt: skip
    if robot not in builtin_robots():
        raise ConfigError(
            f"--robot {robot!r}: expected a built-in robot ({', '.join(builtin_robots())}) "
            "or a .urdf file"
        )
    model = load_robot(robot)
    if not params:
        return model
    current = getattr(model, "params", None)
    if current is None:
        raise ConfigError(f"--param: {robot} is a tree; it has no closed-form parameters")
    known = sorted(f.name for f in dataclasses.fields(current))
    unknown = sorted(set(params) - set(known))
    if unknown:
        raise ConfigError(
            f"--param {unknown[0]}: {robot} has no such parameter (expected one of "
            f"{', '.join(known)})"
        )
    try:
        return dataclasses.replace(model, params=dataclasses.replace(current, **params))  # type: ignore[type-var]
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"--param: {exc}") from None


def _gain_norm(base: Path | dict[str, Any]) -> float:
    """‖[K_P K_D]‖₂ of the base experiment's controller (0 if it has no such gains)."""
    from robustarm.config.files import parse_experiment

    config = (
        load_experiment(base) if isinstance(base, Path) else parse_experiment(copy.deepcopy(base))
    )
    controller: Any = config.controller
    if not hasattr(controller, "Kp") or not isinstance(controller.Kp, tuple):
        return 0.0
    Kp, Kd = (np.asarray(k, dtype=float) for k in (controller.Kp, controller.Kd))
    Kp, Kd = (np.diag(k) if k.ndim == 1 else k for k in (Kp, Kd))
    return float(np.linalg.norm(np.hstack([Kp, Kd]), 2))


def resolve_base(robot: str, base: str | None) -> Path | None:
    from robustarm.experiments import resolve_experiment

    name = base or DEFAULT_BASE.get(robot)
    return None if name is None else Path(resolve_experiment(name))


def summary(ident: Identification, bounds: Uncertainty | None, seconds: float) -> list[str]:
    """What was done and found, as ``robustarm identify`` prints it."""
    lines = list(dict.fromkeys(ident.train.notes + ident.test.notes))
    for i in ident.dead:
        lines.append(
            f"joint {i + 1}'s torque channel is dead (it reads almost 0 in every log): left out "
            "of the fit, so what only its torque shows is not identified (its figures: nan)"
        )
    lines += [
        f"{ident.train.t.size} samples for the estimate, {ident.test.t.size} held out; "
        f"{len(ident.names)} standard parameters, {ident.base.rank} base parameters; "
        f"cond(W_b) = {ident.fit.condition_number:.4g} (unit-norm columns); {seconds:.1f} s",
        "",
        f"{'base parameter':<60s} {'value':>12s} {'std':>10s}",
    ]
    for expr, v, s in zip(ident.base_names, ident.fit.value, ident.fit.std, strict=True):
        text = expr if len(expr) <= 60 else expr[:57] + "..."
        lines.append(f"{text:<60s} {v:12.6g} {s:10.3g}")
    lines += [
        "",
        "noise std per joint (WLS weights): " + np.array2string(ident.noise_std, precision=4),
    ]
    lines += ["", "held-out torque, RMS of τ_measured − τ_predicted [N·m] (relative to RMS τ):"]
    for label, r in ident.validation.items():
        per = ", ".join(
            f"{a:.4g} ({b:.1%})" for a, b in zip(r.rms_residual, r.relative_rms, strict=True)
        )
        lines.append(f"  {label:<11s} all {r.rms_residual_all:.4g}; per joint {per}")
    if bounds is not None:
        lines += ["", *bounds.describe()]
    return lines


def run_identify(
    data: list[Path],
    *,
    robot: str,
    out: Path,
    options: IdentifyOptions,
    params: dict[str, float] | None = None,
    validate: list[Path] | None = None,
    base: str | None = None,
    columns: Path | None = None,
    locked: tuple[str, ...] = (),
) -> str:
    """The whole command; returns the text it prints. ConfigError on bad input (nothing written).
    columns : a TOML file whose [log] table maps the logs' columns (LogColumns); locked : joints
    of a URDF held at zero and removed (a gripper's fingers)."""
    from robustarm.output.folders import atomic_folder, check_replaceable
    from robustarm.workflows.identify.write import generated_base, write_outputs

    check_replaceable(out, kind="identify")
    start = start_model(robot, params or {}, locked)
    base_path = resolve_base(robot, base)
    started = time.perf_counter()
    mapping = read_columns(columns) if columns is not None else None
    logs = [read_log(p, start.n, mapping) for p in data]
    held = [read_log(p, start.n, mapping) for p in validate or []]
    ident = identify(logs, start, options, validate=held or None)
    base_table: Path | dict[str, Any] | None = base_path
    if base_path is None and robot.lower().endswith(".urdf"):
        base_table = generated_base(ident)  # a URDF robot has no bundled experiment
    K_norm = _gain_norm(base_table) if base_table is not None else 0.0
    bounds = uncertainty(ident, K_norm=K_norm)
    seconds = time.perf_counter() - started
    choices = {
        "friction": dataclasses.asdict(options.terms),
        "cleaning": {
            k: v for k, v in dataclasses.asdict(options.cleaning).items() if v is not None
        },
        "holdout": options.holdout,
        "weighted": options.weighted,
        "params": params or {},
        "base": str(base_path) if base_path else "",
    }
    with atomic_folder(out, kind="identify") as folder:
        write_outputs(
            folder, ident, robot=Path(robot).stem if robot.endswith(".urdf") else robot,
            data=data, validate=validate or [], choices=choices, bounds=bounds,
            base=base_table if ident.physical is not None else None,
        )  # fmt: skip
    lines = summary(ident, bounds, seconds)
    written = ["identification.json", "model.toml", "provenance.toml", "plots"]
    if base_table is not None and ident.physical is not None:
        written[2:2] = ["experiment.toml", "campaign.toml"]
    lines += ["", f"wrote {out} ({', '.join(written)})"]
    return "\n".join(lines)
