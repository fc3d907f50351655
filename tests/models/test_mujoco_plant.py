"""MuJoCo as an independent plant: the same tree compiled and stepped by MuJoCo."""

from __future__ import annotations

import re
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pytest

pytest.importorskip("mujoco")

from robustarm.cli import main
from robustarm.config import ConfigError, load_experiment
from robustarm.config.builders import build
from robustarm.experiments import resolve_experiment
from robustarm.simulate import run_simulation

# The seed's arm as a rigid-body tree, plant and (the right) model: MuJoCo takes trees only.
TWO_LINK_TREE = Path(__file__).with_name("two_link_tree.toml")


def _pair(name: str, *sets: str):  # type: ignore[no-untyped-def]
    robustarm = build(load_experiment(resolve_experiment(name), sets))
    mujoco = build(load_experiment(resolve_experiment(name), (*sets, "plant.engine=mujoco")))
    return robustarm, mujoco


def _run(e):  # type: ignore[no-untyped-def]
    return run_simulation(e.plant, e.controller, e.trajectory, e.options)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "sets"),
    [
        (str(TWO_LINK_TREE), ()),
        ("seed_scara_k1000", ("controller.epsilon=0.07",)),
        ("panda_computed_torque", ("simulation.t_final=10",)),
    ],
    ids=["two_link", "scara_tree", "panda"],
)
def test_mujoco_and_robustarm_plants_agree_without_damping_or_friction(name: str, sets) -> None:
    """Friction, damping and armature off, MuJoCo's RK4 at the same step: 10 s within 1e-6 rad
    (measured: 6e-16 to 2e-15 rad)."""
    ours, theirs = _pair(name, *sets)
    assert theirs.plant.engine is not None and ours.plant.engine is None
    a, b = _run(ours), _run(theirs)
    assert a.t[-1] == pytest.approx(10.0) and not a.diverged and not b.diverged
    assert np.max(np.abs(a.q - b.q)) <= 1e-6


def test_damping_friction_loss_and_armature_change_the_plant() -> None:
    sets = ("simulation.t_final=1", "plant.mujoco.damping=[2, 1, 1, 1, 0.5, 0.5, 0.5]",
            "plant.mujoco.frictionloss=[1, 1, 1, 1, 0.3, 0.3, 0.3]",
            "plant.mujoco.armature=[0.1, 0.1, 0.1, 0.1, 0.05, 0.05, 0.05]")  # fmt: skip
    ours, theirs = _pair("panda_computed_torque", *sets)
    assert 'damping="2.0"' in theirs.plant.engine.xml
    a, b = _run(ours), _run(theirs)
    assert not b.diverged and np.max(np.abs(a.q - b.q)) > 1e-4


def test_the_plant_s_friction_is_mujoco_s_too() -> None:
    """[plant.friction] (an identified model's) is not dropped by switching the engine: its
    viscous part is MuJoCo's damping, and with viscous friction alone the plants agree."""
    viscous = "plant.friction.viscous=[0.5, 0.4, 0.3, 0.3, 0.1, 0.1, 0.1]"
    ours, theirs = _pair("panda_computed_torque", "simulation.t_final=2", viscous)
    assert 'damping="0.5"' in theirs.plant.engine.xml and 'damping="0.1"' in theirs.plant.engine.xml
    a, b = _run(ours), _run(theirs)
    assert np.max(np.abs(a.q - b.q)) <= 1e-6
    coulomb = "plant.friction.coulomb=[0.2, 0.2, 0.2, 0.2, 0.1, 0.1, 0.1]"
    _, dry = _pair("panda_computed_torque", "simulation.t_final=2", coulomb,
                   "plant.mujoco.frictionloss=[0.1, 0.1, 0.1, 0.1, 0, 0, 0]")  # fmt: skip
    losses = re.findall(r'frictionloss="([^"]*)"', dry.plant.engine.xml)
    assert [float(v) for v in losses] == [0.1 + 0.2] * 4 + [0.1] * 3  # the sum, exactly


def test_the_mjcf_escapes_names_and_compiles() -> None:
    from robustarm.models.robots import load_robot
    from robustarm.models.tree.mjcf import tree_mjcf

    tree = load_robot("panda")
    xml = tree_mjcf(tree)
    assert xml.count("<body ") == 7 and 'integrator="RK4"' in xml and 'contact="disable"' in xml
    with pytest.raises(ConfigError, match=r"damping has 2 values: expected 7"):
        tree_mjcf(tree, damping=(1.0, 2.0))


@pytest.mark.parametrize(
    ("sets", "said"),
    [
        (
            ("plant.engine=mujoco", "plant.robot=two_link"),
            "needs a rigid-body tree, not a TwoLinkArm",
        ),
        (("plant.engine=mujoco", "plant.mujoco.armature=[1]"), "armature has 1 values: expected 2"),
        (("plant.engine=bullet",), "plant.engine"),
        (("plant.engine=mujoco", "plant.mujoco.damping=[-1, 0]"), "expected finite values >= 0"),
    ],
    ids=["closed_form", "bad_length", "unknown_engine", "negative_damping"],
)
def test_bad_mujoco_plants_are_one_line_exit_2_and_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], sets: tuple[str, ...], said: str
) -> None:
    out = tmp_path / "run"
    argv = ["run", str(TWO_LINK_TREE), "--out", str(out)]
    for s in sets:
        argv += ["--set", s]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and said in err[0], err
    assert not out.exists()


GEN3 = Path(__file__).with_name("gen3_vendor.toml")  # the vendor's URDF, balanced


def test_mujoco_s_own_urdf_parser_builds_the_plant_robustarm_builds() -> None:
    """plant.mujoco.source = "urdf": MuJoCo reads the vendor's Gen3 URDF itself (its parser,
    its compiler); closed loop, 2 s, it agrees with robustarm's plant from the same file
    (measured 7.8e-16 rad) and with the tree's MJCF."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the vendor's shoulder link, balanced: said elsewhere
        ours = build(load_experiment(GEN3, ()))
        theirs = build(load_experiment(GEN3, ("plant.engine=mujoco", "plant.mujoco.source=urdf")))
    assert "<robot" in theirs.plant.engine.xml and "<visual" not in theirs.plant.engine.xml
    a, b = _run(ours), _run(theirs)
    assert not b.diverged and b.t[-1] == pytest.approx(2.0)
    assert np.max(np.abs(a.q - b.q)) <= 1e-6


def _unbalanced_base(tmp_path: Path) -> Path:
    """The Gen3 with its shoulder link made consistent but its base link (welded to the world,
    which robustarm ignores) left as shipped: robustarm builds it, MuJoCo's compiler refuses."""
    source = (GEN3.parent / "../../data/kinova_gen3/gen3.urdf").resolve().read_text()
    fixed = source.replace(
        'ixx="0.01457" ixy="1E-06" ixz="2E-07" iyy="0.004831" iyz="0.000148" izz="0.000409"',
        'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"',
    )
    assert fixed != source
    path = tmp_path / "gen3_base.urdf"
    path.write_text(fixed, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("sets", "said"),
    [
        (("two_link_tree",), "must be a URDF (plant.urdf)"),  # a built-in tree robot
        (("plant.payload=1.0",), "no payload and no locked joints"),
        (
            ("plant.urdf={unbalanced}", "plant.balance_inertia=false"),
            "MuJoCo (its URDF parser) refuses it: Error: inertia must satisfy A + B >= C",
        ),
    ],
    ids=["built_in_robot", "payload", "mujoco_refuses"],
)
def test_bad_urdf_sources_are_one_line_exit_2_and_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], sets: tuple[str, ...], said: str
) -> None:
    out = tmp_path / "run"
    experiment = TWO_LINK_TREE if sets == ("two_link_tree",) else GEN3
    argv = ["run", str(experiment), "--out", str(out), "--set", "plant.engine=mujoco",
            "--set", "plant.mujoco.source=urdf"]  # fmt: skip
    for s in sets if experiment == GEN3 else ():
        if "{unbalanced}" in s:
            s = s.format(unbalanced=_unbalanced_base(tmp_path))
        argv += ["--set", s]
    assert main(argv) == 2
    err = [line for line in capsys.readouterr().err.strip().splitlines()
           if "InconsistentInertia" not in line]  # fmt: skip
    assert len(err) == 1 and said in err[0], err
    assert not out.exists()


def test_a_mujoco_plant_is_controlled_by_the_exported_c_law() -> None:
    """engine="auto" puts the law's exported library in the controller's place (the C that the
    robot runs); it agrees with the Python law (engine="reference") on the same MuJoCo plant."""
    import importlib

    from robustarm.fast.controller_lib import CompiledController

    simulate_module = importlib.import_module("robustarm.simulate")
    _, theirs = _pair("panda_computed_torque", "simulation.t_final=1")
    assert isinstance(simulate_module._exported_controller(theirs.controller), CompiledController)
    c_law = _run(theirs)
    python_law = run_simulation(theirs.plant, theirs.controller, theirs.trajectory,
                                theirs.options, engine="reference")  # fmt: skip
    np.testing.assert_allclose(c_law.q, python_law.q, rtol=0, atol=1e-9)
    assert sorted(c_law.signals) == sorted(python_law.signals)


CONDITIONS = (  # noisy, quantized encoders, the velocity differenced, a delay, limits, a push
    "sensors.noise_q=[1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4]",
    "sensors.resolution=[1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5]",
    "sensors.velocity=difference",
    "simulation.delay_samples=1",
    "actuators.torque_limit=[80, 80, 80, 80, 12, 12, 12]",
    "actuators.rate_limit=[4e4, 4e4, 4e4, 4e4, 4e4, 4e4, 4e4]",
    "disturbance.amplitude=[2, 2, 1, 1, 0.5, 0.5, 0.5]",
    "disturbance.omega=[3, 3, 3, 3, 3, 3, 3]",
    "simulation.substeps=2",
)


@pytest.mark.parametrize("sets", [(), CONDITIONS], ids=["ideal", "real-arm conditions"])
def test_the_compiled_loop_steps_mujoco_as_the_python_loop_does(sets: tuple[str, ...]) -> None:
    """The compiled loop calls mj_step itself (the law's exported C, MuJoCo's struct in C):
    bit for bit the reference loop driving MuJoCo with that same C law, conditions included."""
    import importlib

    from robustarm.fast.controller_lib import CompiledController
    from robustarm.fast.packing import mujoco_support

    simulate_module = importlib.import_module("robustarm.simulate")
    _, e = _pair("panda_robust", "simulation.t_final=1", "controller.vdot_source=difference",
                 *sets)  # fmt: skip
    assert mujoco_support(e.plant, e.controller) is None
    compiled = run_simulation(e.plant, e.controller, e.trajectory, e.options, engine="compiled")
    q, dq = e.options.initial_state(7)
    driven = simulate_module._simulate_reference(
        e.plant, CompiledController(e.controller), e.trajectory, e.options, q=q, dq=dq,
        sensors=e.options.active_sensors(7), progress=None,
    )  # fmt: skip
    assert not compiled.diverged and compiled.t[-1] == pytest.approx(1.0)
    np.testing.assert_array_equal(compiled.q, driven.q)
    np.testing.assert_array_equal(compiled.tau, driven.tau)
    assert sorted(compiled.signals) == sorted(driven.signals)
    if sets:  # the conditions are on, and the limits bite
        on = {"q_measured", "tau_command", "saturated", "tau_disturbance"}
        assert on <= set(compiled.signals)
        assert compiled.signals["saturated"].any()
    for name, values in compiled.signals.items():
        np.testing.assert_array_equal(values, driven.signals[name], err_msg=name)


def test_hostile_link_names_stay_names_in_the_mjcf(tmp_path: Path) -> None:
    """A URDF's names reach the MJCF as quoted XML attributes: quotes, angle brackets, a comment
    terminator and a line break cannot end the attribute or add an element."""
    import xml.etree.ElementTree as ET

    from robustarm.models.tree.build import from_urdf
    from robustarm.models.tree.mjcf import tree_mjcf

    hostile = 'j"1 --><body name="x"/>\n<!--'
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(f"""<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2"/><origin xyz="0.5 0 0"/>
    <inertia ixx="0.01" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name={quoteattr(hostile)} type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="10"/></joint>
</robot>""", encoding="utf-8")  # fmt: skip
    xml = tree_mjcf(from_urdf(urdf))
    bodies = ET.fromstring(xml).findall(".//body")
    assert len(bodies) == 1 and bodies[0].get("name") == hostile
    import mujoco

    mujoco.MjModel.from_xml_string(xml)  # and MuJoCo compiles it
