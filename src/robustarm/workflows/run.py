"""Run an experiment and write its run folder: config.toml, series.npz, metrics.json, plots.

Folders are written through :func:`robustarm.output.folders.atomic_folder`, so an interrupted or
failed run never leaves a half-written folder.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.config import (
    ComputedTorqueConfig,
    ConfigError,
    ExperimentConfig,
    PDPlusConfig,
    RobustConfig,
    dump_experiment,
    to_table,
)
from robustarm.config.builders import Experiment, build
from robustarm.config.builders.conditions import describe_conditions
from robustarm.config.builders.robot import PAYLOAD_FIELD
from robustarm.control import RobustInverseDynamics
from robustarm.output.plots.workers import plots_drawn
from robustarm.result import Result
from robustarm.simulate import run_simulation


def _fields(table: Any) -> str:
    """``k=v`` pairs of a config table, numbers in short form."""
    return ", ".join(
        f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in to_table(table).items()
    )


def describe(experiment: Experiment) -> str:
    """One line of the parameters a reader needs beside a plot."""
    c = experiment.config
    ctrl = c.controller
    robot = c.plant.urdf or c.plant.robot
    parts = [f"plant {robot} {dict(c.plant.params) or 'default parameters'}"]
    if c.plant.payload:
        parts[-1] += f" + payload {c.plant.payload:g} kg"
    model = f"controller's model: {c.model.robot or robot} {dict(c.model.params) or ''}".rstrip()
    if c.model.com != "lengths_only":
        model += f" (centres of mass: {c.model.com})"
    if c.model.changes:
        model += f", {len(c.model.changes)} tree changes"
    if c.model.payload is not None:
        model += f", payload {c.model.payload:g} kg"
    parts.append(model)
    if isinstance(ctrl, RobustConfig):
        parts.append(
            f"robust Kp={list(ctrl.Kp)} Kd={list(ctrl.Kd)} "
            f"P={'I' if ctrl.P is None else 'given'}, ρ: {_fields(ctrl.rho)}, "
            f"ε={ctrl.epsilon:g}, V̇ from {ctrl.vdot_source}"
        )
    elif isinstance(ctrl, ComputedTorqueConfig):
        parts.append(f"computed torque Kp={list(ctrl.Kp)} Kd={list(ctrl.Kd)}")
    elif isinstance(ctrl, PDPlusConfig):
        parts.append(f"PD+ Kp: {_fields(ctrl.Kp)}; Kd: {_fields(ctrl.Kd)}")
    else:
        parts.append(_fields(ctrl))
    sim = c.simulation
    parts.append(
        f"Ts={sim.dt_control * 1e3:g} ms, RK4×{sim.substeps}, {sim.t_final:g} s, "
        f"q0={list(sim.q0) if sim.q0 else 'zeros'}"
    )
    parts += describe_conditions(c)
    return "; ".join(parts)


def resolved_config(experiment: Experiment) -> ExperimentConfig:
    """The config with every plant parameter written out, so config.toml stands on its own."""
    c = experiment.config
    params = getattr(experiment.plant.model, "params", None)
    if params is None:
        return c
    full = {
        f.name: getattr(params, f.name)
        for f in dataclasses.fields(params)
        if f.name != PAYLOAD_FIELD  # written once, as plant.payload
    }
    return dataclasses.replace(c, plant=dataclasses.replace(c.plant, params=full))


def run_experiment(
    config: ExperimentConfig, *, progress: Callable[[int, int], None] | None = None
) -> tuple[Experiment, Result]:
    """Build and simulate one experiment; ConfigError (before anything runs) when the run
    would need more memory than the limit (:mod:`robustarm.resources`)."""
    experiment = build(config)
    try:
        experiment.options.check_memory(experiment.plant.n)
    except ValueError as exc:
        raise ConfigError(f"simulation: {exc}") from None
    result = run_simulation(
        experiment.plant,
        experiment.controller,
        experiment.trajectory,
        experiment.options,
        progress=progress,
    )
    return experiment, result


def lyapunov_of(experiment: Experiment) -> np.ndarray | None:
    """Q of the robust controller, for the sliding line in phase portraits."""
    controller = experiment.controller
    return controller.Q if isinstance(controller, RobustInverseDynamics) else None


def write_run(
    folder: Path,
    experiment: Experiment,
    result: Result,
    *,
    title: str = "",
    plotter: ProcessPoolExecutor | None = None,
) -> None:
    """Fill an existing folder with the run's config, series, metrics and plots (drawn by
    ``plotter``, :func:`robustarm.output.plots.workers.start_plotter`, where given)."""
    folder = Path(folder)
    title = title or experiment.config.name
    notes, Q = describe(experiment), lyapunov_of(experiment)
    # With a plotter the plots are drawn while the other files are written.
    with plots_drawn(result, folder, title=title, notes=notes, Q=Q, plotter=plotter):
        config = resolved_config(experiment)
        (folder / "config.toml").write_text(dump_experiment(config), encoding="utf-8")
        result.save(folder)
