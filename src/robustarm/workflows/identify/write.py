"""What ``robustarm identify`` writes: the model, an experiment and a campaign that use it,
``identification.json`` (the contract other tools read), the provenance and the plots.

* ``model.toml``: a ``[model]`` table an experiment names with ``[model] file = ...``; for a
  closed form it holds ``params`` and ``friction``, for a tree ``file = "model.urdf"``, the
  friction and the armatures (``[[model.changes]]``: URDF has no armature);
* ``experiment.toml``: the base experiment with this model as the controller's and as the
  nominal plant; ``campaign.toml``: plants drawn from the confidence region around it (normal
  distributions on a closed form's parameters; for a tree, variants whose plants are URDFs
  drawn from it, in ``plants/``).
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from robustarm import __version__
from robustarm.config import load_table
from robustarm.config.builders.robot import PAYLOAD_FIELD
from robustarm.models.base import Model
from robustarm.resources import json_text
from robustarm.types import Array
from robustarm.workflows.identify.pipeline import Identification, stacked
from robustarm.workflows.identify.plots import save_validation_plot
from robustarm.workflows.identify.uncertainty import Uncertainty

CAMPAIGN_PLANTS = 8  # a tree's campaign: plants drawn from the confidence region


def _floats(values: Any) -> list[float]:
    return [float(v) for v in np.asarray(values, dtype=float).reshape(-1)]


def _friction_table(model: Model) -> dict[str, list[float]]:
    f = getattr(model, "joint_friction")  # noqa: B009
    return {k: list(getattr(f, k)) for k in ("viscous", "coulomb") if getattr(f, k)}


def _is_tree(model: Model) -> bool:
    return type(model).__name__ == "PinocchioModel"


def model_table(model: Model, urdf_name: str = "model.urdf") -> dict[str, Any]:
    """The ``[model]`` table of an identified model (see the module docstring)."""
    table: dict[str, Any] = {}
    if _is_tree(model):
        tree: Any = getattr(model, "tree")  # noqa: B009
        table["file"] = urdf_name
        table["changes"] = [
            {"target": name, "quantity": "armature", "operation": "replace", "value": float(a)}
            for name, a in zip(getattr(model, "joint_names"), tree.armature, strict=True)  # noqa: B009
        ]
    else:
        params = getattr(model, "params")  # noqa: B009
        table["params"] = {
            f.name: float(getattr(params, f.name))
            for f in dataclasses.fields(params)
            if f.name != PAYLOAD_FIELD
        }
    friction = _friction_table(model)
    if friction:
        table["friction"] = friction
    return table


def _write_model(folder: Path, model: Model, name: str, stem: str = "model") -> Path:
    """``stem``.toml (and ``stem``.urdf for a tree) in ``folder``; returns the TOML's path."""
    if _is_tree(model):
        from robustarm.models.tree.urdf_out import tree_urdf

        (folder / f"{stem}.urdf").write_text(tree_urdf(model, name), encoding="utf-8")  # type: ignore[arg-type]
    path = folder / f"{stem}.toml"
    text = tomli_w.dumps({"model": model_table(model, f"{stem}.urdf")})
    path.write_text(f"# identified by robustarm identify ({name})\n{text}", encoding="utf-8")
    return path


def generated_base(ident: Identification) -> dict[str, Any]:
    """A base experiment for a robot that has no bundled one (a URDF): the robust law with
    online ρ and a boundary layer, V̇ by difference (what a robot can compute, so the design
    exports), K_P = 100, K_D = 20 per joint, tracking sinusoids around the logged data's mean
    posture with amplitudes within half the range each joint covered (at most 0.2 rad), from
    rest at that posture, 5 s."""
    q = np.concatenate([ident.train.q, ident.test.q])
    n = q.shape[1]
    centre = q.mean(axis=0)
    amplitude = np.clip(0.5 * (q.max(axis=0) - q.min(axis=0)), 0.02, 0.2)
    return {
        "name": "robust",
        "notes": "robustarm identify's base for a robot with no bundled experiment: the robust "
        "law with online rho (K = 100, epsilon = 0.05, V-dot by difference) tracking sinusoids "
        "around the logged data's mean posture.",
        "trajectory": {
            "type": "sinusoid",
            "offset": [round(float(v), 6) for v in centre],
            "amplitude": [round(float(v), 6) for v in amplitude],
            "omega": [round(1.0 + 0.2 * i, 6) for i in range(n)],
            "phase": ["-pi/2"] * n,
        },
        "controller": {
            "type": "robust",
            "Kp": [100.0] * n,
            "Kd": [20.0] * n,
            "epsilon": 0.05,
            "vdot_source": "difference",
            "rho": {"type": "adaptive", "rate": 100.0, "rho0": 0.0},
        },
        "simulation": {
            "t_final": 5.0,
            "dt_control": 0.001,
            "q0": [round(float(v), 6) for v in centre],
            "dq0": [0.0] * n,
        },
    }


def experiment_table(
    base: Path | dict[str, Any], ident: Identification, robot: str
) -> dict[str, Any]:
    """The base experiment (a file, or a table such as :func:`generated_base`) with the
    identified model as the controller's and the plant."""
    assert ident.physical is not None
    table = load_table(base) if isinstance(base, Path) else copy.deepcopy(base)
    model = ident.physical
    plant: dict[str, Any] = {"friction": _friction_table(model)}
    if _is_tree(model):
        plant |= {"urdf": "model.urdf", "tip_frame": getattr(model, "tip_frame")}  # noqa: B009
    else:
        plant |= {"robot": robot, "params": model_table(model)["params"]}
    table["plant"] = plant
    table["model"] = {"file": "model.toml"}
    table["name"] = f"{table.get('name', 'experiment')}_identified"
    table["notes"] = (
        f"{table.get('notes', '')} The plant and the controller's model are the model "
        "robustarm identify found (model.toml); the payloads of the base are dropped (the data "
        "carry whatever payload the arm had)."
    ).strip()
    return table


def campaign_table(folder: Path, ident: Identification, seed: int = 0) -> dict[str, Any]:
    """Plants from the confidence region around the identified model (module docstring)."""
    param, theta, cov = ident.parametrisation, ident.theta, ident.theta_covariance
    assert param is not None and theta is not None and cov is not None and ident.physical
    table: dict[str, Any] = {
        "name": "identified_uncertainty",
        "base": "experiment.toml",
        "seed": seed,
        "tolerance": 0.01,
        "controller_model": "nominal",
    }
    std = np.sqrt(np.clip(np.diag(cov), 0, None))
    if not _is_tree(ident.physical):
        from robustarm.models.closed_form import scara, two_link

        module = scara if isinstance(ident.physical, scara.ScaraArm) else two_link
        table |= {"samples": 16, "chunk_size": 4}
        table["notes"] = (
            "The identified model (model.toml) against plants whose parameters are drawn from "
            "normal distributions with the identified means and standard deviations (truncated "
            "at 0; the correlations between parameters are not kept)."
        )
        table["distributions"] = [
            {"type": "normal", "target": f"plant.params.{name}", "mean": float(max(theta[i], 0)),
             "std": float(std[i]), "low": 0.0}
            for i, name in enumerate(module.DYNAMIC_FIELDS)
            if std[i] > 0 and np.isfinite(std[i])
        ]  # fmt: skip
        return table
    from robustarm.models.tree.urdf_out import tree_urdf

    (folder / "plants").mkdir(exist_ok=True)
    L = np.linalg.cholesky(
        cov + 1e-12 * max(float(np.abs(np.diag(cov)).max()), 1e-300) * np.eye(len(theta))
    )
    rng = np.random.default_rng(seed)
    variants: dict[str, Any] = {}
    for k in range(CAMPAIGN_PLANTS):
        drawn = param.model(theta + L @ rng.standard_normal(len(theta)))
        name = f"plant_{k + 1}"
        (folder / "plants" / f"{name}.urdf").write_text(tree_urdf(drawn, name), encoding="utf-8")  # type: ignore[arg-type]
        variants[name] = {"set": {"plant.urdf": f"plants/{name}.urdf"}}
    # Four plants a chunk: a chunk's plants are one compiled batch (their tree numbers the loop's
    # run-time inputs), so the 8 plants build 2 loops, not 8, and still fill 2 workers.
    table |= {"samples": 1, "chunk_size": 4, "grid": {"variants": variants}}
    table["notes"] = (
        f"The identified model (model.toml) against {CAMPAIGN_PLANTS} plants drawn from the "
        "identified parameters' normal distribution (log-Cholesky parameters, correlations "
        "kept), one variant each (plants/*.urdf; the armature stays the URDF's: zero)."
    )
    return table


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def write_outputs(
    folder: Path,
    ident: Identification,
    *,
    robot: str,
    data: list[Path],
    validate: list[Path],
    choices: dict[str, Any],
    bounds: Uncertainty | None,
    base: Path | dict[str, Any] | None,
) -> dict[str, Any]:
    """Write everything into ``folder`` (a fresh one); return identification.json's content."""
    model_file = campaign_file = None
    if ident.physical is not None:
        model_file = _write_model(folder, ident.physical, robot)
        if base is not None:
            experiment = experiment_table(base, ident, robot)
            (folder / "experiment.toml").write_text(tomli_w.dumps(experiment), encoding="utf-8")
            campaign = campaign_table(folder, ident)
            campaign_file = folder / "campaign.toml"
            campaign_file.write_text(tomli_w.dumps(campaign), encoding="utf-8")
    test = ident.test
    reg_predictions = _predictions(ident)
    units = tuple(getattr(ident.start, "joint_units", ("rad",) * ident.start.n))
    save_validation_plot(folder / "torque_validation.png", test.t, test.tau, reg_predictions, units)
    result = {
        "robot": robot,
        "samples_used": int(ident.train.t.size),
        "samples_validation": int(test.t.size),
        "dropped_repeats": int(ident.train.dropped_repeats),
        "condition_number": ident.fit.condition_number,
        "base_parameters": [
            {"name": f"pi_b{i + 1}", "expression": expr, "value": float(v), "std": float(s)}
            for i, (expr, v, s) in enumerate(
                zip(ident.base_names, ident.fit.value, ident.fit.std, strict=True)
            )
        ],
        "noise_std": _floats(ident.noise_std),
        "dead_channels": [i + 1 for i in ident.dead],
        "validation": {k: v.as_dict() for k, v in ident.validation.items()},
        "uncertainty": bounds.as_dict() if bounds is not None else None,
        # Relative to DIR (the folder is written under a temporary name, then renamed).
        "model_file": model_file.name if model_file else None,
        "campaign_file": campaign_file.name if campaign_file else None,
        "notes": list(dict.fromkeys(ident.train.notes + ident.test.notes)),
    }
    (folder / "identification.json").write_text(json_text(result, indent=2), encoding="utf-8")
    provenance = {
        "robustarm": __version__,
        "robot": robot,
        "data": [
            {"path": str(p.resolve()), "sha256": _sha256(p if p.is_file() else p / "series.npz")}
            for p in data
        ],
        "validate": [str(p.resolve()) for p in validate],
        "choices": choices,
        "cleaning": list(dict.fromkeys(ident.train.notes + ident.test.notes)),
        "start_parameters": dict(zip(ident.names, _floats(ident.pi_start), strict=True)),
    }
    (folder / "provenance.toml").write_text(tomli_w.dumps(provenance), encoding="utf-8")
    return result


def _predictions(ident: Identification) -> dict[str, Array]:
    from robustarm.models.regressors import model_regressor

    W, _ = stacked(model_regressor(ident.start), ident.test, ident.terms)
    n = ident.start.n
    out: dict[str, Array] = {"identified": (ident.base.reduce(W) @ ident.fit.value).reshape(-1, n)}
    out["start"] = (W @ ident.pi_start).reshape(-1, n)
    return out
