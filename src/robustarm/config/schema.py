"""The experiment file's schema: one frozen dataclass per TOML table, validated on creation.

Where a table is exactly a domain class's fields (``[actuators]``, ``[disturbance]``), the
schema is that class itself, so a field is defined once.

Each field's annotation is also what :func:`robustarm.config.reader.parse_section` reads the
TOML value as; comments and docstrings give the units.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

# The [controller] tables are the controller registry's (one entry per law); re-exported here.
from robustarm.config.controllers import (
    AdaptiveRhoConfig,
    BoundRhoConfig,
    ComputedTorqueConfig,
    ConstantGainConfig,
    ControllerConfig,
    FixedRhoConfig,
    NonlinearKdConfig,
    NonlinearKpConfig,
    PDGravityConfig,
    PDPlusConfig,
    RhoConfig,
    RobustConfig,
    SlidingModeConfig,
    SlotineLiConfig,
)
from robustarm.hardware import Actuators, Disturbance

# --- the schema -------------------------------------------------------------------------------


@dataclass(frozen=True)
class FrictionConfig:
    """Joint friction of eq. 2.48: viscous F_v [N·m·s/rad] and Coulomb F_s [N·m], per joint."""

    viscous: tuple[float, ...] = ()  # (n,) F_v [N·m·s/rad]
    coulomb: tuple[float, ...] = ()  # (n,) F_s [N·m]


@dataclass(frozen=True)
class MujocoConfig:
    """What MuJoCo adds to a MuJoCo plant (``plant.engine = "mujoco"``), per joint (empty: 0):
    joint damping [N·m·s/rad], dry friction loss [N·m] (MuJoCo's frictionloss, solved as a
    constraint) and armature [kg·m²] (added to the tree's own); and where MuJoCo's model comes
    from: ``source = "tree"``, the MJCF written from the tree robustarm holds (any tree plant,
    its payload and locked joints included), or ``"urdf"``, the plant's URDF file read by
    MuJoCo's own URDF parser and compiler (no payload, no locked joints; geometry dropped)."""

    source: Literal["tree", "urdf"] = "tree"  # MJCF from robustarm's tree, or MuJoCo's URDF reader
    damping: tuple[float, ...] = ()  # (n,) joint damping [N·m·s/rad]
    frictionloss: tuple[float, ...] = ()  # (n,) MuJoCo's dry friction [N·m]
    armature: tuple[float, ...] = ()  # (n,) rotor inertia [kg·m²], added to the tree's


@dataclass(frozen=True)
class BodyConfig:
    """A rigid body fixed in a joint's frame: mass [kg], centre of mass [m], inertia about the
    centre of mass [kg·m²] (3 values for a diagonal tensor, or a 3×3 matrix)."""

    mass: float  # [kg]
    com: tuple[float, ...] = (0.0, 0.0, 0.0)  # the centre of mass in the joint's frame [m]
    # about the centre of mass [kg·m²]: 3 values (a diagonal tensor) or a 3×3 matrix
    inertia: tuple[float, ...] | tuple[tuple[float, ...], ...] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ChainJointConfig:
    """One joint of a programmatic chain: its frame at q = 0 in the parent's (xyz [m], URDF
    roll-pitch-yaw [rad]), axis, bodies, and its motor (rotor inertia [kg·m²], gear ratio)."""

    name: str  # the joint's name (targets of [[model.changes]])
    kind: Literal["revolute", "prismatic"] = "revolute"  # q in rad or in m
    axis: tuple[float, ...] = (0.0, 0.0, 1.0)  # the joint's axis in its frame (a unit vector)
    xyz: tuple[float, ...] = (0.0, 0.0, 0.0)  # the frame's origin in the parent's [m]
    rpy: tuple[float, ...] = (0.0, 0.0, 0.0)  # the frame's URDF roll-pitch-yaw [rad]
    bodies: tuple[BodyConfig, ...] = ()  # the rigid bodies fixed in this joint's frame
    rotor_inertia: float = 0.0  # the motor's rotor inertia I_m [kg·m²]
    gear_ratio: float = 0.0  # k_r: the armature is k_r² I_m (0: no motor)


@dataclass(frozen=True)
class ChainConfig:
    """A serial chain built joint by joint (``[[plant.chain.joints]]``), computed by Pinocchio.

    gravity : g_0 [m/s²]; tip_xyz : the tip frame in the last joint's frame [m] (payloads).
    """

    joints: tuple[ChainJointConfig, ...]  # base to tip, each in its parent's frame
    gravity: tuple[float, ...] = (0.0, 0.0, -9.81)
    tip_xyz: tuple[float, ...] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class PayloadChangeConfig:
    """A grasp (``[plant.payload_change]``): from ``time`` [s] on the plant carries ``payload``
    [kg] at the tip instead of plant.payload (the new total, not an increment). The switch is
    at the first sample t_k >= time; the controller's model keeps the payload it had."""

    time: float  # when the grasp happens [s]
    payload: float  # the new total payload at the tip [kg]


@dataclass(frozen=True)
class PlantConfig:
    """The true arm.

    robot : a built-in robot (``robustarm robots`` lists them); ignored when ``urdf`` or
    ``chain`` is set. chain : a programmatic chain (``[[plant.chain.joints]]``).
    urdf : a URDF file (relative paths are relative to the experiment file), with
    ``locked_joints`` held at zero and ``tip_frame`` carrying the payload.
    params : overrides of a closed-form robot's parameters (defaults: the seed's values).
    payload : a point mass at the tip [kg] (§3.3). payload_change : a grasp later in the run.
    friction acts in the plant only (the model has its own, [model.friction]).
    balance_inertia : the URDF's links whose inertia no rigid body has (principal moments that
    break the triangle inequality, a tensor not positive semidefinite) get their principal
    moments replaced by their mean, with a warning naming each (MuJoCo's ``balanceinertia``);
    without it such a plant is refused.
    engine : ``"robustarm"`` (its forward dynamics and RK4) or ``"mujoco"``: the same tree
    compiled and stepped by MuJoCo (a URDF or a built-in tree robot), with [plant.mujoco].
    """

    robot: str = "two_link"
    urdf: str | None = None
    chain: ChainConfig | None = None
    locked_joints: tuple[str, ...] = ()  # URDF joints held at zero (e.g. a gripper's fingers)
    tip_frame: str = ""  # the URDF frame that carries the payload (default: the last link's)
    params: dict[str, float] = field(default_factory=dict)
    friction: FrictionConfig = field(default_factory=FrictionConfig)  # the plant's, eq. 2.48
    payload: float = 0.0
    payload_change: PayloadChangeConfig | None = None
    balance_inertia: bool = False  # repair a URDF's inconsistent link inertias (see above)
    engine: Literal["robustarm", "mujoco"] = "robustarm"  # which physics steps the plant
    mujoco: MujocoConfig = field(default_factory=MujocoConfig)  # damping, frictionloss, armature


@dataclass(frozen=True)
class TreeChangeConfig:
    """One change to a rigid-body tree's parameters: ``new = old * value`` ("scale"),
    ``old + value`` ("offset") or ``value`` ("replace"). target : a joint name, or "*" for
    every joint; quantity : mass [kg], com [m], inertia [kg·m²], armature, joint_xyz [m]
    (a joint's placement) or frame_xyz [m] (a frame's, with target a frame name)."""

    target: str
    # mass (kg), com (m), inertia (kg·m²), armature (kg·m²), joint_xyz (m) or frame_xyz (m)
    quantity: Literal["mass", "com", "inertia", "armature", "joint_xyz", "frame_xyz"]
    operation: Literal["scale", "offset", "replace"]  # new = old·value, old + value, value
    value: float | tuple[float, ...] | tuple[tuple[float, ...], ...]  # in the quantity's unit


@dataclass(frozen=True)
class ModelConfig:
    """The controller's model: the plant's parameters with ``params`` changed.

    com : how a changed link length moves the centre of mass. ``"lengths_only"`` keeps every
    l_i (the literal reading of the seed's â1 = 0.5, â2 = 0.7; a2 then does not enter
    eq. 2.69); ``"midpoint"`` puts each centre of mass at the middle of its link, l̂_i = â_i / 2.
    friction : the model's friction; by default the model assumes none.
    payload : the tip payload the model assumes [kg]; by default the plant's (a known payload).
    robot : another built-in robot as the model (e.g. the SCARA's wrong tree); by default the
    plant's robot, starting from the plant's parameters.
    changes : changes to a rigid-body tree's inertial or geometric parameters (the wrong tree).
    file : a model from a file (relative to the experiment file): a URDF, the model's tree; or
    a TOML file whose ``[model]`` table (e.g. the one ``robustarm identify`` writes) this table
    starts from, its keys here overriding the file's.
    """

    # the closed-form parameters that differ from the plant's, each in its unit (a1 in m, ...)
    params: dict[str, float] = field(default_factory=dict)
    com: Literal["lengths_only", "midpoint"] = "lengths_only"
    friction: FrictionConfig = field(default_factory=FrictionConfig)
    payload: float | None = None
    robot: str | None = None
    changes: tuple[TreeChangeConfig, ...] = ()
    file: str | None = None


@dataclass(frozen=True)
class RaisedCosineConfig:
    """q_d = start + amplitude (1 − cos(omega t)); the seed's references (§3.2.2)."""

    type: Literal["raised_cosine"]
    start: tuple[float, ...]  # (n,) q_d(0) [rad or m]
    amplitude: tuple[float, ...]  # (n,) [rad or m]
    omega: tuple[float, ...]  # (n,) [rad/s]


@dataclass(frozen=True)
class SinusoidConfig:
    """q_d = offset + amplitude cos(omega t + phase) [rad, rad/s]."""

    type: Literal["sinusoid"]
    offset: tuple[float, ...]  # (n,) [rad or m]
    amplitude: tuple[float, ...]  # (n,) [rad or m]
    omega: tuple[float, ...]  # (n,) [rad/s]
    phase: tuple[float, ...] | None = None  # (n,) [rad]; omitted: zeros


@dataclass(frozen=True)
class QuinticConfig:
    """Rest-to-rest quintic segments through ``points`` at ``times`` [s]."""

    type: Literal["quintic"]
    times: tuple[float, ...]  # (K,) increasing [s]
    points: tuple[tuple[float, ...], ...]  # (K, n) the positions at those times [rad or m]


@dataclass(frozen=True)
class HoldConfig:
    """A constant set point."""

    type: Literal["hold"]
    position: tuple[float, ...]  # (n,) [rad or m]


@dataclass(frozen=True)
class FourierConfig:
    """q_i = offset_i + Σ_l sine_il sin(l ω t) + cosine_il cos(l ω t) (``robustarm excite``)."""

    type: Literal["fourier"]
    omega: float  # the fundamental ω [rad/s]
    offset: tuple[float, ...]  # (n,) [rad or m]
    sine: tuple[tuple[float, ...], ...]  # (n, L) coefficients of sin(l ω t) [rad or m]
    cosine: tuple[tuple[float, ...], ...]  # (n, L) coefficients of cos(l ω t) [rad or m]


TrajectoryConfig = RaisedCosineConfig | SinusoidConfig | QuinticConfig | HoldConfig | FourierConfig


@dataclass(frozen=True)
class SimulationConfig:
    """Sampled-data loop settings, SI units. q0, dq0 default to zeros."""

    t_final: float = 10.0  # the run's length [s]
    dt_control: float = 1e-3  # T_s, the controller's sample period [s]
    substeps: int = 1  # RK4 steps of the plant per sample period
    q0: tuple[float, ...] | None = None  # (n,) the initial position [rad or m]; omitted: zeros
    dq0: tuple[float, ...] | None = None  # (n,) the initial velocity [rad/s or m/s]; omitted: 0
    divergence_bound: float = 1e6  # a run stops, flagged diverged, when max |x| exceeds this
    delay_samples: int = 0  # 1: the torque computed at t_k is applied over [t_{k+1}, t_{k+2})
    noise_seed: int = 0  # the seed of the sensors' noise (numpy.random.default_rng)


@dataclass(frozen=True)
class SensorsConfig:
    """What the controller reads (``[sensors]``; docs/conditions.md). Empty lists are off.

    noise_q : (n,) std of Gaussian position noise [rad]; noise_dq : (n,) std of the measured
    velocity's noise [rad/s]; resolution : (n,) encoder step [rad/count], e.g. "2*pi/2**16";
    velocity : "measured" (q̇ + noise) or "difference" ((q_k − q_{k−1}) / T_s of the readings).
    """

    noise_q: tuple[float, ...] = ()
    noise_dq: tuple[float, ...] = ()
    resolution: tuple[float, ...] = ()
    velocity: Literal["measured", "difference"] = "measured"


@dataclass(frozen=True)
class AnalysisConfig:
    """Ranges over which ``robustarm info`` evaluates the bounds of §3.2–3.3.

    Revolute joints span the whole torus on a grid of ``grid_points`` per joint. error_range,
    error_rate_range : |q̃_i| [rad] and |q̃̇_i| [rad/s] over which the PD+ gains' extreme values
    are taken (the seed's gains have no positive lower bound over all errors);
    velocity_range : |q̇_i| [rad/s] over which Φ = sup ‖ñ‖ is taken (eq. 3.31).
    """

    grid_points: int = 73  # grid points per revolute joint over [−π, π)
    error_range: float = 0.5  # |q̃_i| [rad] for the PD+ gains' extremes
    error_rate_range: float = 5.0  # |q̃̇_i| [rad/s] for the PD+ gains' extremes
    velocity_range: float = 5.0  # |q̇_i| [rad/s] over which Φ is taken (eq. 3.31)


@dataclass(frozen=True)
class ExperimentConfig:
    """One closed-loop experiment: plant, controller's model, trajectory, controller, loop;
    optionally sensors, actuators and a disturbance (absent: ideal)."""

    trajectory: TrajectoryConfig  # the reference q_d(t), chosen by its type
    controller: ControllerConfig  # the control law, chosen by its type
    name: str = "experiment"  # names the run in titles and tables
    notes: str = ""  # free text, copied into the figure notes
    plant: PlantConfig = field(default_factory=PlantConfig)  # the true arm
    model: ModelConfig = field(default_factory=ModelConfig)  # the controller's model
    simulation: SimulationConfig = field(default_factory=SimulationConfig)  # the loop
    analysis: AnalysisConfig = field(default_factory=AnalysisConfig)  # robustarm info's ranges
    sensors: SensorsConfig | None = None  # what the controller reads (absent: the exact state)
    # The domain classes are the schema where a table is exactly their fields (one definition).
    actuators: Actuators | None = None  # torque and rate limits (absent: none)
    disturbance: Disturbance | None = None  # an external torque (absent: none)


__all__ = [
    "AdaptiveRhoConfig",
    "AnalysisConfig",
    "BodyConfig",
    "BoundRhoConfig",
    "ChainConfig",
    "ChainJointConfig",
    "ComputedTorqueConfig",
    "ConstantGainConfig",
    "ControllerConfig",
    "ExperimentConfig",
    "FixedRhoConfig",
    "FrictionConfig",
    "HoldConfig",
    "ModelConfig",
    "NonlinearKdConfig",
    "NonlinearKpConfig",
    "PDGravityConfig",
    "PDPlusConfig",
    "PayloadChangeConfig",
    "PlantConfig",
    "QuinticConfig",
    "RaisedCosineConfig",
    "RhoConfig",
    "RobustConfig",
    "SensorsConfig",
    "SimulationConfig",
    "SinusoidConfig",
    "SlidingModeConfig",
    "SlotineLiConfig",
    "TrajectoryConfig",
    "TreeChangeConfig",
]
