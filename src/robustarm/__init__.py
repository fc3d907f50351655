"""robustarm: trajectory-tracking control of robot manipulators with uncertain dynamic models.

The public API, in the order a study uses it::

    from robustarm import TwoLinkArm, Plant, RobustInverseDynamics, AdaptiveRho, simulate
    from robustarm.trajectories import seed_reference

    plant = Plant(TwoLinkArm())                       # the true arm (the seed's defaults)
    model = TwoLinkArm().replace(a1=0.5, a2=0.7)      # the controller's wrong model
    controller = RobustInverseDynamics(model, Kp=[49, 68], Kd=[15, 28], rho_law=AdaptiveRho(1000))
    result = simulate(plant, controller, seed_reference(), t_final=10.0)
    result.metrics()["late_max_error"]

The names are loaded on first use (:mod:`robustarm.lazy`), so ``import robustarm`` and the
command line's ``--help`` do not pay for matplotlib, scipy, Pinocchio and sympy up front.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.lazy import lazy_face

if TYPE_CHECKING:
    from robustarm.config import ConfigError, ExperimentConfig, load_experiment
    from robustarm.config.builders import Experiment, build
    from robustarm.control import (
        AdaptiveRho,
        BoundRho,
        ComputedTorque,
        FixedRho,
        RobustInverseDynamics,
        lyapunov_matrix,
    )
    from robustarm.hardware import Actuators, Disturbance, PayloadChange, Sensors
    from robustarm.models import (
        Friction,
        Model,
        TwoLinkArm,
        TwoLinkParams,
        forward_dynamics,
        inverse_dynamics,
    )
    from robustarm.plant import Plant
    from robustarm.result import Result
    from robustarm.simulate import SimulationOptions, run_simulation, simulate
    from robustarm.trajectories import Hold, Quintic, Reference, Sinusoid, seed_reference
    from robustarm.workflows.run import run_experiment
    from robustarm.workflows.tune import load_tuning, tune

__version__ = "0.1.0"

# Each public name and the module that defines it.
_HOMES: dict[str, str] = {
    "ConfigError": "robustarm.config",
    "ExperimentConfig": "robustarm.config",
    "load_experiment": "robustarm.config",
    "Experiment": "robustarm.config.builders",
    "build": "robustarm.config.builders",
    "AdaptiveRho": "robustarm.control",
    "BoundRho": "robustarm.control",
    "ComputedTorque": "robustarm.control",
    "FixedRho": "robustarm.control",
    "RobustInverseDynamics": "robustarm.control",
    "lyapunov_matrix": "robustarm.control",
    "Actuators": "robustarm.hardware",
    "Disturbance": "robustarm.hardware",
    "PayloadChange": "robustarm.hardware",
    "Sensors": "robustarm.hardware",
    "Friction": "robustarm.models",
    "Model": "robustarm.models",
    "TwoLinkArm": "robustarm.models",
    "TwoLinkParams": "robustarm.models",
    "forward_dynamics": "robustarm.models",
    "inverse_dynamics": "robustarm.models",
    "Plant": "robustarm.plant",
    "Result": "robustarm.result",
    "SimulationOptions": "robustarm.simulate",
    "run_simulation": "robustarm.simulate",
    "simulate": "robustarm.simulate",
    "Hold": "robustarm.trajectories",
    "Quintic": "robustarm.trajectories",
    "Reference": "robustarm.trajectories",
    "Sinusoid": "robustarm.trajectories",
    "seed_reference": "robustarm.trajectories",
    "run_experiment": "robustarm.workflows.run",
    "load_tuning": "robustarm.workflows.tune",
    "tune": "robustarm.workflows.tune",
}

# Literal, for linters and type checkers; tests/test_face.py checks it names _HOMES' keys.
__all__ = [
    "Actuators",
    "AdaptiveRho",
    "BoundRho",
    "ComputedTorque",
    "ConfigError",
    "Disturbance",
    "Experiment",
    "ExperimentConfig",
    "FixedRho",
    "Friction",
    "Hold",
    "Model",
    "PayloadChange",
    "Plant",
    "Quintic",
    "Reference",
    "Result",
    "RobustInverseDynamics",
    "Sensors",
    "SimulationOptions",
    "Sinusoid",
    "TwoLinkArm",
    "TwoLinkParams",
    "__version__",
    "build",
    "forward_dynamics",
    "inverse_dynamics",
    "load_experiment",
    "load_tuning",
    "lyapunov_matrix",
    "run_experiment",
    "run_simulation",
    "seed_reference",
    "simulate",
    "tune",
]


lazy_face(__name__, _HOMES)
