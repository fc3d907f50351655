"""robustarm: trajectory-tracking control of robot manipulators with uncertain dynamic models.

The public API, in the order a study uses it::

    from robustarm import TwoLinkArm, Plant, RobustInverseDynamics, AdaptiveRho, simulate
    from robustarm.trajectories import seed_reference

    plant = Plant(TwoLinkArm())                       # the true arm (the seed's defaults)
    model = TwoLinkArm().replace(a1=0.5, a2=0.7)      # the controller's wrong model
    controller = RobustInverseDynamics(model, Kp=[49, 68], Kd=[15, 28], rho_law=AdaptiveRho(1000))
    result = simulate(plant, controller, seed_reference(), t_final=10.0)
    result.metrics()["late_max_error"]
"""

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
from robustarm.simulate import simulate
from robustarm.trajectories import Hold, Quintic, Reference, Sinusoid, seed_reference
from robustarm.workflows.run import run_experiment

__version__ = "0.1.0"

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
    "Sinusoid",
    "TwoLinkArm",
    "TwoLinkParams",
    "__version__",
    "build",
    "forward_dynamics",
    "inverse_dynamics",
    "load_experiment",
    "lyapunov_matrix",
    "run_experiment",
    "seed_reference",
    "simulate",
]
