"""``robustarm campaign`` as a user runs it: help, bad files (exit 2, clear message), summary
(through the console script's function, in this process: :mod:`tests.cli.in_process`)."""

from __future__ import annotations

import pytest

from tests.cli.in_process import robustarm

GOOD = """
base = "seed_ct_uncertain"
samples = 2
chunk_size = 1
[set]
"simulation.t_final" = 0.05
[[distributions]]
type = "relative"
target = "plant.params.m_l2"
percent = 20
"""


@pytest.mark.slow
def test_help() -> None:
    out = robustarm("campaign", "--help")
    assert out.returncode == 0, out.stderr
    for words in ("usage: robustarm campaign", "--resume", "--cluster", "summary DIR"):
        assert words in out.stdout


@pytest.mark.slow
@pytest.mark.parametrize(
    ("text", "words"),
    [
        (GOOD.replace("samples", "sample"), ["sample:", "unknown key", "samples"]),
        (GOOD.replace("samples = 2", 'samples = "two"'), ["samples = 'two'", "an integer"]),
        (GOOD.replace('"relative"', '"gaussian"'), ["distributions[0].type", "'gaussian'"]),
        (GOOD.replace("percent = 20", ""), ["distributions[0].percent is missing"]),
        (
            GOOD + '[grid]\n"controller.Kp" = [49, 68]\n',
            ["grid point 0 (Kp=49)", "controller.Kp = 49"],
        ),
        (GOOD + '[grid]\n"controller.Kp" = 49\n', ["grid.controller.Kp = 49", "list"]),
        (GOOD.replace("seed_ct_uncertain", "no_such"), ["base = 'no_such'", "bundled"]),
        (
            GOOD + '[grid.variants.v.set]\n"controller.colour" = 1\n',
            ["grid point 0 (v)", "controller.colour", "unknown key"],
        ),
        (
            GOOD + '[grid.variants.v.replace]\ncontroller = {type = "computed_torque"}\n',
            ["controller.Kp is missing"],
        ),
        (GOOD.replace("m_l2", "m_l9"), ["m_l9", "unknown parameter"]),
        ("samples = [", ["not valid TOML"]),
        # An untruncated normal on a mass reaches negative masses: refused when read.
        (
            GOOD.replace('"relative"', '"normal"').replace("percent = 20", "mean = 50\nstd = 20"),
            ["distribution on plant.params.m_l2", "its draws reach -1", "low/high"],
        ),
        (
            GOOD + '[[distributions]]\ntype = "uniform"\ntarget = "plant.payload"\n'
            "low = -1.0\nhigh = 1.0\n",
            ["distribution on plant.payload", "its draws reach -1,"],
        ),
        # Each range valid alone, not together: rho_max may fall below rho0 (a corner).
        (
            GOOD.replace("seed_ct_uncertain", "seed_adaptive_k1000")
            + '[[distributions]]\ntype = "uniform"\ntarget = "controller.rho.rho0"\n'
            "low = 0.0\nhigh = 10.0\n"
            '[[distributions]]\ntype = "uniform"\ntarget = "controller.rho.rho_max"\n'
            "low = 5.0\nhigh = 20.0\n",
            ["the draws can reach", "controller.rho.rho0 = 10", "controller.rho.rho_max = 5"],
        ),
    ],
)
def test_bad_campaign_files_exit_2_with_the_reason(tmp_path, text, words) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    out = robustarm("campaign", str(path), "--out", str(tmp_path / "out"))
    assert out.returncode == 2, out.stdout + out.stderr
    assert "Traceback" not in out.stderr
    assert str(path) in out.stderr
    for word in words:
        assert word in out.stderr, (word, out.stderr)
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_bad_arguments_exit_2(tmp_path) -> None:
    for args, words in (
        (["campaign", "summary", str(tmp_path)], "not a campaign folder"),
        (["campaign", "summary"], "expected the campaign folder"),
        (["campaign", "seed_payload"], "--out DIR is required"),
        (["campaign", str(tmp_path / "none.toml"), "--out", str(tmp_path)], "no such file"),
    ):
        out = robustarm(*args)
        assert out.returncode == 2 and words in out.stderr, (args, out.stderr)


@pytest.mark.slow
def test_run_then_summary(tmp_path) -> None:
    path = tmp_path / "good.toml"
    sweep = '[grid]\n"distributions.m_l2.percent" = [10, 20]\n"simulation.substeps" = [1, 2]\n'
    path.write_text(GOOD.replace("percent = 20", 'percent = 20\nname = "m_l2"') + sweep)
    out = robustarm("campaign", str(path), "--out", str(tmp_path / "c"), "--workers", "1")
    assert out.returncode == 0, out.stderr
    assert "8 of 8 runs" in out.stdout and "median e [rad]" in out.stdout
    assert "percent=20, substeps=2" in out.stdout
    for name in ("success_vs_uncertainty.png", "heatmap_grid.png", "worst_error.png"):
        assert (tmp_path / "c" / "summary" / name).is_file(), name
    # A summary written before output folders carried markers is replaced, not refused.
    for marker in (tmp_path / "c" / "summary").rglob(".robustarm-output"):
        marker.unlink()
    again = robustarm("campaign", "summary", str(tmp_path / "c"), "--tolerance", "10")
    assert again.returncode == 0, again.stderr
    assert "ok ≤10" in again.stdout and "100 %" in again.stdout
    assert (tmp_path / "c" / "summary" / "late_error.png").is_file()


@pytest.mark.slow
def test_set_overrides_campaign_keys_and_is_recorded(tmp_path) -> None:
    path = tmp_path / "good.toml"
    path.write_text(GOOD, encoding="utf-8")
    folder = tmp_path / "c"
    out = robustarm(
        "campaign", str(path), "--out", str(folder), "--workers", "1", "--set", "samples=3"
    )
    assert out.returncode == 0, out.stderr
    assert "3 of 3 runs" in out.stdout
    assert "# --set samples=3" in (folder / "campaign.toml").read_text(encoding="utf-8")
    bad = robustarm("campaign", str(path), "--out", str(tmp_path / "d"), "--set", "samples=0")
    assert bad.returncode == 2 and "samples" in bad.stderr, bad.stderr
    assert not (tmp_path / "d").exists()


def test_set_replaces_a_grid_axis_written_as_a_dotted_key(tmp_path) -> None:
    from robustarm.workflows.campaign.grid import load_campaign

    path = tmp_path / "grid.toml"
    path.write_text(GOOD + '[grid]\n"controller.Kp" = [[49, 68], [100, 100]]\n', encoding="utf-8")
    both = load_campaign(path).points
    assert [p.table["controller"]["Kp"] for p in both] == [[49, 68], [100, 100]]
    one = load_campaign(path, ("grid.controller.Kp=[[100, 100]]",)).points
    assert [p.values for p in one] == [(("controller.Kp", [100, 100]),)]  # replaced, not merged
    assert one[0].table["controller"]["Kp"] == [100, 100]
