"""The sampled-data loop, and the seed's claims about the two-link study (§3.1–3.2)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from robustarm import (
    AdaptiveRho,
    ComputedTorque,
    FixedRho,
    Plant,
    Result,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)
from robustarm.control import error_system

PLANT = Plant(TwoLinkArm())
KP, KD = [49, 68], [15, 28]


def _linear_error(Kp, Kd, xi0, t):
    """ξ(t) = exp(H̃ t) ξ(0): the solution of q̃̈ + K_D q̃̇ + K_P q̃ = 0 (eq. 3.9)."""
    H, _ = error_system(np.diag(Kp), np.diag(Kd))
    return np.array([expm(H * tk) @ xi0 for tk in t])


@pytest.mark.parametrize("gains", [([4, 9], [4, 9]), ([49, 64], [28, 48])])
def test_computed_torque_on_exact_model_follows_linear_error_dynamics(gains) -> None:
    Kp, Kd = gains
    ct = ComputedTorque(TwoLinkArm(), Kp, Kd)
    deviation, hold_bound = {}, {}
    for dt in (1e-3, 2.5e-4):
        r = simulate(PLANT, ct, seed_reference(), t_final=3.0, dt_control=dt)
        xi0 = np.concatenate([r.e[0], r.de[0]])
        every = round(0.01 / dt)
        expected = _linear_error(Kp, Kd, xi0, r.t[::every])
        deviation[dt] = np.abs(r.e[::every] - expected[:, :2]).max()
        # A held torque acts up to one period late, so the error can lag the linear solution
        # by about T_s · max |q̃̇|.
        hold_bound[dt] = dt * np.abs(r.de).max()
    assert deviation[1e-3] < hold_bound[1e-3]
    # ... and the departure from eq. 3.9 is first order in T_s.
    assert deviation[2.5e-4] < deviation[1e-3] / 3


@pytest.fixture(scope="module")
def seed_uncertain_runs(request) -> dict[str, Result]:
    wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
    controllers = {
        "ct": ComputedTorque(wrong, KP, KD),
        "adaptive": RobustInverseDynamics(wrong, KP, KD, AdaptiveRho(1000)),
        "layer": RobustInverseDynamics(wrong, KP, KD, AdaptiveRho(1000), epsilon=0.07),
    }
    return {k: simulate(PLANT, c, seed_reference(), t_final=10.0) for k, c in controllers.items()}


def test_computed_torque_keeps_a_persistent_error_on_the_wrong_model(seed_uncertain_runs) -> None:
    m = seed_uncertain_runs["ct"].metrics()
    assert np.all(m["late_max_error"] > 0.05)  # rad, over the last 5 s
    assert np.all(m["final_error"] > 1e-3)


def test_online_rho_cuts_the_late_error_at_least_5x(seed_uncertain_runs) -> None:
    ct = seed_uncertain_runs["ct"].metrics()["late_max_error"]
    adaptive = seed_uncertain_runs["adaptive"].metrics()
    assert np.all(ct / adaptive["late_max_error"] >= 5)
    rho = seed_uncertain_runs["adaptive"].signals["rho"]
    assert np.all(np.diff(rho) >= 0) and rho[-1] > 0  # the seed's ρ only grows


def test_boundary_layer_cuts_chattering_at_least_100x(seed_uncertain_runs) -> None:
    tv_unit = seed_uncertain_runs["adaptive"].metrics()["torque_total_variation"]
    tv_layer = seed_uncertain_runs["layer"].metrics()["torque_total_variation"]
    assert np.all(tv_unit / tv_layer >= 100)


def test_sample_times_are_k_times_ts_and_series_have_shapes() -> None:
    ct = ComputedTorque(TwoLinkArm(), KP, KD)
    r = simulate(PLANT, ct, seed_reference(), t_final=0.7, dt_control=1e-3, substeps=2)
    np.testing.assert_array_equal(r.t, np.arange(701) * 1e-3)
    assert r.q.shape == r.tau.shape == r.q_ref.shape == (701, 2)
    assert r.signals["y"].shape == (701, 2)


def test_substeps_converge() -> None:
    wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
    c = RobustInverseDynamics(wrong, KP, KD, FixedRho(5.0), epsilon=0.1)
    runs = [
        simulate(PLANT, c, seed_reference(), t_final=1.0, dt_control=2e-3, substeps=s)
        for s in (1, 4, 16)
    ]
    d1 = np.abs(runs[0].q - runs[2].q).max()
    d4 = np.abs(runs[1].q - runs[2].q).max()
    assert d4 < d1 / 10  # RK4 within each held period converges fast


def test_divergence_is_a_flagged_result_not_a_crash() -> None:
    # Huge gains sampled slowly make the discrete loop unstable.
    ct = ComputedTorque(TwoLinkArm(), [1e6, 1e6], [2e3, 2e3])
    r = simulate(PLANT, ct, seed_reference(), t_final=5.0, dt_control=1e-2, divergence_bound=1e3)
    assert r.diverged
    assert r.message.startswith("diverged at t = ")
    assert r.t[-1] < 5.0 and np.all(np.isfinite(r.q))
    m = r.metrics()
    assert m["diverged"] is True


def test_initial_state_is_used() -> None:
    ct = ComputedTorque(TwoLinkArm(), KP, KD)
    r = simulate(
        PLANT, ct, seed_reference(), t_final=0.01, q0=np.array([0.5, 1.0]), dq0=np.array([0.1, 0.0])
    )
    np.testing.assert_array_equal(r.q[0], [0.5, 1.0])
    np.testing.assert_array_equal(r.dq[0], [0.1, 0.0])


@pytest.mark.parametrize(
    "bad", [{"dt_control": -1e-3}, {"t_final": 0.0}, {"substeps": 0}, {"t_final": 1.0005}]
)
def test_bad_options(bad) -> None:
    options = {"t_final": 1.0, "dt_control": 1e-3} | bad
    with pytest.raises(ValueError, match=next(iter(bad))):
        simulate(PLANT, ComputedTorque(TwoLinkArm(), KP, KD), seed_reference(), **options)


@pytest.mark.parametrize(
    "bad",
    [{"dt_control": -1e-3}, {"t_final": 0.0}, {"substeps": 0}, {"t_final": 1.0005},
     {"divergence_bound": 0.0}, {"delay_samples": 2}],
)  # fmt: skip
def test_simulation_options_are_checked_when_made_and_replaced(bad) -> None:
    import dataclasses

    from robustarm.simulate import SimulationOptions

    good = SimulationOptions(t_final=1.0)
    assert good.steps == 1000 and good.substeps == 1
    with pytest.raises(ValueError, match=next(iter(bad))):
        SimulationOptions(**({"t_final": 1.0} | bad))
    with pytest.raises(ValueError, match=next(iter(bad))):
        dataclasses.replace(good, **bad)
    with pytest.raises(dataclasses.FrozenInstanceError):
        good.t_final = 2.0  # type: ignore[misc]


def test_run_simulation_with_options_equals_simulate_with_keywords() -> None:
    from robustarm.simulate import SimulationOptions, run_simulation

    c = RobustInverseDynamics(TwoLinkArm().replace(a1=0.5), KP, KD, AdaptiveRho(100))
    keywords = {"t_final": 0.3, "dt_control": 2e-3, "substeps": 2, "q0": np.array([0.1, 0.2])}
    for engine in ("reference", "compiled"):
        a = simulate(PLANT, c, seed_reference(), engine=engine, **keywords)  # type: ignore[arg-type]
        b = run_simulation(PLANT, c, seed_reference(), SimulationOptions(**keywords), engine=engine)
        np.testing.assert_array_equal(a.q, b.q)
        np.testing.assert_array_equal(a.signals["rho"], b.signals["rho"])
        assert a.t.size == 151 and a.q[0].tolist() == [0.1, 0.2]


def test_save_and_load_round_trip(tmp_path) -> None:
    c = RobustInverseDynamics(TwoLinkArm(), KP, KD, AdaptiveRho(10))
    r = simulate(PLANT, c, seed_reference(), t_final=0.2)
    r.save(tmp_path)
    back = Result.load(tmp_path)
    np.testing.assert_array_equal(back.q, r.q)
    np.testing.assert_array_equal(back.signals["rho"], r.signals["rho"])
    with np.load(tmp_path / "series.npz", allow_pickle=False) as data:
        assert {"t", "q", "dq", "q_ref", "e", "tau", "rho", "V", "Vdot"} <= set(data.files)


def test_the_divergence_rules_both_loops_apply() -> None:
    from robustarm.options import (
        BOUND_EXCEEDED,
        OK,
        STATE_NOT_FINITE,
        TORQUE_NOT_FINITE,
        state_status,
        torque_status,
    )

    assert torque_status(np.array([1e300, -2.0])) == OK
    assert torque_status(np.array([0.0, np.nan])) == TORQUE_NOT_FINITE
    assert torque_status(np.array([-np.inf, 0.0])) == TORQUE_NOT_FINITE
    assert state_status(np.array([0.5, -1.0, 2.0, 0.0]), 2.0) == OK  # the bound itself is in
    assert state_status(np.array([0.5, -2.5, 0.0, 0.0]), 2.0) == BOUND_EXCEEDED
    # Not finite wins over the bound, wherever the bad entry is.
    assert state_status(np.array([9.0, 0.0, 0.0, np.nan]), 2.0) == STATE_NOT_FINITE
    assert state_status(np.array([np.inf, 0.0]), 2.0) == STATE_NOT_FINITE
