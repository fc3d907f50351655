"""The standard modifications of the online-ρ law and V̇ from a filtered difference.

The seed's law ρ̇ = K while V̇ > 0 never lets ρ come down; with the boundary layer of eq. 3.41
V̇ > 0 keeps recurring inside the layer and ρ drifts upwards for as long as the run lasts. The
dead zone, leakage (σ-modification) and projection onto ρ_max of :class:`AdaptiveRho` stop the
drift (docs/rho_laws.md has the sources and the measured table). The 30 s runs below are the
seed's boundary-layer case (``seed_adaptive_k1000_eps007``: K = 1000, ε = 0.07), run compiled;
"late" is the last half of a run (:func:`robustarm.metrics.late_window`).
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from robustarm import AdaptiveRho, FixedRho, RobustInverseDynamics
from robustarm.cli import main
from robustarm.config import ConfigError, dump_experiment, load_experiment
from robustarm.config.builders import build
from robustarm.control.rho import adaptive_rho_step
from robustarm.experiments import bundled_experiments
from robustarm.fast import compiled_support
from robustarm.metrics import late_window
from robustarm.simulate import run_simulation, simulate

K, EPSILON = 1000.0, 0.07  # the seed's boundary-layer case
SEEN = {"xi_norm": 1.0, "z_norm": 1.0, "K_norm": 1.0, "dt": 1e-3}


@pytest.fixture(scope="module")
def seed_case():
    """The seed's boundary-layer experiment, built from its bundled file."""
    experiment = build(load_experiment(bundled_experiments()["seed_adaptive_k1000_eps007"]))
    assert experiment.controller.epsilon == EPSILON  # type: ignore[attr-defined]
    assert experiment.controller.rho_law == AdaptiveRho(K)  # type: ignore[attr-defined]
    return experiment


def _run(experiment, *, t_final: float = 30.0, engine: str = "compiled", **changes):
    controller = dataclasses.replace(experiment.controller, **changes)
    options = dataclasses.replace(experiment.options, t_final=t_final)
    result = run_simulation(
        experiment.plant, controller, experiment.trajectory, options, engine=engine
    )
    assert not result.diverged, result.message
    return result


# -- the update arithmetic ---------------------------------------------------------------------


def test_defaults_are_the_seeds_law() -> None:
    law = AdaptiveRho(K, rho0=2.0)
    assert law.update(2.0, Vdot=0.5, **SEEN) == 2.0 + K * 1e-3
    assert law.update(2.0, Vdot=-0.5, **SEEN) == 2.0
    assert law.update(2.0, Vdot=0.0, **SEEN) == 2.0  # V̇ > 0, strictly
    # z = 0 still adapts: the default dead zone (0) excludes nothing.
    assert law.update(2.0, Vdot=0.5, **{**SEEN, "z_norm": 0.0}) == 2.0 + K * 1e-3


def test_each_option_on_one_sample() -> None:
    dead = AdaptiveRho(K, dead_zone=EPSILON)
    assert dead.update(2.0, Vdot=1.0, **{**SEEN, "z_norm": 0.05}) == 2.0  # inside the layer
    assert dead.update(2.0, Vdot=1.0, **{**SEEN, "z_norm": EPSILON}) == 3.0  # ‖z‖ >= ε
    threshold = AdaptiveRho(K, vdot_threshold=0.1)
    assert threshold.update(2.0, Vdot=0.05, **SEEN) == 2.0
    assert threshold.update(2.0, Vdot=0.2, **SEEN) == 3.0
    # Leakage, explicit Euler: ρ_k = ρ_{k−1} + K T_s [adapt] − σ T_s (ρ_{k−1} − ρ0).
    leaky = AdaptiveRho(K, rho0=1.0, leakage=10.0)
    assert leaky.update(5.0, Vdot=-1.0, **SEEN) == pytest.approx(5.0 - 0.01 * 4.0, rel=1e-15)
    assert leaky.update(5.0, Vdot=1.0, **SEEN) == pytest.approx(5.0 + 1.0 - 0.04, rel=1e-15)
    # σ T_s > 1 would overshoot ρ0 (and diverge beyond 2): the leak factor is capped at 1.
    assert AdaptiveRho(K, rho0=1.0, leakage=5000.0).update(5.0, Vdot=-1.0, **SEEN) == 1.0
    assert AdaptiveRho(K, rho_max=2.5).update(2.0, Vdot=1.0, **SEEN) == 2.5
    # The kernel itself, positionally as the compiled loop calls it.
    assert adaptive_rho_step(K, 0.0, 0.0, 0.0, 0.0, math.inf, 7.0, 0.1, 1.0, 1e-3) == 8.0


@pytest.mark.parametrize(
    ("options", "field"),
    [
        ({"dead_zone": -0.1}, "dead_zone"),
        ({"dead_zone": math.inf}, "dead_zone"),
        ({"leakage": -1.0}, "leakage"),
        ({"leakage": math.nan}, "leakage"),
        ({"vdot_threshold": math.inf}, "vdot_threshold"),
        ({"rho_max": -1.0}, "rho_max"),
        ({"rho0": 5.0, "rho_max": 4.0}, "rho_max"),
        ({"rho_max": math.nan}, "rho_max"),
    ],
)
def test_bad_options_name_the_field(options: dict, field: str) -> None:
    with pytest.raises(ValueError, match=f"^{field} = "):
        AdaptiveRho(K, **options)


def test_bad_filter_time_names_the_field(seed_case) -> None:
    for bad in (0.0, -0.01, math.inf):
        with pytest.raises(ValueError, match=r"^vdot_filter_time = "):
            dataclasses.replace(
                seed_case.controller, vdot_source="filtered_difference", vdot_filter_time=bad
            )


# -- 30 s of the seed's boundary-layer case ------------------------------------------------------

# The options the docs' table measures, each chosen to stop the drift with the late error no
# worse than the seed's own law (docs/rho_laws.md): a dead zone well inside the layer
# (ε = 0.07 itself never lets ρ leave 0 here: see below), σ = 1/s (so ρ <= ρ0 + K/σ = 1000) and
# ρ_max = 1000.
OPTIONS = {
    "dead_zone": AdaptiveRho(K, dead_zone=0.001),
    "leakage": AdaptiveRho(K, leakage=1.0),
    "rho_max": AdaptiveRho(K, rho_max=1000.0),
}


@pytest.fixture(scope="module")
def long_runs(seed_case):
    laws = {
        "seed": AdaptiveRho(K),
        **OPTIONS,
        "dead_zone_epsilon": AdaptiveRho(K, dead_zone=EPSILON),
    }
    return {name: _run(seed_case, rho_law=law) for name, law in laws.items()}


def _late(result) -> tuple[float, float]:
    """(late max ‖z‖ / ε, late max |q̃| [rad])."""
    late = late_window(result.t)
    z = np.linalg.norm(result.signals["z"][late], axis=-1)
    return float(z.max() / EPSILON), float(np.abs(result.q_ref - result.q)[late].max())


def test_the_seeds_law_keeps_raising_rho(long_runs) -> None:
    rho = long_runs["seed"].signals["rho"]
    t = long_runs["seed"].t
    # Measured: ρ(15 s) = 5322, ρ(30 s) = 6938 rad/s², still rising after 20 s of a periodic
    # reference — and the layer's gain ρ/ε ≈ 1e5 then drives ‖z‖ out of the layer (measured
    # late max ‖z‖ = 1.21 ε, late max |q̃| = 0.0295 rad).
    assert rho[-1] > 5000 and rho[-1] > rho[np.searchsorted(t, 15.0)] + 1000
    z_over_eps, _ = _late(long_runs["seed"])
    assert z_over_eps > 0.5


@pytest.mark.parametrize("name", OPTIONS)
def test_each_option_bounds_rho_and_keeps_the_error_in_the_layer(long_runs, name: str) -> None:
    rho = long_runs[name].signals["rho"]
    seed_final = long_runs["seed"].signals["rho"][-1]
    # Measured final ρ: dead zone 480, leakage 227 (peak 845), ρ_max 1000; the seed's 6938.
    assert rho[-1] < seed_final / 5
    if name == "dead_zone":
        t = long_runs[name].t
        assert rho[-1] == rho[np.searchsorted(t, 20.0)]  # ρ has stopped: no drift left
    elif name == "leakage":
        assert rho.max() <= K / 1.0  # ρ̇ <= K − σ(ρ − ρ0) keeps ρ <= ρ0 + K/σ
    else:
        assert rho.max() == 1000.0
    # The late error, as a multiple of the layer: measured late max ‖z‖ = 0.014 ε (dead zone),
    # 0.015 ε (leakage), 0.008 ε (ρ_max); late max |q̃| = 0.028, 0.021, 0.017 rad (the seed's
    # law: 1.21 ε and 0.0295 rad). Asserted with a margin of about 3 and 1.4.
    z_over_eps, e_max = _late(long_runs[name])
    assert z_over_eps < 0.05
    assert e_max < 0.04


def test_a_dead_zone_as_wide_as_the_layer_never_adapts_here(long_runs) -> None:
    # On this case ‖z‖ >= ε only in the first 0.3 s, while V̇ < 0: ρ stays at ρ0 = 0, the law
    # is the wrong-model computed torque plus nothing, and the late error is 0.133 rad (measured).
    result = long_runs["dead_zone_epsilon"]
    assert np.all(result.signals["rho"] == 0.0)
    z_over_eps, e_max = _late(result)
    assert z_over_eps < 0.1 and 0.1 < e_max < 0.2


# -- the compiled engine -----------------------------------------------------------------------

COMPARED = {
    "dead_zone": {"rho_law": AdaptiveRho(K, dead_zone=0.001)},
    "vdot_threshold": {"rho_law": AdaptiveRho(K, vdot_threshold=1e-3)},
    "leakage": {"rho_law": AdaptiveRho(K, rho0=5.0, leakage=2.0)},
    "rho_max": {"rho_law": AdaptiveRho(K, rho_max=100.0)},
    "filtered_difference": {"vdot_source": "filtered_difference", "vdot_filter_time": 0.004},
    "all": {
        "rho_law": AdaptiveRho(
            K, rho0=5.0, dead_zone=0.001, vdot_threshold=1e-4, leakage=2.0, rho_max=150.0
        ),
        "vdot_source": "filtered_difference",
    },
}


def _close(a, b, tol: float = 1e-10) -> None:
    """Equal to ``tol`` relative to the series' scale (absolute near zero), as test_fast."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    np.testing.assert_array_less(np.abs(a - b), tol * max(1.0, float(np.abs(b).max())) + 1e-300)


@pytest.mark.slow
@pytest.mark.parametrize("name", COMPARED)
def test_compiled_equals_reference_with_each_option(seed_case, name: str) -> None:
    changes = COMPARED[name]
    controller = dataclasses.replace(seed_case.controller, **changes)
    assert compiled_support(seed_case.plant, controller) is None  # "auto" runs it compiled
    fast = _run(seed_case, t_final=2.0, **changes)
    ref = _run(seed_case, t_final=2.0, engine="reference", **changes)
    for key in ("q", "dq", "tau"):
        _close(getattr(fast, key), getattr(ref, key))
    assert fast.signals.keys() == ref.signals.keys()
    for key in ref.signals:
        _close(fast.signals[key], ref.signals[key])
    # The option changed the run within these 2 s, so the comparison exercised it.
    seed = _run(seed_case, t_final=2.0)
    assert not np.array_equal(fast.signals["rho"], seed.signals["rho"])


# -- V̇ without an acceleration sensor ------------------------------------------------------------


def test_difference_and_filtered_difference_match_the_plants_vdot(seed_case) -> None:
    # A fixed ρ: V̇ only feeds the log, so the three runs follow the same trajectory exactly.
    runs = {
        source: _run(seed_case, t_final=3.0, rho_law=FixedRho(16.0), vdot_source=source)
        for source in ("plant_acceleration", "difference", "filtered_difference")
    }
    plant = runs["plant_acceleration"]
    for run in runs.values():
        np.testing.assert_array_equal(run.q, plant.q)
    after = plant.t >= 0.2  # 40 τ_f after the filter started from V̇_f = 0
    scale = np.abs(plant.signals["Vdot"][after]).max()  # measured 9.9 (rad²/s)
    error = {
        source: np.abs(run.signals["Vdot"][after] - plant.signals["Vdot"][after]).max() / scale
        for source, run in runs.items()
    }
    # Measured: 0.22 % (the quotient is V̇ half a sample late) and 2.3 % (τ_f = 5 ms later).
    assert error["difference"] < 0.005
    assert error["filtered_difference"] < 0.05
    # The filter is the stated recursion on the logged V: V̇_f,k = a V̇_f,k−1 + (1 − a) ΔV/T_s.
    filtered = runs["filtered_difference"]
    a = math.exp(-1e-3 / seed_case.controller.vdot_filter_time)  # T_s = 1 ms, τ_f = 5 ms
    V, Vdot = filtered.signals["V"], filtered.signals["Vdot"]
    expected = a * Vdot[:-1] + (1 - a) * np.diff(V) / np.diff(filtered.t)
    np.testing.assert_allclose(Vdot[1:], expected, rtol=1e-9, atol=1e-12)
    assert Vdot[0] == 0.0


# -- experiment files --------------------------------------------------------------------------

TOML = """
name = "rho_options"
[model.params]
a1 = 0.5
a2 = 0.7
[trajectory]
type = "raised_cosine"
start = ["pi/4", "pi/2"]
amplitude = [0.5, 0.25]
omega = ["pi/2", "pi"]
[controller]
type = "robust"
Kp = [49, 68]
Kd = [15, 28]
epsilon = 0.07
vdot_source = "filtered_difference"
vdot_filter_time = "1/250"
[controller.rho]
type = "adaptive"
rate = 1000
rho0 = 1.0
dead_zone = "0.07/70"
vdot_threshold = 1e-4
leakage = 0.5
rho_max = 800
[simulation]
t_final = 0.2
"""


def _write(tmp_path, text: str):
    path = tmp_path / "exp.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_new_keys_build_the_right_objects_and_round_trip(tmp_path) -> None:
    config = load_experiment(_write(tmp_path, TOML))
    controller = build(config).controller
    assert isinstance(controller, RobustInverseDynamics)
    assert controller.rho_law == AdaptiveRho(
        1000.0, rho0=1.0, dead_zone=0.001, vdot_threshold=1e-4, leakage=0.5, rho_max=800.0
    )
    assert controller.vdot_source == "filtered_difference"
    assert controller.vdot_filter_time == pytest.approx(0.004, rel=1e-15)
    again = load_experiment(_write(tmp_path, dump_experiment(config)))
    assert again == config
    # No rho_max key: no bound (TOML floats must be finite here, so "none" is no key).
    unbounded = TOML.replace("rho_max = 800\n", "")
    law = build(load_experiment(_write(tmp_path, unbounded))).controller.rho_law  # type: ignore[attr-defined]
    assert law.rho_max == math.inf


@pytest.mark.parametrize(
    ("old", "new", "key"),
    [
        ('dead_zone = "0.07/70"', "dead_zone = -0.01", "controller: rho.dead_zone = -0.01"),
        ("leakage = 0.5", "leakage = -1", "controller: rho.leakage = -1"),
        ("leakage = 0.5", 'leakage = "fast"', "controller.rho.leakage"),
        ("vdot_threshold = 1e-4", "vdot_threshold = true", "controller.rho.vdot_threshold"),
        ("rho_max = 800", "rho_max = 0.5", "controller: rho.rho_max = 0.5"),
        ("rho_max = 800", "rho_max = inf", "controller.rho.rho_max"),
        ('vdot_filter_time = "1/250"', "vdot_filter_time = 0", "controller: vdot_filter_time = 0"),
        (
            'vdot_source = "filtered_difference"',
            'vdot_source = "filtered"',
            "controller.vdot_source = 'filtered'",
        ),
    ],
)
def test_bad_values_name_the_key(tmp_path, old: str, new: str, key: str) -> None:
    assert old in TOML
    with pytest.raises(ConfigError, match=re.escape(key)):
        build(load_experiment(_write(tmp_path, TOML.replace(old, new))))


def test_the_cli_exits_2_on_a_bad_value(tmp_path, capsys) -> None:
    path = _write(tmp_path, TOML.replace("leakage = 0.5", "leakage = -1"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "leakage" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_leakage_lets_rho_come_down_once_the_model_is_exact() -> None:
    """A 20 kg payload the controller's model does not know is dropped at t = 5 s (a
    PayloadChange to the bare arm, which is the model): from then on the model is exact.
    The seed's law keeps the ρ it reached; with leakage σ = 1/s ρ relaxes towards ρ0 = 0."""
    from robustarm import PayloadChange, Plant, TwoLinkArm, seed_reference

    arm = TwoLinkArm()
    plant = Plant(arm.with_payload(20.0), payload_change=PayloadChange(5.0, arm))
    rho = {}
    for leakage in (0.0, 1.0):
        law = AdaptiveRho(K, leakage=leakage)
        controller = RobustInverseDynamics(arm, [49, 68], [15, 28], law, epsilon=EPSILON)
        result = simulate(plant, controller, seed_reference(), t_final=10.0)
        rho[leakage] = result.signals["rho"]
        late = np.abs(result.e[result.t >= 8.0]).max()  # the last 2 s, model exact
        assert late < 0.01, (leakage, late)
    switch = 5000  # the sample at t = 5 s
    seed, leaky = rho[0.0], rho[1.0]
    assert np.all(np.diff(seed) >= 0)  # the seed's law never decreases ρ
    assert seed[-1] == seed[switch] > 100  # and keeps what the payload made it reach
    assert leaky[switch] > 100  # leakage adapted to the payload too
    assert leaky[-1] < 0.05 * leaky[switch]  # then came down once the model was exact
