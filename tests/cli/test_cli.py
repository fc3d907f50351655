"""The command line end to end: every command through the console script's function, in this
process (:mod:`tests.cli.in_process`); ``--help`` in a subprocess, as a user runs it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from robustarm.metrics import METRIC_NAMES
from tests.cli.in_process import robustarm


def in_a_subprocess(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "robustarm", *args], capture_output=True, text=True, timeout=300
    )


@pytest.mark.slow
def test_help_everywhere() -> None:
    for command in ([], ["run"], ["reproduce"], ["info"]):
        out = in_a_subprocess(*command, "--help")
        assert out.returncode == 0, out.stderr
        assert "usage: robustarm" in out.stdout


@pytest.mark.slow
def test_run_writes_the_run_folder(tmp_path) -> None:
    out = robustarm(
        "run",
        "seed_adaptive_k1000",
        "--out",
        str(tmp_path / "run"),
        "--set",
        "simulation.t_final=0.5",
        "--set",
        "controller.epsilon=0.07",
    )
    assert out.returncode == 0, out.stderr
    folder = tmp_path / "run"
    for name in (
        "config.toml",
        "series.npz",
        "metrics.json",
        "tracking.png",
        "error.png",
        "torque.png",
        "rho.png",
        "vdot.png",
        "phase.png",
    ):
        assert (folder / name).is_file(), name
    metrics = json.loads((folder / "metrics.json").read_text())
    assert set(METRIC_NAMES) | {"diverged", "rho_final"} <= set(metrics)
    assert len(metrics["late_rms_error"]) == 2 and metrics["diverged"] is False
    # The resolved config reproduces the run, overrides included.
    config = (folder / "config.toml").read_text()
    assert "t_final = 0.5" in config and "epsilon = 0.07" in config and "m_l1 = 50.0" in config
    again = robustarm("run", str(folder / "config.toml"), "--out", str(tmp_path / "again"))
    assert again.returncode == 0, again.stderr
    assert json.loads((tmp_path / "again" / "metrics.json").read_text()) == metrics


@pytest.mark.slow
@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--set", "simulation.dt_control=-0.001"], ["dt_control", "-0.001", "positive"]),
        (["--set", "simulation.colour=1"], ["simulation.colour", "unknown key"]),
        (["--set", "controller.Kp=[49, 0]"], ["Kp", "positive definite"]),
        (["--set", 'controller.Kd="big"'], ["controller.Kd", "'big'"]),
    ],
)
def test_bad_input_exits_2_and_writes_nothing(tmp_path, args, words) -> None:
    out = robustarm("run", "seed_ct_uncertain", "--out", str(tmp_path / "run"), *args)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    for word in words:
        assert word in out.stderr
    assert not (tmp_path / "run").exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_missing_file_and_unknown_figure(tmp_path) -> None:
    out = robustarm("run", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "x"))
    assert out.returncode == 2 and "no such file" in out.stderr
    out = robustarm("reproduce", "fig9_9", "--out", str(tmp_path / "x"))
    assert out.returncode == 2 and "fig9_9" in out.stderr and "--list" in out.stderr
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_refuses_to_overwrite_a_foreign_folder(tmp_path) -> None:
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("precious")
    out = robustarm(
        "run",
        "seed_ct_uncertain",
        "--out",
        str(tmp_path / "mine"),
        "--set",
        "simulation.t_final=0.1",
    )
    assert out.returncode == 2 and "not written by robustarm" in out.stderr
    assert (tmp_path / "mine" / "thesis.tex").read_text() == "precious"


@pytest.mark.slow
def test_info_prints_q_and_properties() -> None:
    out = robustarm("info", "seed_adaptive_k1000")
    assert out.returncode == 0, out.stderr
    assert "1.8197" in out.stdout and "conformance: passed" in out.stdout
    assert "eigenvalues of H̃" in out.stdout


@pytest.mark.slow
def test_reproduce_list_and_one_figure(tmp_path) -> None:
    listing = robustarm("reproduce", "--list")
    assert listing.returncode == 0
    for name in ("fig3_2", "fig3_3", "fig3_5", "fig3_7", *(f"fig3_{k}" for k in range(10, 18))):
        assert name in listing.stdout
    out = robustarm("reproduce", "fig3_2", "--out", str(tmp_path / "out"))
    assert out.returncode == 0, out.stderr
    folder = tmp_path / "out" / "fig3_2"
    assert (folder / "fig3_2.png").is_file()
    assert (folder / "seed_ct_small_gains" / "metrics.json").is_file()
    assert "late RMS e" in out.stdout and "fig3_2" in out.stdout


@pytest.mark.slow
def test_info_prints_the_bounds_and_theorem1_for_pd_plus() -> None:
    out = robustarm("info", "seed_pdplus_payload")
    assert out.returncode == 0, out.stderr
    for words in ("K_C =", "δ_C =", "δ_M =", "Theorem 1", "k_d1 =", "ultimate bound r ="):
        assert words in out.stdout
    weak = robustarm("info", "seed_pdplus_payload", "--set", "controller.Kd.h=[0.1, 0.1]")
    assert weak.returncode == 0
    assert "condition fails: k_d1" in weak.stdout


@pytest.mark.slow
def test_reproduce_a_comparison_figure(tmp_path) -> None:
    out = robustarm("reproduce", "fig3_18", "--out", str(tmp_path / "out"))
    assert out.returncode == 0, out.stderr
    folder = tmp_path / "out" / "fig3_18"
    table = (folder / "comparison.md").read_text()
    assert "| PD+ |" in table and "| robust |" in table and "settling time" in table
    for run in ("seed_pdplus_payload", "seed_robust_payload"):
        assert (folder / run / "metrics.json").is_file()


@pytest.mark.slow
def test_robots_lists_the_built_in_robots() -> None:
    out = robustarm("robots")
    assert out.returncode == 0, out.stderr
    for name, joints in (("two_link", 2), ("scara_pinocchio", 4), ("panda", 7), ("ur5", 6)):
        line = next(line for line in out.stdout.splitlines() if line.startswith(name + " "))
        assert f" {joints} " in line


@pytest.mark.slow
@pytest.mark.parametrize("experiment", ["panda_robust", "ur5_computed_torque", "seed_scara_k1000"])
def test_tree_robots_run_from_the_cli(tmp_path, experiment: str) -> None:
    out = robustarm(
        "run", experiment, "--out", str(tmp_path / "run"), "--set", "simulation.t_final=0.05"
    )
    assert out.returncode == 0, out.stderr
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["diverged"] is False


@pytest.mark.slow
def test_missing_or_malformed_urdf_exits_2_naming_the_file(tmp_path) -> None:
    experiment = tmp_path / "urdf.toml"
    experiment.write_text(
        '[plant]\nurdf = "arm.urdf"\n[trajectory]\ntype = "hold"\nposition = [0.0]\n'
        '[controller]\ntype = "computed_torque"\nKp = [1.0]\nKd = [1.0]\n'
    )
    out = robustarm("run", str(experiment), "--out", str(tmp_path / "run"))
    assert out.returncode == 2 and "arm.urdf" in out.stderr and "Traceback" not in out.stderr
    (tmp_path / "arm.urdf").write_text("<robot name='x'><link name='a'></robot")
    out = robustarm("run", str(experiment), "--out", str(tmp_path / "run"))
    assert out.returncode == 2 and "arm.urdf" in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "run").exists()


@pytest.mark.slow
def test_out_may_not_be_the_current_folder(tmp_path) -> None:
    (tmp_path / "keep.txt").write_text("mine")
    out = robustarm(
        "run", "seed_ct_uncertain", "--out", ".", "--set", "simulation.t_final=0.01", cwd=tmp_path
    )
    assert out.returncode == 2 and "current folder" in out.stderr
    assert (tmp_path / "keep.txt").read_text() == "mine"


@pytest.mark.slow
def test_reproduce_refuses_a_foreign_output_folder(tmp_path) -> None:
    site = tmp_path / "site"
    site.mkdir()
    (site / "index.html").write_text("my page")
    out = robustarm("reproduce", "fig3_2", "--out", str(site))
    assert out.returncode == 2 and "not written by robustarm" in out.stderr
    assert (site / "index.html").read_text() == "my page"
    assert sorted(p.name for p in site.iterdir()) == ["index.html"]
