"""Real data: the Kinova Gen3 logs in data/kinova_gen3/ (torque sensors, 1 kHz), read as the
vendor wrote them through a [log] column mapping, and identified from the vendor's URDF."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main
from robustarm.config import ConfigError
from robustarm.workflows.identify.data import LogColumns, read_columns, read_log

GEN3 = Path(__file__).resolve().parents[3] / "data" / "kinova_gen3"
COLUMNS = GEN3 / "columns.toml"


def test_the_vendor_logs_load_unchanged_through_the_mapping() -> None:
    columns = read_columns(COLUMNS)
    log = read_log(GEN3 / "RecordTrajectory_quadratic.csv", 7, columns)
    assert log.q.shape == (4945, 7) and log.dq is not None and log.tau.shape == (4945, 7)
    np.testing.assert_allclose(np.diff(log.t), 1e-3)  # the sample index at 1 kHz
    assert log.q[0, 0] == pytest.approx(-1.57077)
    # Trajectory1's Torque columns are all 0; its current-based torque is chosen by the mapping
    current = read_log(GEN3 / "Trajectory1.csv", 7, LogColumns("Time", "sample", 1000.0,
                                                                 "Position{i}", "Velocity{i}",
                                                                 "TorqueCur{i}"))  # fmt: skip
    assert np.abs(current.tau).max() > 1.0


def test_a_mapping_naming_missing_columns_is_one_line(tmp_path: Path) -> None:
    wrong = LogColumns(t="Time", time_unit="sample", rate=1000.0, q="Angle{i}")
    with pytest.raises(ConfigError, match=r"column Angle1 is missing \(expected Time, Angle1"):
        read_log(GEN3 / "RunTrajectory1.csv", 7, wrong)
    bad = tmp_path / "columns.toml"
    bad.write_text('[log]\nt = "Time"\ntime_unit = "sample"\n', encoding="utf-8")
    with pytest.raises(ConfigError, match=r"log\.rate = 0\.0: expected the sample rate"):
        read_columns(bad)
    bad.write_text('[log]\nq = "Position"\n', encoding="utf-8")
    with pytest.raises(ConfigError, match=r"log.q = 'Position': expected a column name with \{i\}"):
        read_columns(bad)
    bad.write_text('[log]\nangle = "x{i}"\n', encoding="utf-8")
    with pytest.raises(ConfigError, match=r"log\.angle is not a key of"):
        read_columns(bad)


@pytest.mark.slow
def test_identify_the_gen3_from_its_urdf_as_shipped(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "ident"
    argv = ["identify", str(GEN3 / "RecordTrajectory_quadratic.csv"), "--validate",
            str(GEN3 / "RunTrajectory1.csv"), "--robot", str(GEN3 / "gen3.urdf"), "--columns",
            str(COLUMNS), "--out", str(out)]  # fmt: skip
    with pytest.warns(UserWarning, match="shoulder_link"):  # the vendor's inertia, used as is
        assert main(argv) == 0
    report = json.loads((out / "identification.json").read_text(encoding="utf-8"))
    held = report["validation"]
    assert held["identified"]["rms_residual_all"] <= 0.5 * held["start"]["rms_residual_all"]
    # every plant of the uncertainty region is a physical arm: B(q) > 0 at the logged states
    bounds = report["uncertainty"]
    assert bounds["region"] == "physical" and bounds["impossible"] == 0 and bounds["plants"] > 0
    printed = capsys.readouterr().out
    assert "eq. 3.30 fails" in printed  # α ≥ 1 on this data: said, not hidden
    # joint 7's sensor reads 0 in every file: found and said, not fitted
    assert report["dead_channels"] == [7] and "joint 7's torque channel is dead" in printed
    assert held["identified"]["rms_residual"][6] is None
    # a URDF robot gets an experiment and a campaign (a generated base), and every campaign
    # plant is a physical arm: each URDF builds under the strict rules (no inconsistent link)
    # and its B(q) is positive definite at the logged states
    assert (out / "experiment.toml").is_file() and (out / "campaign.toml").is_file()
    from robustarm.models.tree.build import from_urdf

    log = read_log(GEN3 / "RecordTrajectory_quadratic.csv", 7, read_columns(COLUMNS))
    states = log.q[:: len(log.q) // 50]
    plants = sorted((out / "plants").glob("*.urdf"))
    assert len(plants) >= 8
    for path in plants:
        plant = from_urdf(path)  # refuses a link no rigid body has
        B = plant.mass_matrix(states)
        assert np.linalg.eigvalsh(B).min() > 0, path.name
    # and the campaign over those plants runs (the default design does not hold over them:
    # late errors of 0.07-0.64 rad on 2026-12-20, the uncertainty of weak excitation)
    assert main(["campaign", str(out / "campaign.toml"), "--out", str(tmp_path / "camp")]) == 0
    import pyarrow.parquet as pq

    table = pq.read_table(tmp_path / "camp" / "results.parquet")
    assert table.num_rows == len(plants) and not any(table.column("diverged").to_pylist())


def test_a_log_whose_torque_columns_are_all_zero_is_one_line(tmp_path: Path) -> None:
    """Trajectory1.csv's Torque columns are all 0 (its TorqueCur columns carry the torque)."""
    from robustarm.models.tree.build import from_urdf
    from robustarm.workflows.identify import identify

    log = read_log(GEN3 / "Trajectory1.csv", 7, read_columns(COLUMNS))
    with pytest.warns(UserWarning):
        start = from_urdf(GEN3 / "gen3.urdf", inconsistent="warn")
    with pytest.raises(ConfigError, match=r"every torque column reads 0.*TorqueCur\{i\}"):
        identify([log], start)
