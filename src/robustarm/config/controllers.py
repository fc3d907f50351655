"""The registry of controllers a file can name: each ``[controller] type`` with its table, the
function that builds the law from it and example tables for the conformance suite.

This is the one list of controllers. The schema's ``ControllerConfig`` (what the reader accepts
and names in its messages), :func:`robustarm.config.builders.build_controller` and
``tests/control/test_conformance.py`` all read :data:`CONTROLLERS`; adding a controller is one
:class:`ControllerEntry` here (the checklist is in :mod:`robustarm.control.base`).
Each table is a frozen dataclass whose annotations the reader reads the TOML value as; the
docstrings and comments give the units.
"""

from __future__ import annotations

import typing
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, Protocol, Union

import numpy as np

from robustarm.control.adrc import ADRC
from robustarm.control.base import Controller
from robustarm.control.computed_torque import ComputedTorque
from robustarm.control.disturbance_observer import DisturbanceObserver
from robustarm.control.gains import (
    ConstantGain,
    Gain,
    NonlinearDerivativeGain,
    NonlinearProportionalGain,
)
from robustarm.control.pd_gravity import PDGravity
from robustarm.control.pd_plus import PDPlus
from robustarm.control.pid import PIDGravity
from robustarm.control.rho import AdaptiveRho, BoundRho, FixedRho, RhoLaw
from robustarm.control.robust import RobustInverseDynamics
from robustarm.control.sliding_mode import SlidingMode
from robustarm.control.slotine_li import SlotineLi
from robustarm.control.super_twisting import SuperTwisting
from robustarm.models.base import Model

Matrix = tuple[float, ...] | tuple[tuple[float, ...], ...]  # (n,) a diagonal, or (n, n)


@dataclass(frozen=True)
class ControllerEntry:
    """One controller: ``table`` is its ``[controller]`` table (a frozen dataclass with
    ``type: Literal[name]``), ``build(table, model)`` the law on the controller's model, and
    ``examples`` tables for the seed's two-link arm that the conformance suite runs (one per
    variant worth checking: each ρ law, each kind of gain)."""

    name: str
    table: type
    build: Callable[[Any, Model], Controller]
    examples: tuple[Any, ...]
    description: str

    def __post_init__(self) -> None:
        tag = typing.get_args(typing.get_type_hints(self.table)["type"])
        if tag != (self.name,):
            raise TypeError(f"{self.table.__name__}.type is {tag}: expected ({self.name!r},)")
        if not self.examples or not all(isinstance(e, self.table) for e in self.examples):
            raise TypeError(f"{self.name}: expected at least one example {self.table.__name__}")


# -- computed torque (§3.1) ----------------------------------------------------------------------


@dataclass(frozen=True)
class ComputedTorqueConfig:
    type: Literal["computed_torque"]
    Kp: Matrix  # K_P of eq. 3.9 [1/s²]: a diagonal (n,) or a matrix (n, n)
    Kd: Matrix  # K_D of eq. 3.9 [1/s]: a diagonal (n,) or a matrix (n, n)


def _computed_torque(c: ComputedTorqueConfig, model: Model) -> Controller:
    return ComputedTorque(model, np.asarray(c.Kp), np.asarray(c.Kd))


# -- the robust law and its ρ (§3.2) -------------------------------------------------------------


@dataclass(frozen=True)
class FixedRhoConfig:
    type: Literal["fixed"]
    value: float  # ρ, the robust term's magnitude (eq. 3.26) [rad/s²]


@dataclass(frozen=True)
class BoundRhoConfig:
    """ρ of eq. 3.34 from the bounds α, Q_M, Φ, B_M."""

    type: Literal["bound"]
    alpha: float  # α of eq. 3.30, the bound on ‖I − B⁻¹B̂‖, 0 ≤ α < 1 [1]
    Q_M: float  # the bound on ‖q̈_d‖ (eq. 3.29) [rad/s²]
    Phi: float  # Φ, the bound on ‖ñ‖ (eq. 3.31) [N·m]
    B_M: float  # the bound on ‖B⁻¹‖ (eq. 3.32) [1/(kg·m²)]


@dataclass(frozen=True)
class AdaptiveRhoConfig:
    """The seed's online ρ: ρ̇ = rate while V̇ > 0, with the options of docs/rho_laws.md.

    dead_zone: adapt only while ‖z‖ >= dead_zone (‖z‖'s unit; e.g. epsilon); vdot_threshold:
    only while V̇ > it; leakage σ [1/s]: ρ̇ = rate·[adapt] − σ(ρ − rho0); rho_max: the bound ρ
    is clamped to (omitted: none). The defaults are the seed's law.
    """

    type: Literal["adaptive"]
    rate: float  # K of ρ̇ = K while V̇ > 0 [rad/s³]
    rho0: float = 0.0  # ρ(0) [rad/s²]
    dead_zone: float = 0.0  # adapt only while ‖z‖ >= dead_zone (‖z‖'s unit)
    vdot_threshold: float = 0.0  # adapt only while V̇ > vdot_threshold (V̇'s unit)
    leakage: float = 0.0  # σ of ρ̇ = K·[adapt] − σ(ρ − rho0) [1/s]
    rho_max: float | None = None  # a TOML float must be finite, so "no bound" is no key


RhoConfig = FixedRhoConfig | BoundRhoConfig | AdaptiveRhoConfig


@dataclass(frozen=True)
class RobustConfig:
    """The robust unit-vector law of §3.2; P defaults to the identity."""

    type: Literal["robust"]
    Kp: Matrix  # K_P [1/s²]: a diagonal (n,) or a matrix (n, n)
    Kd: Matrix  # K_D [1/s]: a diagonal (n,) or a matrix (n, n)
    rho: RhoConfig  # how ρ is chosen: fixed, from the bounds (eq. 3.34) or online
    P: tuple[tuple[float, ...], ...] | None = None  # (2n, 2n) of eq. 3.24; omitted: identity
    epsilon: float = 0.0  # the boundary layer ε of eq. 3.41 (‖z‖'s unit; 0: the unit vector)
    # where V̇ comes from: the plant's q̈, a difference of V, or a filtered difference
    vdot_source: Literal["plant_acceleration", "difference", "filtered_difference"] = (
        "plant_acceleration"
    )
    vdot_filter_time: float = 0.005  # τ_f [s] of "filtered_difference" (RobustInverseDynamics')


def build_rho(config: RhoConfig) -> RhoLaw:
    match config:
        case FixedRhoConfig():
            return FixedRho(config.value)
        case BoundRhoConfig():
            return BoundRho(alpha=config.alpha, Q_M=config.Q_M, Phi=config.Phi, B_M=config.B_M)
        case AdaptiveRhoConfig():
            try:
                return AdaptiveRho(
                    rate=config.rate,
                    rho0=config.rho0,
                    dead_zone=config.dead_zone,
                    vdot_threshold=config.vdot_threshold,
                    leakage=config.leakage,
                    rho_max=float("inf") if config.rho_max is None else config.rho_max,
                )
            except ValueError as exc:  # AdaptiveRho names the field; the file's key is rho.<field>
                raise ValueError(f"rho.{exc}") from None
    raise AssertionError(config)


def _robust(c: RobustConfig, model: Model) -> Controller:
    return RobustInverseDynamics(
        model,
        np.asarray(c.Kp),
        np.asarray(c.Kd),
        build_rho(c.rho),
        P=None if c.P is None else np.asarray(c.P),
        epsilon=c.epsilon,
        vdot_source=c.vdot_source,
        vdot_filter_time=c.vdot_filter_time,
    )


# -- PD+ (§3.3) ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class ConstantGainConfig:
    """A constant gain (linear PD+): a diagonal or a full symmetric matrix."""

    type: Literal["constant"]
    matrix: Matrix  # a diagonal (n,) or a symmetric matrix (n, n) [N·m/rad or N·m·s/rad]


@dataclass(frozen=True)
class NonlinearKpConfig:
    """K_p,ii = k_i / (c_i + |q̃_i|) (eq. 3.98), plus constant off-diagonal terms (eq. 3.54)."""

    type: Literal["nonlinear"]
    k: tuple[float, ...] = (194.2, 74.3)  # (n,) k_i [N·m]
    c: tuple[float, ...] = (0.2, 0.2)  # (n,) c_i [rad]
    off_diagonal: tuple[tuple[float, ...], ...] | None = None  # (n, n) [N·m/rad]; omitted: 0


@dataclass(frozen=True)
class NonlinearKdConfig:
    """K_d,ii = h_i / ((r_i + |q̃_i|)(1 + s_i |q̃̇_i|)) (eq. 3.99)."""

    type: Literal["nonlinear"]
    h: tuple[float, ...] = (74.4, 7.6)  # (n,) h_i [N·m·s]
    r: tuple[float, ...] = (0.5, 0.1)  # (n,) r_i [rad]
    s: tuple[float, ...] = (0.07, 0.07)  # (n,) s_i [s/rad]


@dataclass(frozen=True)
class PDPlusConfig:
    """The PD+ law of §3.3; the seed's nonlinear gains (eq. 3.98–3.99) by default."""

    type: Literal["pd_plus"]
    # K_p(q̃): the seed's nonlinear gain (eq. 3.98) or a constant matrix
    Kp: NonlinearKpConfig | ConstantGainConfig = field(
        default_factory=lambda: NonlinearKpConfig(type="nonlinear")
    )
    # K_d(q̃, q̃̇): the seed's nonlinear gain (eq. 3.99) or a constant matrix
    Kd: NonlinearKdConfig | ConstantGainConfig = field(
        default_factory=lambda: NonlinearKdConfig(type="nonlinear")
    )


def build_gain(config: NonlinearKpConfig | NonlinearKdConfig | ConstantGainConfig) -> Gain:
    match config:
        case ConstantGainConfig():
            return ConstantGain(config.matrix)  # type: ignore[arg-type]
        case NonlinearKpConfig():
            return NonlinearProportionalGain(config.k, config.c, config.off_diagonal)
        case NonlinearKdConfig():
            return NonlinearDerivativeGain(config.h, config.r, config.s)
    raise AssertionError(config)


def _pd_plus(c: PDPlusConfig, model: Model) -> Controller:
    return PDPlus(model, build_gain(c.Kp), build_gain(c.Kd))


# -- the baselines -------------------------------------------------------------------------------


@dataclass(frozen=True)
class PDGravityConfig:
    """PD with gravity compensation, u = K_P q̃ + K_D q̃̇ + ĝ(q) (a baseline)."""

    type: Literal["pd_gravity"]
    Kp: Matrix  # K_P [N·m/rad]: a diagonal (n,) or a matrix (n, n)
    Kd: Matrix  # K_D [N·m·s/rad]: a diagonal (n,) or a matrix (n, n)


def _pd_gravity(c: PDGravityConfig, model: Model) -> Controller:
    return PDGravity(model, np.asarray(c.Kp), np.asarray(c.Kd))


@dataclass(frozen=True)
class SlidingModeConfig:
    """Slotine's sliding mode with a saturation layer: s = q̃̇ + Λq̃, switching gains k, widths φ."""

    type: Literal["sliding_mode"]
    Lambda: tuple[float, ...]  # (n,) Λ of s = q̃̇ + Λq̃ [1/s]
    Kd: Matrix  # the gain on s [N·m·s/rad]: a diagonal (n,) or a matrix (n, n)
    k: tuple[float, ...]  # (n,) switching gains [N·m]
    phi: tuple[float, ...]  # (n,) saturation-layer widths φ [rad/s]


def _sliding_mode(c: SlidingModeConfig, model: Model) -> Controller:
    return SlidingMode(
        model, np.asarray(c.Lambda), np.asarray(c.Kd), np.asarray(c.k), np.asarray(c.phi)
    )


@dataclass(frozen=True)
class SuperTwistingConfig:
    """Super-twisting sliding mode (continuous, no boundary layer): s = q̃̇ + Λq̃,
    u = B̂q̈_r + Ĉq̇_r + ĝ + k₁|s|^½ sgn(s) + v, v̇ = k₂ sgn(s)."""

    type: Literal["super_twisting"]
    Lambda: tuple[float, ...]  # (n,) Λ of s = q̃̇ + Λq̃ [1/s]
    k1: tuple[float, ...]  # (n,) gains on |s|^½ sgn(s) [N·m·(s/rad)^½]
    k2: tuple[float, ...]  # (n,) gains of v̇ = k₂ sgn(s) [N·m/s]


def _super_twisting(c: SuperTwistingConfig, model: Model) -> Controller:
    return SuperTwisting(model, np.asarray(c.Lambda), np.asarray(c.k1), np.asarray(c.k2))


@dataclass(frozen=True)
class DisturbanceObserverConfig:
    """Computed torque with a momentum-based disturbance observer: u = B̂ y + n̂ − r,
    y = q̈_d + K_D q̃̇ + K_P q̃, ṙ = K_O (τ_δ − r) from q and q̇ alone."""

    type: Literal["disturbance_observer"]
    Kp: Matrix  # K_P [1/s²]: a diagonal (n,) or a matrix (n, n)
    Kd: Matrix  # K_D [1/s]
    K_O: tuple[float, ...]  # (n,) the observer's bandwidths [1/s]


def _disturbance_observer(c: DisturbanceObserverConfig, model: Model) -> Controller:
    return DisturbanceObserver(model, np.asarray(c.Kp), np.asarray(c.Kd), np.asarray(c.K_O))


@dataclass(frozen=True)
class ADRCConfig:
    """Active disturbance rejection control: a linear extended state observer per joint
    (bandwidth omega_o), a PD on its estimates (bandwidth omega_c), input gains b0."""

    type: Literal["adrc"]
    omega_c: tuple[float, ...]  # (n,) controller bandwidths ω_c [rad/s]: k_p = ω_c², k_d = 2ω_c
    omega_o: tuple[float, ...]  # (n,) observer bandwidths ω_o [rad/s] (≈ 3–10 ω_c)
    b0: tuple[float, ...] = ()  # (n,) input gains [1/(kg·m²)]; default 1 / diag(B̂(0))


def _adrc(c: ADRCConfig, model: Model) -> Controller:
    return ADRC(model, np.asarray(c.omega_c), np.asarray(c.omega_o),
                np.asarray(c.b0) if c.b0 else None)  # fmt: skip


@dataclass(frozen=True)
class SlotineLiConfig:
    """Slotine–Li adaptive control with the model's regressor; Gamma : one gain per parameter;
    torque_limit : the drives' limits [N·m] it knows, for anti-windup (default none)."""

    type: Literal["slotine_li"]
    Lambda: tuple[float, ...]  # (n,) Λ of s = q̃̇ + Λq̃ [1/s]
    Kd: Matrix  # the gain on s [N·m·s/rad]: a diagonal (n,) or a matrix (n, n)
    Gamma: tuple[float, ...]  # one adaptation gain per parameter of the model's regressor
    torque_limit: tuple[float, ...] = ()  # (n,) the drives' limits [N·m], for anti-windup


def _slotine_li(c: SlotineLiConfig, model: Model) -> Controller:
    return SlotineLi(
        model, np.asarray(c.Lambda), np.asarray(c.Kd), np.asarray(c.Gamma), c.torque_limit
    )


@dataclass(frozen=True)
class PIDGravityConfig:
    """PID with gravity compensation, u = K_P q̃ + K_I ∫q̃ dt + K_D q̃̇ + ĝ(q) (a baseline);
    Ki may be zero (then it is PD with gravity compensation)."""

    type: Literal["pid_gravity"]
    Kp: Matrix  # K_P [N·m/rad]: a diagonal (n,) or a matrix (n, n)
    Ki: Matrix  # K_I [N·m/(rad·s)]; zero: PD with gravity compensation
    Kd: Matrix  # K_D [N·m·s/rad]: a diagonal (n,) or a matrix (n, n)


def _pid_gravity(c: PIDGravityConfig, model: Model) -> Controller:
    return PIDGravity(model, np.asarray(c.Kp), np.asarray(c.Ki), np.asarray(c.Kd))


# -- the registry --------------------------------------------------------------------------------

_KP, _KD = (49.0, 68.0), (15.0, 28.0)  # the seed's gains of §3.2.2, for the examples

CONTROLLERS: dict[str, ControllerEntry] = {
    entry.name: entry
    for entry in (
        ControllerEntry(
            "computed_torque",
            ComputedTorqueConfig,
            _computed_torque,
            (ComputedTorqueConfig("computed_torque", _KP, _KD),),
            "inverse dynamics on the controller's model, eq. 3.5–3.11",
        ),
        ControllerEntry(
            "robust",
            RobustConfig,
            _robust,
            (
                RobustConfig("robust", _KP, _KD, FixedRhoConfig("fixed", 16.0)),
                RobustConfig("robust", _KP, _KD, BoundRhoConfig("bound", 0.3, 5.0, 100.0, 0.2)),
                RobustConfig("robust", _KP, _KD, AdaptiveRhoConfig("adaptive", 1000.0)),
                RobustConfig(
                    "robust",
                    _KP,
                    _KD,
                    AdaptiveRhoConfig("adaptive", 15.0),
                    vdot_source="difference",
                ),
                RobustConfig(
                    "robust", _KP, _KD, AdaptiveRhoConfig("adaptive", 1000.0), epsilon=0.07
                ),
            ),
            "the unit-vector law w = ρ z/‖z‖ with fixed, bound-based or online ρ, §3.2",
        ),
        ControllerEntry(
            "pd_plus",
            PDPlusConfig,
            _pd_plus,
            (
                PDPlusConfig("pd_plus"),
                PDPlusConfig(
                    "pd_plus",
                    ConstantGainConfig("constant", _KP),
                    ConstantGainConfig("constant", _KD),
                ),
            ),
            "PD+ with the seed's nonlinear gains, §3.3",
        ),
        ControllerEntry(
            "pd_gravity",
            PDGravityConfig,
            _pd_gravity,
            (PDGravityConfig("pd_gravity", (2500.0, 1000.0), (500.0, 200.0)),),
            "PD with gravity compensation (a baseline)",
        ),
        ControllerEntry(
            "sliding_mode",
            SlidingModeConfig,
            _sliding_mode,
            (
                SlidingModeConfig(
                    "sliding_mode", (5.0, 5.0), (500.0, 200.0), (300.0, 100.0), (0.2, 0.2)
                ),
            ),
            "sliding mode with a saturation layer (a baseline)",
        ),
        ControllerEntry(
            "super_twisting",
            SuperTwistingConfig,
            _super_twisting,
            (SuperTwistingConfig("super_twisting", (10.0, 10.0), (60.0, 25.0), (600.0, 250.0)),),
            "super-twisting sliding mode, continuous, no boundary layer (a baseline)",
        ),
        ControllerEntry(
            "disturbance_observer",
            DisturbanceObserverConfig,
            _disturbance_observer,
            (
                DisturbanceObserverConfig(
                    "disturbance_observer", (49.0, 68.0), (15.0, 28.0), (50.0, 50.0)
                ),
            ),
            "computed torque with a momentum-based disturbance observer (a baseline)",
        ),
        ControllerEntry(
            "adrc",
            ADRCConfig,
            _adrc,
            (ADRCConfig("adrc", (8.0, 8.0), (40.0, 40.0)),),
            "active disturbance rejection control, an extended state observer per joint "
            "(a baseline)",
        ),
        ControllerEntry(
            "slotine_li",
            SlotineLiConfig,
            _slotine_li,
            (SlotineLiConfig("slotine_li", (5.0, 5.0), (500.0, 200.0), (50.0,) * 8),),
            "Slotine–Li adaptive control on the model's regressor (a baseline)",
        ),
        ControllerEntry(
            "pid_gravity",
            PIDGravityConfig,
            _pid_gravity,
            (PIDGravityConfig("pid_gravity", (2500.0, 1000.0), (500.0, 200.0), (500.0, 200.0)),),
            "PID with gravity compensation (a baseline)",
        ),
    )
}


class ControllerTable(Protocol):
    """What every ``[controller]`` table has (for the type checker; the reader uses the union)."""

    @property
    def type(self) -> str: ...


if TYPE_CHECKING:
    ControllerConfig = ControllerTable
else:  # the tables of the registry, as the tagged union the reader picks from by ``type``
    ControllerConfig = Union[tuple(entry.table for entry in CONTROLLERS.values())]  # noqa: UP007


def build_controller_from(table: Any, model: Model) -> Controller:
    """The law ``table`` describes on the controller's ``model``; ValueError for a table whose
    type is not registered, naming the registered ones."""
    name = getattr(table, "type", None)
    entry = CONTROLLERS.get(name) if isinstance(name, str) else None
    if entry is None or not isinstance(table, entry.table):
        raise ValueError(
            f"type = {name!r}: unknown controller; expected one of "
            + ", ".join(map(repr, CONTROLLERS))
        )
    return entry.build(table, model)
