"""The compiled rigid-body tree (robustarm.models.tree.recursions.rigid_body) against Pinocchio,
and in the loop.

Cross-checks: RNEA, CRBA, the bias C q̇ + g, g, ABA and the Coriolis matrix, run as Python (taped
into C they are the compiled loop's)
from the packed tree, equal Pinocchio's own algorithms on the built-in trees (with a payload and
with armature too) and on a branching tree of unaligned revolute and prismatic joints, to 1e-10
relative to the size of the result, at random states. Then the compiled closed loop on trees
equals the reference loop (which calls Pinocchio) to 1e-9, and ``engine="auto"`` picks it.
"""

from __future__ import annotations

import zlib

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

from robustarm import (  # noqa: E402
    AdaptiveRho,
    ComputedTorque,
    FixedRho,
    Plant,
    RobustInverseDynamics,
    simulate,
)
from robustarm.control import ConstantGain  # noqa: E402
from robustarm.control.pd_plus import PDPlus  # noqa: E402
from robustarm.fast import compiled_support  # noqa: E402
from robustarm.fast.packing import pack_model  # noqa: E402
from robustarm.models.friction import Friction  # noqa: E402
from robustarm.models.robots import load_robot  # noqa: E402
from robustarm.models.tree.model import PinocchioModel  # noqa: E402
from robustarm.models.tree.recursions import rigid_body  # noqa: E402
from robustarm.models.tree.recursions.tree_pack import pack_tree  # noqa: E402
from robustarm.models.tree.wrong_copy import ParameterChange, wrong_copy  # noqa: E402
from robustarm.trajectories import Sinusoid  # noqa: E402

# The recursions run as Python here, and the loops compile Panda-sized C: the full suite's.
pytestmark = pytest.mark.slow

TOLERANCE = 1e-10


# -- the kernels, run as Python (the C engine runs them taped: robustarm.codegen.tape) --------

_rnea, _bias, _gravity = rigid_body.rnea_into, rigid_body.bias_into, rigid_body.gravity_into
_crba, _aba, _coriolis = rigid_body.crba_into, rigid_body.aba_into, rigid_body.coriolis_into


# -- the trees ---------------------------------------------------------------------------------


def _branching_tree(rng: np.random.Generator):
    """Five joints, two branches off joint 1 (depth-first, as Pinocchio needs), every joint type
    the packer takes: revolute and prismatic, unaligned and aligned; random bodies, armature and
    a gravity with an angular part."""
    tree = pin.Model()

    def unit() -> np.ndarray:
        u = rng.standard_normal(3)
        return u / np.linalg.norm(u)

    def add(parent: int, joint, name: str) -> int:
        j = tree.addJoint(parent, joint, pin.SE3.Random(), name)
        tree.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Random())
        return j

    j1 = add(0, pin.JointModelRevoluteUnaligned(unit()), "j1")
    j2 = add(j1, pin.JointModelPrismaticUnaligned(unit()), "j2")
    add(j2, pin.JointModelRY(), "j3")
    j4 = add(j1, pin.JointModelPY(), "j4")
    add(j4, pin.JointModelRX(), "j5")
    tree.armature = rng.uniform(0.0, 1.0, tree.nv)
    tree.gravity = pin.Motion(rng.standard_normal(6))
    return tree


def _with_armature(name: str, rng: np.random.Generator):
    tree = load_robot(name).pinocchio_model()
    tree.armature = rng.uniform(0.05, 2.0, tree.nv)
    return tree


def _trees() -> dict[str, object]:
    rng = np.random.default_rng(7)
    trees = {
        name: load_robot(name).pinocchio_model()
        for name in ("two_link_pinocchio", "scara_pinocchio", "panda", "ur5")
    }
    trees["panda + 2 kg payload"] = load_robot("panda").with_payload(2.0).pinocchio_model()
    trees["scara + payload"] = load_robot("scara_pinocchio").with_payload(0.5).pinocchio_model()
    trees["ur5 + armature"] = _with_armature("ur5", rng)
    trees["panda + armature"] = _with_armature("panda", rng)
    trees["scara + armature"] = _with_armature("scara_pinocchio", rng)
    trees["branching, unaligned"] = _branching_tree(rng)
    return trees


TREES = _trees()


def _close(ours: np.ndarray, theirs: np.ndarray, what: str) -> None:
    scale = max(1.0, float(np.abs(theirs).max()))
    error = float(np.abs(ours - theirs).max()) / scale
    assert error <= TOLERANCE, f"{what}: relative error {error:.2e}"


@pytest.mark.parametrize("name", list(TREES))
def test_recursive_algorithms_equal_pinocchio(name: str) -> None:
    tree = TREES[name]
    data = tree.createData()
    theta = pack_tree(tree)
    assert not isinstance(theta, str), theta
    n = tree.nv
    work = rigid_body.work_array(n)
    out, B, C = np.empty(n), np.empty((n, n)), np.empty((n, n))
    rng = np.random.default_rng(zlib.crc32(name.encode()))
    for _ in range(20):
        q, dq, ddq, tau = rng.uniform(-2.0, 2.0, (4, n))
        _rnea(theta, q, dq, ddq, out, work)
        _close(out, pin.rnea(tree, data, q, dq, ddq), "rnea")
        _bias(theta, q, dq, out, work)
        _close(out, pin.nonLinearEffects(tree, data, q, dq), "nonLinearEffects")
        _gravity(theta, q, out, work)
        _close(out, pin.computeGeneralizedGravity(tree, data, q), "gravity")
        _crba(theta, q, B, work)
        M = pin.crba(tree, data, q)
        _close(B, np.triu(M) + np.triu(M, 1).T, "crba")
        _aba(theta, q, dq, tau, out, work)
        _close(out, pin.aba(tree, data, q, dq, tau), "aba")
        _coriolis(theta, q, dq, C, work)
        _close(C, pin.computeCoriolisMatrix(tree, data, q, dq), "computeCoriolisMatrix")


def test_aba_takes_tau_and_out_as_one_array() -> None:
    """The compiled loop runs ABA in place on τ − F(q̇)."""
    tree = TREES["panda"]
    theta = pack_tree(tree)
    rng = np.random.default_rng(1)
    q, dq, tau = rng.uniform(-1.0, 1.0, (3, 7))
    work = rigid_body.work_array(7)
    separate, inplace = np.empty(7), tau.copy()
    _aba(theta, q, dq, tau, separate, work)
    _aba(theta, q, dq, inplace, inplace, work)
    np.testing.assert_array_equal(separate, inplace)


def test_what_the_packer_refuses() -> None:
    helical = pin.Model()
    j = helical.addJoint(0, pin.JointModelHX(0.1), pin.SE3.Identity(), "screw")
    helical.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Identity())
    assert "JointModelHX" in pack_tree(helical)
    spherical = pin.Model()
    spherical.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    assert isinstance(pack_tree(spherical), str)
    assert isinstance(pack_tree(pin.Model()), str)
    # Joint 3's parent is joint 1, but joint 2 (a child of joint 1 too) came between them and
    # joint 4 is a child of joint 2: not depth-first.
    mixed = pin.Model()
    for parent, name in ((0, "a"), (1, "b"), (1, "c"), (2, "d")):
        mixed.addJoint(parent, pin.JointModelRZ(), pin.SE3.Random(), name)
    assert "depth-first" in pack_tree(mixed)


def test_a_helical_tree_takes_the_reference_loop() -> None:
    tree = pin.Model()
    j = tree.addJoint(0, pin.JointModelHZ(0.05), pin.SE3.Identity(), "screw")
    tree.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Identity())
    model = PinocchioModel(tree)
    reason = pack_model(model)
    assert isinstance(reason, str) and "JointModelHZ" in reason
    controller = ComputedTorque(model, [10.0], [5.0])
    assert compiled_support(Plant(model), controller) is not None
    traj = Sinusoid.raised_cosine(start=(0.0,), amplitude=(0.1,), omega=(1.0,))
    assert simulate(Plant(model), controller, traj, t_final=0.01).t.size == 11


# -- the closed loop ---------------------------------------------------------------------------


def _wrong_panda(panda: PinocchioModel) -> PinocchioModel:
    """The experiments' controller model: every body's mass and inertia 20 % high."""
    changes = [
        ParameterChange(joint, quantity, "scale", 1.2)
        for joint in panda.joint_names
        for quantity in ("mass", "inertia")
    ]
    return wrong_copy(panda, changes)


PANDA = load_robot("panda")
PANDA_HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
PANDA_TRAJ = Sinusoid(
    offset=tuple(PANDA_HOME),
    amplitude=(0.3,) * 7,
    omega=(1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2),
    phase=(-np.pi / 2,) * 7,
)
KP, KD = [100.0] * 7, [20.0] * 7


def _controllers(model: PinocchioModel) -> dict[str, object]:
    return {
        "computed torque": ComputedTorque(model, KP, KD),
        "robust, adaptive rho, V̇ from the plant": RobustInverseDynamics(
            model, KP, KD, AdaptiveRho(100.0), epsilon=0.05
        ),
        "robust, fixed rho, V̇ by difference": RobustInverseDynamics(
            model, KP, KD, FixedRho(5.0), epsilon=0.05, vdot_source="difference"
        ),
        # PD+'s feedback is not scaled by B̂: gains the light wrist joints take at 1 kHz.
        "PD+": PDPlus(model, ConstantGain((30.0,) * 7), ConstantGain((3.0,) * 7)),
    }


def _same_run(a, b, tol: float) -> None:
    assert a.diverged == b.diverged and a.t.size == b.t.size
    for name in ("q", "dq", "tau"):
        x, y = getattr(a, name), getattr(b, name)
        scale = max(1.0, float(np.abs(y).max()))
        assert float(np.abs(x - y).max()) <= tol * scale, name
    assert set(a.signals) == set(b.signals)
    for name, x in a.signals.items():
        y = b.signals[name]
        scale = max(1.0, float(np.abs(y).max()))
        assert float(np.abs(x - y).max()) <= tol * scale, name


@pytest.mark.parametrize("law", list(_controllers(PANDA)))
def test_panda_compiled_equals_the_reference_loop(law: str) -> None:
    """A 0.3 s Panda run with a 1 kg payload the 20 %-wrong model does not know."""
    plant = Plant(PANDA.with_payload(1.0))
    controller = _controllers(_wrong_panda(PANDA))[law]
    assert compiled_support(plant, controller) is None
    options = {"t_final": 0.3, "q0": PANDA_HOME}
    fast = simulate(plant, controller, PANDA_TRAJ, engine="compiled", **options)
    reference = simulate(plant, controller, PANDA_TRAJ, engine="reference", **options)
    assert not reference.diverged
    _same_run(fast, reference, 1e-9)


def test_ur5_with_friction_and_substeps() -> None:
    """Friction on the plant and the model, armature, two RK4 substeps per sample."""
    ur5 = load_robot("ur5")
    tree = ur5.pinocchio_model()
    tree.armature = np.full(6, 0.3)
    friction = Friction(viscous=(0.5,) * 6, coulomb=(0.2,) * 6)
    plant = Plant(PinocchioModel(tree, friction, ur5.tip_frame))
    model = PinocchioModel(ur5.pinocchio_model(), Friction(viscous=(0.4,) * 6))
    traj = Sinusoid.raised_cosine(start=(0.0,) * 6, amplitude=(0.4,) * 6, omega=(2.0,) * 6)
    for controller in (
        ComputedTorque(model, [80.0] * 6, [16.0] * 6),
        RobustInverseDynamics(model, [80.0] * 6, [16.0] * 6, AdaptiveRho(50.0), epsilon=0.1),
    ):
        options = {"t_final": 0.2, "substeps": 2, "dq0": np.full(6, 0.1)}
        fast = simulate(plant, controller, traj, engine="compiled", **options)
        reference = simulate(plant, controller, traj, engine="reference", **options)
        _same_run(fast, reference, 1e-9)


def test_auto_runs_trees_compiled(monkeypatch) -> None:
    from robustarm.fast import engine

    calls = []
    original = engine.simulate_compiled

    def spy(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(engine, "simulate_compiled", spy)
    controller = ComputedTorque(PANDA, KP, KD)
    packed = pack_model(PANDA)
    assert not isinstance(packed, str) and packed.is_tree
    r = simulate(Plant(PANDA), controller, PANDA_TRAJ, t_final=0.05, q0=PANDA_HOME)
    assert calls == [1] and r.t.size == 51 and not r.diverged


def test_a_batch_of_trees_equals_its_single_runs() -> None:
    from robustarm.fast import simulate_batch

    plant = Plant(PANDA.with_payload(1.0))
    controller = _controllers(_wrong_panda(PANDA))["robust, adaptive rho, V̇ from the plant"]
    q0 = np.stack([PANDA_HOME, PANDA_HOME + 0.05])
    batch = simulate_batch(plant, controller, PANDA_TRAJ, t_final=0.1, q0=q0, threads=1)
    for b in range(2):
        single = simulate(plant, controller, PANDA_TRAJ, t_final=0.1, q0=q0[b])
        _same_run(batch.result(b), single, 1e-12)


def test_a_tree_controller_on_a_closed_form_plant() -> None:
    """Mixed kinds share one loop: the seed's arm as a tree in the controller, closed form in
    the plant (and the other way round)."""
    from robustarm import TwoLinkArm, seed_reference

    tree, arm = load_robot("two_link_pinocchio"), TwoLinkArm()
    for plant_model, model in ((arm, tree), (tree, arm)):
        for controller in (
            ComputedTorque(model, [49.0, 68.0], [15.0, 28.0]),
            RobustInverseDynamics(
                model, [49.0, 68.0], [15.0, 28.0], AdaptiveRho(1000.0), epsilon=0.07
            ),  # a boundary layer: the pure unit vector amplifies the last bit (test_fast)
        ):
            plant = Plant(plant_model)
            fast = simulate(plant, controller, seed_reference(), t_final=0.5, engine="compiled")
            reference = simulate(
                plant, controller, seed_reference(), t_final=0.5, engine="reference"
            )
            _same_run(fast, reference, 1e-9)
