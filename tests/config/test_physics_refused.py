"""Model files that no rigid body can have are refused, naming the body, quantity and value."""

from __future__ import annotations

from pathlib import Path

import pytest

from robustarm.cli import main

URDF = """<robot name="arm">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="{mass}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
</robot>
"""
GOOD = {"mass": "2.0", "ixx": "0.01", "iyy": "0.05", "izz": "0.05"}
EXPERIMENT = """
name = "physics"
[plant]
urdf = "{urdf}"
[trajectory]
type = "hold"
position = [0.1]
[controller]
type = "computed_torque"
Kp = [49]
Kd = [14]
[simulation]
t_final = 0.01
"""
CASES = [
    ("negative mass", {"mass": "-5"}, "link 'link1': mass = -5: expected a mass >= 0 [kg]"),
    ("nan mass", {"mass": "nan"}, "link 'link1': mass = 'nan': expected a finite number"),
    (
        "zero mass and inertia",
        {"mass": "0", "ixx": "0", "iyy": "0", "izz": "0"},
        "joint 'joint1' moves no mass or inertia",
    ),
    (
        "inertia not positive semidefinite",
        {"ixx": "-1", "iyy": "-1"},
        "link 'link1': inertia tensor",
    ),
    (
        "triangle inequality",
        {"ixx": "0.01", "iyy": "0.01", "izz": "0.05"},
        "break the triangle inequality",
    ),
    (
        "massless link with inertia",
        {"mass": "0"},
        "link 'link1': mass = 0 with inertia",
    ),
]


def _experiment(tmp_path: Path, **values: str) -> Path:
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(URDF.format(**(GOOD | values)), encoding="utf-8")
    path = tmp_path / "experiment.toml"
    path.write_text(EXPERIMENT.format(urdf=urdf), encoding="utf-8")
    return path


def test_the_good_arm_runs(tmp_path) -> None:
    assert main(["run", str(_experiment(tmp_path)), "--out", str(tmp_path / "out")]) == 0


@pytest.mark.parametrize(("values", "expected"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_an_unphysical_urdf_is_refused(tmp_path, capfd, values, expected) -> None:
    path = _experiment(tmp_path, **values)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capfd.readouterr().err
    assert expected in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_change_that_makes_a_body_unphysical_is_refused(tmp_path, capfd) -> None:
    path = _experiment(tmp_path)
    text = path.read_text(encoding="utf-8")
    text += '[[model.changes]]\ntarget = "joint1"\nquantity = "mass"\noperation = "scale"\n'
    text += "value = -1\n"
    path.write_text(text, encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    assert "mass" in capfd.readouterr().err


def test_a_closed_form_link_without_mass_or_inertia_is_refused(tmp_path, capfd) -> None:
    path = tmp_path / "massless.toml"
    text = EXPERIMENT.replace('urdf = "{urdf}"', 'robot = "two_link"\n[plant.params]\n')
    text = text.replace("position = [0.1]", "position = [0.1, 0.2]")
    text = text.replace("Kp = [49]", "Kp = [49, 64]").replace("Kd = [14]", "Kd = [14, 16]")
    text = text.replace("[plant.params]\n", "[plant.params]\nm_l2 = 0\nI_l2 = 0\n")
    path.write_text(text, encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capfd.readouterr().err
    assert "plant: the joint-space inertia B(q) is not positive definite" in err
