"""``robustarm identify`` and ``excite`` from the command line: bad data, the output contract,
the identified model in an experiment, the generated campaign."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main
from robustarm.config import load_experiment
from robustarm.models.closed_form.two_link import TwoLinkArm
from robustarm.workflows.identify import write_csv
from robustarm.workflows.identify.synthetic import Faults, realistic, sampled_log
from robustarm.workflows.run import run_experiment
from tests.workflows.identify.identify_arms import GEARS, exciting, two_link_true

GEAR_PARAMS = ["--param", "k_r1=100", "--param", "k_r2=100"]


@pytest.fixture(scope="module")
def two_link_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """20 s of the two-link with motors and friction, made to look real, as CSV."""
    log = sampled_log(two_link_true(), exciting(TwoLinkArm(GEARS)), 20.0)
    real = realistic(
        log, Faults(noise_tau=1.0, noise_q=1e-5, noise_dq=1e-3), np.random.default_rng(4)
    )
    path = tmp_path_factory.mktemp("logs") / "two_link.csv"
    write_csv(path, real.t, real.q, real.tau, real.dq)
    return path


@pytest.fixture(scope="module")
def identified(two_link_log: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("ident") / "out"
    argv = [
        "identify",
        str(two_link_log),
        "--robot",
        "two_link",
        "--out",
        str(out),
        "--cutoff",
        "2",
    ]
    assert main(argv + GEAR_PARAMS + ["--base", "seed_fixed_rho16"]) == 0
    return out


def _csv(path: Path, header: str, rows: np.ndarray) -> Path:
    np.savetxt(path, rows, delimiter=",", header=header, comments="")
    return path


def _bad_files(tmp: Path) -> dict[str, tuple[Path, str]]:
    t = np.arange(200) * 1e-3
    good = np.column_stack([t, np.sin(t), np.cos(t), 0 * t, 0 * t])
    nan = good.copy()
    nan[17, 2] = np.nan
    back = good.copy()
    back[50, 0] = back[48, 0]
    return {
        "nan": (
            _csv(tmp / "nan.csv", "t,q1,q2,tau1,tau2", nan),
            "q2 is not a finite number at row 18",
        ),
        "missing": (_csv(tmp / "miss.csv", "t,q1,q3,tau1,tau2", good), "column q2 is missing"),
        "backwards": (_csv(tmp / "back.csv", "t,q1,q2,tau1,tau2", back), "time goes backwards"),
        "few": (_csv(tmp / "few.csv", "t,q1,q2,tau1,tau2", good[:8]), "too few samples"),
        "joints": (
            _csv(tmp / "joints.csv", "t,q1,q2,q3,tau1,tau2,tau3", np.column_stack([good, t, t])),
            "for 3 joints, the robot has 2",
        ),
    }


@pytest.mark.parametrize("case", ["nan", "missing", "backwards", "few", "joints"])
def test_bad_data_is_one_line_exit_2_nothing_written(
    case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, words = _bad_files(tmp_path)[case]
    out = tmp_path / "out"
    assert (
        main(["identify", str(path), "--robot", "two_link", "--out", str(out), "--cutoff", "0"])
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err, err
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out")]


def test_csv_parquet_and_npz_read_the_same(two_link_log: Path, tmp_path: Path) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    from robustarm.workflows.identify import read_log

    log = read_log(two_link_log, 2)
    table = {"t": log.t} | {f"q{i + 1}": log.q[:, i] for i in range(2)}
    table |= {f"dq{i + 1}": log.dq[:, i] for i in range(2)}  # type: ignore[index]
    table |= {f"tau{i + 1}": log.tau[:, i] for i in range(2)}
    pq.write_table(pa.table(table), tmp_path / "log.parquet")
    np.savez(tmp_path / "series.npz", t=log.t, q=log.q, dq=log.dq, tau=log.tau)  # type: ignore[arg-type]
    for other in (read_log(tmp_path / "log.parquet", 2), read_log(tmp_path, 2)):
        np.testing.assert_array_equal(other.q, log.q)
        np.testing.assert_array_equal(other.tau, log.tau)


def test_identification_json_holds_the_contract(identified: Path) -> None:
    data = json.loads((identified / "identification.json").read_text())
    for key in ("robot", "samples_used", "dropped_repeats", "condition_number", "base_parameters",
                "validation", "model_file", "campaign_file"):  # fmt: skip
        assert key in data, key
    assert data["robot"] == "two_link" and data["dropped_repeats"] > 0
    assert {"name", "expression", "value", "std"} <= set(data["base_parameters"][0])
    for which in ("identified", "start"):
        v = data["validation"][which]
        assert len(v["rms_residual"]) == len(v["relative_rms"]) == 2
        assert v["rms_residual_all"] > 0
    assert data["validation"]["identified"]["rms_residual_all"] < 1.2  # noise: 1.0 N·m
    assert data["validation"]["start"]["rms_residual_all"] > 10
    assert (identified / data["model_file"]).is_file()
    assert (identified / data["campaign_file"]).is_file()
    for name in ("provenance.toml", "torque_validation.png", "experiment.toml"):
        assert (identified / name).is_file(), name


def _tracking(model_table: str, tmp: Path, name: str) -> float:
    true = two_link_true()
    params = ", ".join(f"{k} = {v}" for k, v in vars(true.params).items() if k != "m_p")
    text = f"""
name = "{name}"
[plant]
robot = "two_link"
params = {{ {params} }}
friction = {{ viscous = [30.0, 20.0], coulomb = [10.0, 5.0] }}
{model_table}
[trajectory]
type = "raised_cosine"
start = [0.0, 0.0]
amplitude = [0.5, 0.25]
omega = ["pi/2", "pi"]
[controller]
type = "robust"
Kp = [49, 68]
Kd = [15, 28]
rho = {{ type = "fixed", value = 1.0 }}
[simulation]
t_final = 4.0
"""
    path = tmp / f"{name}.toml"
    path.write_text(text)
    _, result = run_experiment(load_experiment(path))
    return float(np.max(result.metrics()["late_rms_error"]))


def test_identified_model_tracks_better_than_the_start_model(
    identified: Path, tmp_path: Path
) -> None:
    start = _tracking("[model]\nparams = { k_r1 = 100.0, k_r2 = 100.0, m_m1 = 0.0, m_m2 = 0.0, "
                      "I_m1 = 0.0, I_m2 = 0.0 }", tmp_path, "start")  # fmt: skip
    ident = _tracking(f'[model]\nfile = "{identified / "model.toml"}"', tmp_path, "identified")
    print(f"late RMS error: identified model {ident:.3g} rad, start model {start:.3g} rad")
    assert ident < 0.2 * start, (ident, start)


def test_the_generated_campaign_runs(identified: Path, tmp_path: Path) -> None:
    out = tmp_path / "campaign"
    argv = ["campaign", str(identified / "campaign.toml"), "--out", str(out)]
    assert main([*argv, "--set", "samples=2", "--set", "set.simulation.t_final=0.05"]) == 0
    assert (out / "results.parquet").is_file()


def test_excite_lowers_the_condition_number_and_runs_as_a_trajectory(tmp_path: Path) -> None:
    from robustarm.config import load_table
    from robustarm.config.builders import build_trajectory
    from robustarm.config.reader import parse_section
    from robustarm.config.schema import FourierConfig

    out = tmp_path / "traj.toml"
    assert main(["excite", "two_link", "--out", str(out), "--iterations", "20"]) == 0
    head = out.read_text().splitlines()[0]  # "... cond(W_b) = 3.954, against 10.08 for ..."
    match = re.search(r"cond\(W_b\) = ([\d.e+-]+), against ([\d.e+-]+)", head)
    assert match, head
    designed, baseline = float(match.group(1)), float(match.group(2))
    assert designed < 0.7 * baseline
    traj = build_trajectory(parse_section(FourierConfig, load_table(out)["trajectory"]))
    ref = traj(np.linspace(0, 10, 1001))
    assert np.abs(ref.dq).max() <= 2.0 + 1e-9 and np.abs(ref.ddq).max() <= 10.0 + 1e-9
