"""The baselines researchers compare against, and `robustarm compare`."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robustarm import Hold, Plant, TwoLinkArm, TwoLinkParams, load_experiment, simulate
from robustarm.control.pd_gravity import PDGravity
from robustarm.control.sliding_mode import SlidingMode
from robustarm.control.slotine_li import split_regressor
from robustarm.experiments import bundled_experiments
from robustarm.workflows.run import run_experiment
from tests.cli.in_process import robustarm


def test_split_regressor_gives_b_a_plus_c_v_plus_g(rng) -> None:
    arm = TwoLinkArm(TwoLinkParams(k_r1=100, k_r2=100, m_m1=5, m_m2=5, I_m1=0.01, I_m2=0.01))
    for _ in range(20):
        q, dq, v, a = rng.normal(size=(4, 2))
        Y = split_regressor(arm.regressor, q, dq, v, a)
        expected = arm.mass_matrix(q) @ a + arm.coriolis(q, dq) @ v + arm.gravity(q)
        np.testing.assert_allclose(Y @ arm.parameter_vector(), expected, rtol=1e-12, atol=1e-9)


@pytest.mark.slow
def test_pd_with_exact_gravity_compensation_settles_on_a_set_point() -> None:
    arm = TwoLinkArm()
    r = simulate(
        Plant(arm), PDGravity(arm, [2000, 1000], [600, 250]), Hold((0.5, 1.0)), t_final=8.0
    )
    assert np.abs(r.e[-1]).max() < 1e-3 and np.abs(r.dq[-1]).max() < 1e-2


@pytest.mark.slow
def test_sliding_mode_reaches_its_boundary_layer() -> None:
    plant, wrong = Plant(TwoLinkArm()), TwoLinkArm().replace(a1=0.5, a2=0.7)
    c = SlidingMode(wrong, [5.0, 5.0], [500, 200], [300.0, 100.0], [0.2, 0.2])
    config = load_experiment(bundled_experiments()["seed_ct_uncertain"], ("simulation.t_final=4",))
    r = simulate(plant, c, _seed_reference(config), t_final=4.0)
    late = r.t > 2.0
    assert np.abs(r.signals["s"][late]).max() < 0.2  # within φ: the layer is reached
    assert np.abs(r.signals["s"][0]).max() > 1.0


def _seed_reference(config):
    from robustarm.config.builders import build

    return build(config).trajectory


@pytest.mark.slow
def test_slotine_li_beats_computed_torque_on_the_wrong_model() -> None:
    late = {}
    for name in ("seed_ct_uncertain", "seed_slotine_li"):
        _, result = run_experiment(load_experiment(bundled_experiments()[name]))
        late[name] = result.metrics()["late_max_error"]
    assert np.all(late["seed_slotine_li"] < late["seed_ct_uncertain"])


_robustarm = robustarm  # the console script's function, in this process


@pytest.mark.slow
def test_compare_writes_one_table_and_overlays(tmp_path) -> None:
    out = _robustarm(
        "compare",
        "seed_ct_uncertain",
        "seed_adaptive_k1000_eps007",
        "seed_pd_gravity",
        "--out",
        str(tmp_path / "cmp"),
        "--set",
        "simulation.t_final=1.0",
    )
    assert out.returncode == 0, out.stderr
    folder = tmp_path / "cmp"
    table = (folder / "comparison.md").read_text()
    for name in ("seed_ct_uncertain", "seed_adaptive_k1000_eps007", "seed_pd_gravity"):
        assert f"| {name} |" in table
        assert (folder / name / "metrics.json").is_file()
    assert "ρ final" in table and "effort" in table
    for plot in ("error.png", "torque.png", "rho.png"):
        assert (folder / plot).is_file()


def test_compare_refuses_different_conditions() -> None:
    import dataclasses

    from robustarm.config import ConfigError
    from robustarm.hardware import Actuators
    from robustarm.workflows.compare import check_comparable

    ideal = load_experiment(bundled_experiments()["seed_adaptive_k1000_eps007"])
    limited = dataclasses.replace(
        ideal, name="limited", actuators=Actuators(torque_limit=(1500.0, 800.0))
    )
    with pytest.raises(ConfigError, match=r"\[actuators\]"):
        check_comparable([ideal, limited])


@pytest.mark.slow
def test_compare_refuses_different_plants(tmp_path) -> None:
    out = _robustarm(
        "compare", "seed_ct_uncertain", "seed_ct_big_gains", "--out", str(tmp_path / "cmp")
    )
    assert out.returncode == 2 and "differs" in out.stderr and "[model]" in out.stderr
    assert not (tmp_path / "cmp").exists()


def test_a_run_folders_own_config_compares_with_its_experiment(tmp_path) -> None:
    """A run folder's config.toml spells out every plant parameter the experiment left to its
    defaults, and still compares equal to it; one changed number in it does not."""
    import dataclasses

    from robustarm.config import ConfigError, dump_experiment
    from robustarm.config.builders import build
    from robustarm.workflows.compare import check_comparable
    from robustarm.workflows.run import resolved_config

    config = load_experiment(bundled_experiments()["seed_ct_uncertain"])
    resolved = dataclasses.replace(resolved_config(build(config)), name="again")
    path = tmp_path / "config.toml"
    path.write_text(dump_experiment(resolved), encoding="utf-8")
    again = load_experiment(path)
    assert again == resolved  # the file reads back as what was written
    assert not config.plant.params and again.plant.params["m_l2"] == 50.0  # written out
    check_comparable([config, again])  # raises ConfigError if any shared section differs
    heavier = dataclasses.replace(
        again, plant=dataclasses.replace(again.plant, params={**again.plant.params, "m_l2": 51.0})
    )
    with pytest.raises(ConfigError, match=r"differs from 'seed_ct_uncertain' in \[plant\]"):
        check_comparable([config, heavier])


COMPARISON = """
base = "seed_adaptive_k1000"
[grid.variants.seed_law]
[grid.variants.pd_gravity.replace]
controller = { type = "pd_gravity", Kp = [400, 400], Kd = [40, 40] }
[grid.variants.online_rho.grid]
"controller.rho.rate" = [15, 100]
"""


@pytest.mark.slow
def test_compare_runs_the_points_of_a_campaign_file(tmp_path) -> None:
    from robustarm.config import ConfigError
    from robustarm.workflows.compare import variant_configs

    path = tmp_path / "comparison.toml"
    path.write_text(COMPARISON, encoding="utf-8")
    configs = variant_configs(path, ("simulation.t_final=0.5",))
    assert [c.name for c in configs] == [
        "seed_law", "pd_gravity", "online_rho_rate_15", "online_rho_rate_100",
    ]  # fmt: skip
    assert {c.simulation.t_final for c in configs} == {0.5}
    assert configs[3].controller.rho.rate == 100  # type: ignore[union-attr]
    out = _robustarm("compare", str(path), "--out", str(tmp_path / "cmp"), "--set",
                     "simulation.t_final=0.2")  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "| pd_gravity |" in (tmp_path / "cmp" / "comparison.md").read_text()
    sampled = COMPARISON + '[[distributions]]\ntype = "uniform"\ntarget = "plant.payload"\n'
    path.write_text(sampled + "low = 0.0\nhigh = 1.0\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"samples distributions.*robustarm campaign"):
        variant_configs(path)


def test_the_shipped_noisy_comparison_compares_laws_and_baselines() -> None:
    from robustarm.config.builders import build
    from robustarm.workflows.campaign.shipped import is_campaign_file, resolve_campaign
    from robustarm.workflows.compare import check_comparable, variant_configs

    assert is_campaign_file("seed_noisy_compare") and not is_campaign_file("seed_noisy")
    configs = variant_configs(resolve_campaign("seed_noisy_compare"))
    names = [c.name for c in configs]
    for name in ("seed_law", "dead_zone", "leakage", "rho_max", "vdot_filtered",
                 "computed_torque", "pd_gravity", "sliding_mode", "slotine_li"):  # fmt: skip
        assert name in names
    check_comparable(configs)  # same plant, conditions, trajectory and simulation
    plant = build(configs[0]).plant
    assert plant.actuators is not None and plant.payload_change is not None
    assert configs[0].sensors is not None


@pytest.mark.slow
def test_slotine_li_on_the_panda_beats_computed_torque() -> None:
    """Slotine–Li with Pinocchio's regressor on the Panda, the same wrong model (masses and
    inertias 20 % high, an unknown 1 kg payload) as computed torque."""
    late = {}
    for name in ("panda_computed_torque", "panda_slotine_li"):
        config = load_experiment(bundled_experiments()[name], ("simulation.t_final=3.0",))
        _, result = run_experiment(config)
        assert not result.diverged
        late[name] = float(np.max(result.metrics()["late_max_error"]))
    assert late["panda_slotine_li"] < 0.2 * late["panda_computed_torque"], late


@pytest.mark.slow
def test_slotine_li_anti_windup_keeps_tracking_under_torque_limits() -> None:
    """Without it π̂ winds up while the drives saturate and the arm is lost; holding π̂ while
    the computed torque exceeds the known limits keeps the error small (seed_noisy: noise,
    16-bit encoders, 1500/800 N·m limits)."""
    from robustarm.workflows.campaign.shipped import resolve_campaign
    from robustarm.workflows.compare import variant_configs

    configs = {c.name: c for c in variant_configs(resolve_campaign("seed_noisy_compare"))}
    late = {}
    for name in ("slotine_li", "slotine_li_antiwindup"):
        config = dataclasses.replace(
            configs[name], simulation=dataclasses.replace(configs[name].simulation, t_final=3.0)
        )
        _, result = run_experiment(config)
        late[name] = float(np.max(result.metrics()["late_rms_error"]))
    assert late["slotine_li_antiwindup"] < 0.02 < 0.2 < late["slotine_li"], late
