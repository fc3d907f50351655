"""The report of one run folder: what was run (robot, plant vs model parameters, controller,
Q and H̃'s eigenvalues), its metrics, every plot and the animation, as one HTML section.

Everything comes from the folder's files: config.toml (rebuilt with
:func:`robustarm.config.builders`
to read the resolved parameters), metrics.json, series.npz (arrays only, never pickles) and
the images beside them.
"""

from __future__ import annotations

import dataclasses
import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.config import ConfigError, ExperimentConfig, load_experiment, to_table
from robustarm.config.builders import Experiment, build
from robustarm.config.builders.conditions import describe_conditions
from robustarm.control import ComputedTorque, RobustInverseDynamics, error_system, lyapunov_matrix
from robustarm.metrics import PER_JOINT, SETTLING_TOLERANCE, metric_unit
from robustarm.output.plots.run import PLOTS
from robustarm.output.report.html import (
    IMAGE_SUFFIXES,
    Markup,
    details,
    heading,
    join,
    media,
    paragraph,
    preformatted,
    read_part,
    table,
)
from robustarm.resources import inside
from robustarm.result import read_npz

RUN_FILES = ("config.toml", "series.npz", "metrics.json")
ANIMATION_SUFFIXES = (".gif", ".mp4")
# Units of closed-form parameters by name, longest prefix first (TwoLinkParams, ScaraParams).
PARAMETER_UNITS = (("k_r", "–"), ("I", "kg·m²"), ("m", "kg"), ("a", "m"), ("l", "m"), ("z", "m"))


def is_run_folder(folder: Path) -> bool:
    """A folder that looks like a run folder (config.toml with series or metrics beside it)."""
    return (folder / "config.toml").is_file() and any(
        (folder / name).exists() for name in RUN_FILES[1:]
    )


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    return "–" if value is None else str(value)


def _flatten(table_: dict[str, Any], prefix: str = "") -> list[tuple[str, str]]:
    rows = []
    for key, value in table_.items():
        if isinstance(value, dict):
            rows += _flatten(value, f"{prefix}{key}.")
        else:
            rows.append((f"{prefix}{key}", _fmt(value)))
    return rows


def _what_was_run(config: ExperimentConfig) -> Markup:
    plant, model, sim = config.plant, config.model, config.simulation
    robot = f"URDF {plant.urdf}" if plant.urdf else plant.robot
    rows = [
        ("robot (plant)", robot + (f" + payload {plant.payload:g} kg" if plant.payload else "")),
        ("controller's model", model.robot or "the plant's robot with the changes below"),
        ("trajectory", ", ".join(f"{k} = {v}" for k, v in _flatten(to_table(config.trajectory)))),
        ("controller", config.controller.type.replace("_", " ")),
        (
            "simulation",
            f"T_s = {sim.dt_control * 1e3:g} ms, RK4 × {sim.substeps} per sample, "
            f"t_final = {sim.t_final:g} s, q0 = {_fmt(sim.q0) if sim.q0 else 'zeros'}, "
            f"dq0 = {_fmt(sim.dq0) if sim.dq0 else 'zeros'}",
        ),
        # Sensors, actuator limits, disturbance, payload change, delay: "ideal" when all off.
        ("conditions", "; ".join(describe_conditions(config)) or "ideal (every condition off)"),
    ]
    return table(None, rows)


def _unit(name: str) -> str:
    if name == "g":
        return "m/s²"
    return next((unit for prefix, unit in PARAMETER_UNITS if name.startswith(prefix)), "")


def _parameters(model: Any) -> dict[str, tuple[str, str]]:
    """name → (unit, value) of a closed form's params, or of a rigid-body tree's bodies."""
    params = getattr(model, "params", None)
    if params is not None and dataclasses.is_dataclass(params):
        return {
            f.name: (_unit(f.name), f"{getattr(params, f.name):.6g}")
            for f in dataclasses.fields(params)
        }
    tree = getattr(model, "tree", None)
    out: dict[str, tuple[str, str]] = {}
    if tree is None:
        return out
    for j in range(1, int(tree.njoints)):  # Pinocchio's joint 0 is the universe
        name, inertia = str(tree.names[j]), tree.inertias[j]
        out[f"{name}: mass"] = ("kg", f"{float(inertia.mass):.6g}")
        out[f"{name}: centre of mass"] = ("m", _fmt([float(x) for x in inertia.lever]))
        out[f"{name}: joint placement"] = (
            "m",
            _fmt([float(x) for x in tree.jointPlacements[j].translation]),
        )
    return out


def _plant_vs_model(experiment: Experiment) -> Markup:
    plant, model = _parameters(experiment.plant.model), _parameters(experiment.model)
    names = list(plant) + [name for name in model if name not in plant]
    if not names:
        return paragraph("(this model exposes no parameters to compare)", cls="note")
    rows, differs = [], []
    for name in names:
        unit = (plant.get(name) or model[name])[0]
        p, m = plant.get(name, ("", "–"))[1], model.get(name, ("", "–"))[1]
        rows.append((name, unit, p, m))
        differs.append(p != m)
    payload = experiment.config.model.payload
    note = paragraph(
        f"{sum(differs)} of {len(rows)} parameters differ (highlighted). Tip payload: plant "
        f"{experiment.config.plant.payload:g} kg, model "
        + ("the same" if payload is None else f"{payload:g} kg")
        + ".",
        cls="note",
    )
    header = ["parameter", "unit", "plant", "controller's model"]
    return join([table(header, rows, highlight=differs), note])


def _matrix(M: Any, labels: list[str]) -> Markup:
    M = np.asarray(M)
    return table(
        ["", *labels], [[labels[i], *(f"{x:.4g}" for x in row)] for i, row in enumerate(M)]
    )


def _lyapunov(experiment: Experiment) -> Markup:
    """Q solving H̃ᵀQ + QH̃ = −P (eq. 3.24) and the eigenvalues of H̃ (eq. 3.19–3.21)."""
    controller = experiment.controller
    if not isinstance(controller, ComputedTorque | RobustInverseDynamics):
        return Markup("")
    Kp, Kd = np.asarray(controller.Kp), np.asarray(controller.Kd)
    n = Kp.shape[0]
    P = controller.P if isinstance(controller, RobustInverseDynamics) else None
    P = np.eye(2 * n) if P is None else np.asarray(P)
    H_tilde, _ = error_system(Kp, Kd)
    eig = np.linalg.eigvals(H_tilde)
    labels = [f"q̃{i + 1}" for i in range(n)] + [f"dq̃{i + 1}/dt" for i in range(n)]
    parts = [heading(4, "Eigenvalues of H̃ = [[0, I], [−K_P, −K_D]] (eq. 3.19)")]
    parts.append(
        table(
            ["", "real part [1/s]", "imaginary part [1/s]"],
            [(f"λ{i + 1}", f"{v.real:.4g}", f"{v.imag:.4g}") for i, v in enumerate(eig)],
        )
    )
    parts.append(heading(4, "Lyapunov matrix Q: H̃ᵀQ + QH̃ = −P (eq. 3.24)"))
    try:
        parts.append(_matrix(lyapunov_matrix(Kp, Kd, P), labels))
    except ValueError as exc:
        parts.append(paragraph(f"Q does not exist: {exc}", cls="note"))
    return join(parts)


def _metrics(metrics: dict[str, Any], model: Any) -> Markup:
    n = max((len(v) for v in metrics.values() if isinstance(v, list)), default=0)
    names = list(getattr(model, "joint_names", None) or [f"joint {i + 1}" for i in range(n)])
    units = list(getattr(model, "joint_units", None) or ["rad"] * n)
    per_joint, scalars = [], []
    for key, value in metrics.items():
        if isinstance(value, list) and key in PER_JOINT:
            per_joint.append((key, metric_unit(key, units), *[_fmt(v) for v in value]))
        else:
            scalars.append((key, metric_unit(key, units), _fmt(value)))
    note = paragraph(
        "late = the last half of the run; TV(u) = Σ|u_{k+1} − u_k| (torque_total_variation), "
        f"a chattering index; settling time: from when max_i |q̃_i| stays within "
        f"±{SETTLING_TOLERANCE:g} rad (– = never).",
        cls="note",
    )
    return join(
        [
            table(["metric", "unit", *names[:n]], per_joint),
            table(["quantity", "unit", "value"], scalars),
            note,
        ]
    )


def _series(folder: Path) -> Markup:
    path = folder / "series.npz"
    try:
        rows = [(key, str(a.shape), str(a.dtype)) for key, a in read_npz(path).items()]
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as exc:
        # ValueError: a pickled array, which robustarm never loads; the others: a broken file.
        raise ConfigError(f"{path}: cannot read the run's series ({exc})") from None
    return table(["series", "shape", "type"], rows)


def _plots(folder: Path) -> Markup:
    order = {kind: i for i, kind in enumerate(PLOTS)}
    images = sorted(
        (
            p
            for p in folder.iterdir()
            if p.suffix.lower() in IMAGE_SUFFIXES and p.suffix.lower() not in ANIMATION_SUFFIXES
        ),
        key=lambda p: (order.get(p.stem, len(order)), p.name),
    )
    parts = []
    for path in images:
        plot = PLOTS.get(path.stem)
        doc = (plot.__doc__ or "").strip().splitlines() if plot is not None else []
        parts.append(media(path, f"{path.name}: {doc[0]}" if doc else path.name))
    return join(parts) if parts else paragraph("(no plots in the folder)", cls="note")


def _animations(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if p.suffix.lower() in ANIMATION_SUFFIXES)


def run_section(folder: Path, *, level: int = 1) -> Markup:
    """The report of a run folder, its headings starting at ``level``; ConfigError naming the
    path of a missing or unreadable file."""
    for name in RUN_FILES:
        path = folder / name
        if path.is_symlink() or not path.is_file():
            raise ConfigError(
                f"{path}: missing, a link or not a file; {folder} is not a complete run folder"
            )
    config = load_experiment(folder / "config.toml")
    outside = [
        f for f in (config.plant.urdf, config.model.file)
        if f is not None and not inside(folder, (folder / f))
    ]  # fmt: skip
    try:
        metrics = json.loads(read_part(folder / "metrics.json"))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{folder / 'metrics.json'}: not valid JSON ({exc})") from None
    if not isinstance(metrics, dict):
        raise ConfigError(f"{folder / 'metrics.json'}: expected a JSON object of metrics")
    series = _series(folder)  # read first: a broken series.npz is reported before any work
    parts = [heading(level, f"Run {config.name}")]
    if config.notes:
        parts.append(paragraph(config.notes))
    parts += [heading(level + 1, "What was run"), _what_was_run(config)]
    model: Any = None
    try:
        if outside:  # a folder someone sent may name any file: nothing outside it is read
            raise ConfigError(f"its config names {outside[0]}, outside the folder; not read")
        experiment = build(config)
    except (ConfigError, ValueError, ImportError) as exc:
        # A URDF moved or a robot this installation lacks: report what the files say.
        parts.append(paragraph(f"The models could not be rebuilt ({exc}).", cls="note"))
    else:
        model = experiment.plant.model
        parts += [heading(level + 1, "Plant vs controller's model"), _plant_vs_model(experiment)]
    parts += [heading(level + 1, "Controller and gains")]
    parts.append(table(["setting", "value"], _flatten(to_table(config.controller))))
    if model is not None:
        parts.append(_lyapunov(experiment))
    parts += [heading(level + 1, "Metrics (metrics.json)"), _metrics(metrics, model)]
    parts += [heading(level + 1, "Plots"), _plots(folder)]
    for path in _animations(folder):
        caption = f"{path.name}: the arm (blue), the desired pose (orange ghost), the tip's path"
        parts += [heading(level + 1, "Animation"), media(path, caption)]
    config_text = read_part(folder / "config.toml")
    parts.append(details("config.toml (the resolved experiment)", preformatted(config_text)))
    parts.append(details("series.npz (the recorded series)", series))
    return join(parts)
