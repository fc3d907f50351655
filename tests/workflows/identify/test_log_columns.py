"""Logs as other arms' tools write them (the mapping of ``identify --columns``): columns the
mapping does not name may hold text (a ROS frame name, a status word) and are ignored; joints
numbered from 0 (UR's RTDE ``actual_q_0``, libfranka) read with ``first_joint = 0``; a value
that is not a number is named by the log's own column."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from robustarm.config import ConfigError
from robustarm.workflows.identify.data import LogColumns, read_columns, read_log


def _write(path: Path, header: list[str], rows: list[list[object]]) -> Path:
    lines = [",".join(header)] + [",".join(str(c) for c in row) for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _rows(k: int, extra: list[object]) -> list[object]:
    t = k * 1e-3
    return [t, np.sin(t), np.cos(t), 0.1 * t, 0.2 * t, 1.0 + t, 2.0 - t, *extra]


def test_unnamed_text_columns_are_ignored_and_joints_may_start_at_0(tmp_path: Path) -> None:
    header = ["time", "actual_q_0", "actual_q_1", "actual_qd_0", "actual_qd_1", "target_tau_0",
              "target_tau_1", "frame_id", "robot_mode"]  # fmt: skip
    log_path = _write(tmp_path / "rtde.csv", header,
                      [_rows(k, ["base_link", "RUNNING"]) for k in range(50)])  # fmt: skip
    mapping = tmp_path / "columns.toml"
    mapping.write_text('[log]\nt = "time"\nq = "actual_q_{i}"\ndq = "actual_qd_{i}"\n'
                       'tau = "target_tau_{i}"\nfirst_joint = 0\n', encoding="utf-8")  # fmt: skip
    log = read_log(log_path, 2, read_columns(mapping))
    assert log.q.shape == (50, 2) and log.dq is not None
    np.testing.assert_allclose(log.q[:, 0], np.sin(np.arange(50) * 1e-3))
    np.testing.assert_allclose(log.tau[:, 1], 2.0 - np.arange(50) * 1e-3)


def test_a_text_cell_in_a_used_column_is_named_by_its_column(tmp_path: Path) -> None:
    rows = [_rows(k, []) for k in range(20)]
    rows[7][2] = "n/a"
    header = ["t", "Position1", "Position2", "Velocity1", "Velocity2", "Torque1", "Torque2"]
    path = _write(tmp_path / "log.csv", header, rows)
    columns = LogColumns(q="Position{i}", dq="Velocity{i}", tau="Torque{i}")
    with pytest.raises(ConfigError, match=r"'n/a' in column 'Position2' \(sample 8\)"):
        read_log(path, 2, columns)
    rows[7][2] = "nan"
    _write(path, header, rows)
    with pytest.raises(ConfigError, match=r"q2 \(column 'Position2'\) is not a finite number"):
        read_log(path, 2, columns)


def test_first_joint_is_0_or_1() -> None:
    with pytest.raises(ConfigError, match="first_joint"):
        LogColumns(first_joint=2)


def test_bounds_far_beyond_the_datas_scale_are_said_to_be_uninformative() -> None:
    from robustarm.workflows.identify.uncertainty import Uncertainty

    common = dict(alpha=2.0, Phi_residual=1.0, B_M=100.0, Q_M=5.0, K_norm=0.0,
                  rho0=float("nan"), rho1=float("nan"), plants=200, states=200)  # fmt: skip
    fine = Uncertainty(Phi=30.0, B_m=0.2, tau_peak=50.0, B_hat_max=4.0, **common)
    assert fine.uninformative == ""
    assert not any("not informative" in line for line in fine.describe())
    wild = Uncertainty(Phi=6.7e12, B_m=1.7e-13, tau_peak=48.0, B_hat_max=4.9, **common)
    assert "Φ is" in wild.uninformative and "1/B_m" in wild.uninformative
    assert any("not informative" in line for line in wild.describe())
    assert wild.as_dict()["uninformative"] == wild.uninformative


def test_lock_removes_a_urdf_joint_the_log_does_not_have(tmp_path: Path) -> None:
    """identify --lock: a vendor URDF with gripper fingers against a log of the arm's joints."""
    from robustarm.workflows.identify.command import start_model

    inertia = '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>'

    def link(name: str) -> str:
        return (f'<link name="{name}"><inertial><origin xyz="0.1 0 0"/><mass value="1.0"/>'
                f"{inertia}</inertial></link>")  # fmt: skip

    def joint(name: str, parent: str, child: str, kind: str = "revolute") -> str:
        return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
                f'<child link="{child}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>'
                '<limit lower="-1" upper="1" effort="9" velocity="2"/></joint>')  # fmt: skip

    urdf = tmp_path / "arm_with_finger.urdf"
    urdf.write_text('<robot name="arm"><link name="world"/>' + link("l1") + link("finger")
                    + joint("j1", "world", "l1") + joint("finger_joint", "l1", "finger",
                                                          "prismatic") + "</robot>",
                    encoding="utf-8")  # fmt: skip
    assert start_model(str(urdf), {}).n == 2
    assert start_model(str(urdf), {}, ("finger_joint",)).n == 1
    with pytest.raises(ConfigError, match="no joints named"):
        start_model(str(urdf), {}, ("thumb",))
    with pytest.raises(ConfigError, match="--lock"):
        start_model("two_link", {}, ("j1",))
