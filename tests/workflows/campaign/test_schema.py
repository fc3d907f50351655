"""Campaign files and sampling, without simulating: schema errors, overrides, determinism."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest

from robustarm.config import ComputedTorqueConfig, ConfigError, RobustConfig
from robustarm.workflows.campaign import (
    Campaign,
    NormalDistribution,
    RelativeDistribution,
    load_campaign,
    run_spec,
    shipped_campaigns,
)
from robustarm.workflows.campaign.overrides import toml_literal
from robustarm.workflows.campaign.sampling import nominal

BASE = """
base = "seed_adaptive_k1000"
"""


def load(tmp_path: Path, text: str) -> Campaign:
    path = tmp_path / "c.toml"
    path.write_text(text, encoding="utf-8")
    return load_campaign(path)


@pytest.mark.parametrize(
    "value",
    [
        0,
        -3,
        0.07,
        1e-5,
        -0.0,
        True,
        "midpoint",
        'a "quoted" \\ \n é',
        [1, 2.5],
        [[1, 0], [0, 1]],
        {"type": "fixed", "value": 16.0},
        {"a b": [{"c": "d"}]},
        [],
    ],
)
def test_toml_literal_round_trips(value) -> None:
    assert tomllib.loads(f"v = {toml_literal(value)}")["v"] == value


def test_shipped_campaigns_load() -> None:
    names = shipped_campaigns()
    assert {"seed_uncertain_30pct", "seed_payload"} <= set(names)
    uncertain = load_campaign(names["seed_uncertain_30pct"])
    assert len(uncertain.points) == 8 and uncertain.samples == 4
    ct = run_spec(uncertain, 0).config
    assert isinstance(ct.controller, ComputedTorqueConfig)
    assert ct.model.params == {"a1": 1.0, "a2": 1.0, "m_l1": 50.0, "m_l2": 50.0}  # nominal
    fixed = run_spec(uncertain, 4).config.controller
    assert isinstance(fixed, RobustConfig) and fixed.rho.type == "fixed"
    payload = load_campaign(names["seed_payload"])
    pd, robust = (run_spec(payload, i).config for i in (0, payload.samples))
    assert pd.controller.type == "pd_plus" and robust.controller.type == "robust"
    assert pd.plant.payload == robust.plant.payload  # the same draw for both controllers
    assert pd.model.payload == 0.5 and 0 <= pd.plant.payload <= 1


def test_set_merges_replace_replaces_and_order(tmp_path) -> None:
    campaign = load(
        tmp_path,
        BASE
        + """
[set]
"simulation.t_final" = 0.1
[set.simulation]
substeps = 2
[replace]
"model.params" = {a1 = 0.9}
[grid.variants.ct.replace]
controller = {type = "computed_torque", Kp = [49, 68], Kd = [15, 28]}
[grid.variants.ct.set]
"controller.Kp" = [64, 81]
[grid.variants.k15]
set = {"controller.rho.rate" = 15}
""",
    )
    ct, k15 = (run_spec(campaign, i).config for i in (0, 1))
    assert ct.simulation.t_final == 0.1 and ct.simulation.substeps == 2
    assert ct.simulation.q0 == (0.0, 0.0)  # merged, not replaced
    assert ct.model.params == {"a1": 0.9}  # replaced: a2 = 0.7 of the base is gone
    assert ct.controller == ComputedTorqueConfig("computed_torque", (64.0, 81.0), (15.0, 28.0))
    assert isinstance(k15.controller, RobustConfig) and k15.controller.rho.rate == 15  # type: ignore[union-attr]
    assert [p.label for p in campaign.points] == ["ct", "k15"]


def test_runs_are_pure_functions_of_seed_and_sample(tmp_path) -> None:
    text = (
        BASE
        + """
seed = 3
samples = 2
[[distributions]]
type = "relative"
target = "plant.params.m_l2"
percent = 30
name = "m2"
[grid]
"distributions.m2.percent" = [10, 30]
"""
    )
    campaign = load(tmp_path, text)
    a = [run_spec(campaign, i) for i in range(4)]
    assert [s.sampled for s in a] == [run_spec(load(tmp_path, text), i).sampled for i in range(4)]
    # Sweeping the scale moves the same draw outwards: deviations scale by 30/10.
    dev = [s.sampled[0][1] / 50.0 - 1 for s in a]
    assert np.allclose([dev[2], dev[3]], [3 * dev[0], 3 * dev[1]])
    assert a[0].seed == a[2].seed != a[1].seed
    # The controller's model keeps the nominal m_l2 (it would inherit the sampled one).
    assert a[0].config.model.params["m_l2"] == 50.0 != a[0].config.plant.params["m_l2"]


def test_controller_model_sampled_lets_the_model_follow(tmp_path) -> None:
    text = (
        BASE
        + """
controller_model = "sampled"
[[distributions]]
type = "uniform"
target = "plant.params.m_l2"
low = 40
high = 60
"""
    )
    config = run_spec(load(tmp_path, text), 0).config
    assert "m_l2" not in config.model.params


def test_distributions() -> None:
    u = np.linspace(0, 1, 101)[:-1]
    rel = RelativeDistribution("relative", "plant.params.a1", 30)
    values = [rel.value(x, 2.0) for x in u]
    assert min(values) == pytest.approx(1.4) and max(values) < 2.6
    normal = NormalDistribution("normal", "plant.params.m_l1", 50, 30, low=0, high=60)
    values = [normal.value(x) for x in u]
    assert min(values) >= 0 and max(values) <= 60 and np.median(values) < 50
    with pytest.raises(ConfigError, match=r"mean = 70\.0 is outside"):
        NormalDistribution("normal", "x", 70.0, 1.0, high=60.0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("samples = 0", "samples = 0: expected an integer >= 1"),
        ("tolerance = -1", "tolerance = -1.0: expected a positive"),
        ('controller_model = "exact"', "controller_model = 'exact'"),
        ("distributions = 3", "expected [[distributions]] tables"),
        (
            '[[distributions]]\ntype = "uniform"\ntarget = "plant.payload"\nlow = 1\nhigh = 0',
            "high = 0.0 < low = 1.0",
        ),
        (
            '[[distributions]]\ntype = "relative"\ntarget = "plant.payload"\npercent = 10',
            "no non-zero number there",
        ),
        (
            '[[distributions]]\ntype = "uniform"\ntarget = "plant.payload"\nlow = 0\nhigh = 1\n'
            '[grid]\n"plant.payload" = [0, 1]',
            "also sampled",
        ),
        ('[grid]\n"distributions.x.percent" = [1]', "NAME one of (no distributions)"),
        ('[grid]\n"controller.epsilon" = []', "non-empty list"),
        ("[grid.variants]\nv = 1", "grid.variants.v = 1: expected a table"),
        ('[grid.variants.v]\nbse = "x"', "grid.variants.v.bse: unknown key"),
        ('[replace]\n"controller.epsilon" = 0.1', "expected a table (the whole new"),
    ],
)
def test_schema_errors_name_key_value_and_expectation(tmp_path, text, message) -> None:
    with pytest.raises(ConfigError) as info:
        load(tmp_path, BASE + text)
    assert message in str(info.value)


def test_nominal_defaults() -> None:
    campaign_point = shipped_campaigns()["seed_uncertain_30pct"]
    config = run_spec(load_campaign(campaign_point), 0).config
    assert nominal(config, "simulation.t_final") == 10.0
    assert nominal(config, "plant.params.I_l1") == 10.0  # the robot's default
    assert nominal(config, "model.params.I_l1") == 10.0  # inherited from the plant
    assert nominal(config, "controller.Kp") is None  # not a number


def test_the_documented_example_loads(tmp_path) -> None:
    import robustarm.workflows.campaign.schema as schema

    doc = schema.__doc__ or ""
    example = doc.split("Top-level keys::", 1)[1].split("\nOverrides,", 1)[0]
    text = "\n".join(line[4:] for line in example.splitlines())
    campaign = load(tmp_path, text.replace('notes = "..."', 'notes = "example"'))
    # ct: 2 Kd; online: 3 K × 2 ε; fixed: 1; each × 2 percent × 2 dt_control.
    assert len(campaign.points) == (2 + 6 + 1) * 4 and campaign.samples == 4
    assert run_spec(campaign, 0).config.controller.Kp == (64.0, 81.0)


def test_variant_names_are_plain_names(tmp_path) -> None:
    with pytest.raises(ConfigError, match="plain name"):
        load(tmp_path, BASE + '[grid.variants."a/b"]\nset = {}\n')
