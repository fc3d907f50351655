"""A tuning file borrows an uncertainty campaign from another folder: the files the campaign
names relative to itself (identify's plants/plant_1.urdf) are found beside the campaign."""

from __future__ import annotations

from pathlib import Path

from robustarm.models.robots import load_robot
from robustarm.models.tree.urdf_out import tree_urdf
from robustarm.workflows.tune.loaded import load_tuning
from robustarm.workflows.tune.plants import build_all, design_configs


def test_a_borrowed_campaign_s_relative_urdfs_are_read_beside_it(tmp_path: Path) -> None:
    arm = tmp_path / "identified"
    (arm / "plants").mkdir(parents=True)
    panda = load_robot("panda")
    for k, payload in ((1, 0.0), (2, 1.5)):  # two plants: the Panda without and with a payload
        text = tree_urdf(panda.with_payload(payload), name=f"plant_{k}")
        (arm / "plants" / f"plant_{k}.urdf").write_text(text, encoding="utf-8")
    (arm / "campaign.toml").write_text(
        'name = "plants"\nbase = "panda_computed_torque"\nsamples = 1\n'
        '[grid.variants.plant_1.set]\n"plant.urdf" = "plants/plant_1.urdf"\n'
        '[grid.variants.plant_2.set]\n"plant.urdf" = "plants/plant_2.urdf"\n',
        encoding="utf-8",
    )
    elsewhere = tmp_path / "tuning"
    elsewhere.mkdir()
    (elsewhere / "t.toml").write_text(
        'uncertainty = "../identified/campaign.toml"\nvariants_as_plants = true\nsamples = 1\n'
        'holdout = 1\ntrials = 1\n[set]\n"simulation.t_final" = 0.05\n'
        '[[parameters]]\ntype = "natural"\nomega_n = [5, 20]\nzeta = [0.7, 2]\n'
        '[[objectives]]\nmetric = "late_max_error"\nstatistic = "max"\n',
        encoding="utf-8",
    )
    tuning = load_tuning(elsewhere / "t.toml")
    plants = build_all(design_configs(tuning.plants(), []))
    urdfs = sorted(str(e.config.plant.urdf) for e in plants)
    assert urdfs == [str((arm / "plants" / f"plant_{k}.urdf").resolve()) for k in (1, 2)]
    masses = [float(e.plant.model.tree.inertias[-1].mass) for e in plants]
    assert masses[0] != masses[1]  # the two files, not one plant twice
