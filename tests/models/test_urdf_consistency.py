"""A URDF as vendors ship it: inertias no rigid body has are a warning, a repair or a refusal,
by the caller's choice; bodies that change no torque are never a reason to refuse."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from robustarm.config import ConfigError, load_experiment
from robustarm.config.builders import build
from robustarm.models.tree.build import from_urdf
from robustarm.models.tree.errors import RobotDescriptionError
from robustarm.models.tree.physics import MAX_LINKS, MAX_MOVING_JOINTS, InconsistentInertia

ROOT = Path(__file__).resolve().parents[2]
GEN3 = ROOT / "data" / "kinova_gen3" / "gen3.urdf"
BROKEN = 'ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.05"'  # 0.001 + 0.001 < 0.05
GOOD = 'ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"'


def _urdf(base: str, link1: str) -> str:
    return f"""<?xml version="1.0"?>
<robot name="arm">
  <link name="world"/>
  <joint name="weld" type="fixed"><parent link="world"/><child link="base"/></joint>
  <link name="base"><inertial><mass value="3.0"/><inertia {base}/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="9" velocity="2"/>
  </joint>
  <link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="2.0"/><inertia {link1}/>
  </inertial></link>
</robot>
"""


def test_a_body_welded_to_the_world_is_never_checked() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # not even a warning: it changes no torque
        model = from_urdf(_urdf(BROKEN, GOOD))
    assert model.n == 1


def test_an_inconsistent_moving_body_is_refused_warned_or_balanced() -> None:
    urdf = _urdf(GOOD, BROKEN)
    with pytest.raises(RobotDescriptionError, match=r"link 'l1': principal moments .* triangle"):
        from_urdf(urdf)
    with pytest.raises(RobotDescriptionError, match="balance_inertia = true"):
        from_urdf(urdf)
    with pytest.warns(InconsistentInertia, match=r"link .l1.*used as is"):
        from_urdf(urdf, inconsistent="warn")
    with pytest.warns(InconsistentInertia, match="link 'l1'.*balanced"):
        model = from_urdf(urdf, inconsistent="balance")
    inertia = np.asarray(model.tree.inertias[1].inertia)  # about the body's centre of mass
    mean = (0.001 + 0.001 + 0.05) / 3
    np.testing.assert_allclose(inertia, mean * np.eye(3), atol=1e-12)


def test_the_gen3_urdf_as_shipped(tmp_path: Path) -> None:
    """identify's start model: one warning, for shoulder_link (base_link is welded); a plant:
    refused with the repair named, and built with it."""
    with pytest.warns(InconsistentInertia) as caught:
        model = from_urdf(GEN3, inconsistent="warn")
    assert model.n == 7
    said = [str(w.message) for w in caught]
    assert any("shoulder_link" in s for s in said) and not any("base_link" in s for s in said)
    experiment = tmp_path / "gen3.toml"
    experiment.write_text(
        f"""name = "gen3"
[plant]
urdf = "{GEN3}"
[trajectory]
type = "hold"
position = [0.0, 0.3, 0.0, 1.0, 0.0, 0.5, 0.0]
[controller]
type = "computed_torque"
Kp = [100.0, 100.0, 100.0, 100.0, 100.0, 100.0, 100.0]
Kd = [20.0, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0]
[simulation]
t_final = 0.01
""",
        encoding="utf-8",
    )
    with pytest.raises(ConfigError, match=r"shoulder_link.*balance_inertia = true"):
        build(load_experiment(experiment))
    with pytest.warns(InconsistentInertia, match=r"shoulder_link.*balanced"):
        e = build(load_experiment(experiment, ("plant.balance_inertia=true",)))
    assert e.plant.n == 7


def test_models_larger_than_robustarm_takes_are_refused_before_pinocchio() -> None:
    links = "".join(f'<link name="l{i}"/>' for i in range(MAX_LINKS + 1))
    with pytest.raises(
        RobotDescriptionError, match=f"over the {MAX_MOVING_JOINTS} and {MAX_LINKS}"
    ):
        from_urdf(f'<robot name="big">{links}</robot>')
    joints = "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{i + 1}"/>'
        '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for i in range(MAX_MOVING_JOINTS + 1)
    )
    body = "".join(f'<link name="l{i}"/>' for i in range(MAX_MOVING_JOINTS + 2))
    with pytest.raises(RobotDescriptionError, match=f"{MAX_MOVING_JOINTS + 1} moving joints"):
        from_urdf(f'<robot name="long">{body}{joints}</robot>')


def test_a_urdf_that_is_not_a_file_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(RobotDescriptionError, match="a device, expected a file"):
        from_urdf("/dev/zero")
    with pytest.raises(RobotDescriptionError, match="a folder, expected a file"):
        from_urdf(tmp_path)


def test_what_urdfdom_says_in_one_generic_line_is_named() -> None:
    """An orphan link, a NaN origin, a mass of 1e300 (blamed on 'joint moves no mass')."""
    orphan = _urdf(GOOD, GOOD).replace("</robot>", '<link name="stray"/></robot>')
    with pytest.raises(
        RobotDescriptionError, match=r"\['world', 'stray'\] are each attached by no"
    ):
        from_urdf(orphan)
    nan = _urdf(GOOD, GOOD).replace('<origin xyz="0 0 0.1"/>', '<origin xyz="nan 0 0.1"/>')
    with pytest.raises(RobotDescriptionError, match=r"joint 'j1': origin xyz = 'nan 0 0.1'"):
        from_urdf(nan)
    heavy = _urdf(GOOD, GOOD).replace('<mass value="2.0"/>', '<mass value="1e300"/>')
    with pytest.raises(RobotDescriptionError, match=r"link 'l1': mass = 1e\+300 kg.*beyond any"):
        from_urdf(heavy)


def test_a_joint_that_moves_no_mass_is_a_warning_for_a_start_model_and_refused_to_simulate() -> (
    None
):
    """identify reads its start model with inconsistent="warn": a massless moving leaf (a
    vendor's empty tool link) makes B(q) singular, which the fit is there to correct; a plant
    to simulate (the default, "refuse") still gets the one line."""
    massless = _urdf(GOOD, 'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"').replace(
        '<mass value="2.0"/>', '<mass value="0"/>'
    )
    with pytest.warns(InconsistentInertia, match="joint 'j1' moves no mass or inertia"):
        model = from_urdf(massless, inconsistent="warn")
    assert model.n == 1
    with pytest.raises(RobotDescriptionError, match="joint 'j1' moves no mass or inertia"):
        from_urdf(massless)
