"""The compiled engine against the reference loop: same kernels, same results.

Every supported controller runs on the two-link arm and the SCARA through both engines of
``simulate``; the runs agree to 1e-10. The pure unit-vector law (ε = 0) chatters: its discrete
sliding mode amplifies a last-bit difference (BLAS and LAPACK round differently from the compiled
loops) by orders of magnitude per period once the error is small, so those runs are compared
over their first 0.5 s, and test_unit_vector_law_amplifies_the_last_bit shows the reference loop
is as sensitive to itself.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robustarm import (
    AdaptiveRho,
    BoundRho,
    ComputedTorque,
    FixedRho,
    Friction,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)
from robustarm import kernels as ops
from robustarm.config.controllers import CONTROLLERS
from robustarm.control import ConstantGain, NonlinearDerivativeGain, NonlinearProportionalGain
from robustarm.control.pd_plus import PDPlus
from robustarm.fast import compiled_support
from robustarm.models.closed_form.scara import ScaraArm, params_from_geometry
from robustarm.models.scara_geometry import WRONG
from robustarm.trajectories import Quintic

KP, KD = [49, 68], [15, 28]
WRONG_ARM = TwoLinkArm().replace(a1=0.5, a2=0.7)
TWO_LINK = {
    "computed_torque": (ComputedTorque(WRONG_ARM, KP, KD), 2.0),
    "fixed_layer": (RobustInverseDynamics(WRONG_ARM, KP, KD, FixedRho(16), epsilon=0.05), 2.0),
    "bound_layer": (
        RobustInverseDynamics(WRONG_ARM, KP, KD, BoundRho(0.3, 5.0, 100.0, 0.2), epsilon=0.1),
        2.0,
    ),
    "adaptive": (RobustInverseDynamics(WRONG_ARM, KP, KD, AdaptiveRho(1000)), 2.0),
    "adaptive_layer": (
        RobustInverseDynamics(WRONG_ARM, KP, KD, AdaptiveRho(1000), epsilon=0.07),
        2.0,
    ),
    "adaptive_difference": (
        RobustInverseDynamics(WRONG_ARM, KP, KD, AdaptiveRho(15), vdot_source="difference"),
        2.0,
    ),
    "fixed_unit_vector": (RobustInverseDynamics(WRONG_ARM, KP, KD, FixedRho(16)), 0.5),
    "bound_unit_vector": (
        RobustInverseDynamics(WRONG_ARM, KP, KD, BoundRho(0.3, 5.0, 100.0, 0.2)),
        0.5,
    ),
    "pd_plus_nonlinear": (PDPlus(TwoLinkArm().with_payload(0.5)), 2.0),
    "pd_plus_constant": (
        PDPlus(
            TwoLinkArm().with_payload(0.5),
            ConstantGain(((400.0, 20.0), (20.0, 300.0))),
            ConstantGain((80.0, 40.0)),
        ),
        2.0,
    ),
}


def _close(a, b, tol: float = 1e-10) -> None:
    """Equal to ``tol`` relative to the series' scale (absolute near zero)."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    scale = max(1.0, float(np.abs(b).max()))
    np.testing.assert_array_less(np.abs(a - b), tol * scale + 1e-300)


def _same_run(a, b, tol: float = 1e-10) -> None:
    assert a.diverged == b.diverged and a.message == b.message
    np.testing.assert_array_equal(a.t, b.t)
    for name in ("q", "dq", "tau", "q_ref", "dq_ref", "ddq_ref"):
        _close(getattr(a, name), getattr(b, name), tol)
    assert a.signals.keys() == b.signals.keys()
    for key in b.signals:
        _close(a.signals[key], b.signals[key], tol)


def _both(plant, controller, trajectory, **options):
    assert compiled_support(plant, controller) is None
    fast = simulate(plant, controller, trajectory, engine="compiled", **options)
    ref = simulate(plant, controller, trajectory, engine="reference", **options)
    return fast, ref


@pytest.mark.slow
@pytest.mark.parametrize("name", TWO_LINK)
def test_two_link_compiled_equals_reference(name: str) -> None:
    controller, t_final = TWO_LINK[name]
    fast, ref = _both(Plant(TwoLinkArm()), controller, seed_reference(), t_final=t_final)
    _same_run(fast, ref)
    auto = simulate(Plant(TwoLinkArm()), controller, seed_reference(), t_final=t_final)
    _same_run(auto, fast, 0.0)  # "auto" took the compiled path


REGISTERED = {
    f"{name}/{i}": entry.build(example, WRONG_ARM)
    for name, entry in CONTROLLERS.items()
    for i, example in enumerate(entry.examples)
}


@pytest.mark.parametrize("key", sorted(REGISTERED))
def test_every_registered_law_runs_compiled_like_the_reference(key: str) -> None:
    """A law joins the compiled engine by its registration alone (its C hand-written or taped
    from its Python): the two engines agree over 0.5 s on the seed's arm."""
    fast, ref = _both(Plant(TwoLinkArm()), REGISTERED[key], seed_reference(), t_final=0.5)
    _same_run(fast, ref)


@pytest.mark.slow
def test_friction_substeps_and_initial_state() -> None:
    friction = Friction(viscous=(2.0, 1.0), coulomb=(0.5, 0.3))
    plant = Plant(TwoLinkArm(joint_friction=friction))
    model = TwoLinkArm(dataclasses.replace(WRONG_ARM.params), Friction(viscous=(1.5, 1.0)))
    controller = RobustInverseDynamics(model, KP, KD, AdaptiveRho(100), epsilon=0.05)
    fast, ref = _both(
        plant, controller, seed_reference(), t_final=1.0, dt_control=2e-3, substeps=3,
        q0=np.array([0.3, -0.2]), dq0=np.array([0.1, 0.4]),
    )  # fmt: skip
    _same_run(fast, ref)


def _scara_gains(n: int = 4):
    return [30.0] * n, [11.0] * n


SCARA_REAL = ScaraArm()
SCARA_MODEL = ScaraArm(params_from_geometry(WRONG))
SCARA_REF = Quintic(
    times=(0.0, 1.0, 2.0), points=((0, 0, 0, 0), (0.8, -0.5, 0.05, 1.0), (0.2, 0.4, 0.1, -0.5))
)
SCARA = {
    "computed_torque": ComputedTorque(SCARA_MODEL, *_scara_gains()),
    "adaptive_layer": RobustInverseDynamics(
        SCARA_MODEL, *_scara_gains(), AdaptiveRho(1000), epsilon=0.07
    ),
    "bound_layer": RobustInverseDynamics(
        SCARA_MODEL, *_scara_gains(), BoundRho(0.2, 5.0, 20.0, 0.5), epsilon=0.1
    ),
    "difference": RobustInverseDynamics(
        SCARA_MODEL, *_scara_gains(), AdaptiveRho(15), vdot_source="difference", epsilon=0.05
    ),
    "pd_plus": PDPlus(
        SCARA_REAL.with_payload(0.5),
        # gains for natural frequencies near 10 rad/s on the SCARA's small inertias
        NonlinearProportionalGain(k=(0.25, 0.09, 1.2, 5e-5), c=(0.2,) * 4),
        NonlinearDerivativeGain(h=(0.126, 0.045, 0.6, 2.5e-5), r=(0.5,) * 4, s=(0.07,) * 4),
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", SCARA)
def test_scara_compiled_equals_reference(name: str) -> None:
    fast, ref = _both(Plant(SCARA_REAL), SCARA[name], SCARA_REF, t_final=2.0)
    assert not ref.diverged
    _same_run(fast, ref)


def test_scara_unit_vector_law_before_it_chatters() -> None:
    c = RobustInverseDynamics(SCARA_MODEL, *_scara_gains(), FixedRho(5.0))
    fast, ref = _both(Plant(SCARA_REAL), c, SCARA_REF, t_final=0.3)
    _same_run(fast, ref)


@pytest.mark.slow
def test_unit_vector_law_amplifies_the_last_bit() -> None:
    """The reference loop against itself from q0 a few ulps apart (of q̃(0) = π/2): the gap
    grows past 1e-8 in 1.5 s, as the gap between the two engines does, so no implementation
    could agree to 1e-10 over a long run of this law."""
    c = TWO_LINK["bound_unit_vector"][0]
    plant = Plant(TwoLinkArm())
    q0 = np.array([0.0, 1e-15])
    a = simulate(plant, c, seed_reference(), t_final=1.5, engine="reference")
    b = simulate(plant, c, seed_reference(), t_final=1.5, q0=q0, engine="reference")
    assert np.abs(a.q - b.q).max() > 1e-8


def test_divergence_is_reported_alike() -> None:
    ct = ComputedTorque(TwoLinkArm(), [1e6, 1e6], [2e3, 2e3])
    fast, ref = _both(
        Plant(TwoLinkArm()), ct, seed_reference(), t_final=5.0, dt_control=1e-2,
        divergence_bound=1e3,
    )  # fmt: skip
    assert fast.diverged and fast.message.startswith("diverged at t = ")
    _same_run(fast, ref, 1e-9)


def test_compiled_runs_are_deterministic() -> None:
    c = TWO_LINK["adaptive"][0]
    a = simulate(Plant(TwoLinkArm()), c, seed_reference(), t_final=3.0)
    b = simulate(Plant(TwoLinkArm()), c, seed_reference(), t_final=3.0)
    _same_run(a, b, 0.0)


def test_progress_is_reported() -> None:
    calls: list[tuple[int, int]] = []
    simulate(
        Plant(TwoLinkArm()), TWO_LINK["computed_torque"][0], seed_reference(), t_final=3.0,
        progress=lambda k, steps: calls.append((k, steps)),
    )  # fmt: skip
    assert calls == [(1000, 3000), (2000, 3000), (3000, 3000)]


class _MyController(ComputedTorque):
    """A subclass may change the arithmetic: it runs on the reference loop."""


def test_anything_else_falls_back_to_the_reference_loop(monkeypatch) -> None:
    from robustarm.fast import engine

    def refuse(*args, **kwargs):
        raise AssertionError("the compiled engine was used")

    subclass = _MyController(WRONG_ARM, KP, KD)
    assert compiled_support(Plant(TwoLinkArm()), subclass) is not None
    monkeypatch.setattr(engine, "simulate_compiled", refuse)
    r = simulate(Plant(TwoLinkArm()), subclass, seed_reference(), t_final=0.05)
    assert r.t.size == 51
    with pytest.raises(ValueError, match="compiled"):
        simulate(Plant(TwoLinkArm()), subclass, seed_reference(), t_final=0.05, engine="compiled")
    with pytest.raises(ValueError, match="engine"):
        simulate(Plant(TwoLinkArm()), subclass, seed_reference(), t_final=0.05, engine="fast")


def test_pinocchio_trees_run_compiled_like_the_closed_form() -> None:
    from robustarm.models.robots import load_robot

    tree = load_robot("two_link_pinocchio")
    assert compiled_support(Plant(tree), ComputedTorque(tree, KP, KD)) is None
    r = simulate(Plant(tree), ComputedTorque(tree, KP, KD), seed_reference(), t_final=0.05)
    closed = simulate(
        Plant(TwoLinkArm()), ComputedTorque(TwoLinkArm(), KP, KD), seed_reference(),
        t_final=0.05, engine="reference",
    )  # fmt: skip
    _close(r.q, closed.q, 1e-9)


def test_each_loop_is_keyed_by_what_it_was_generated_from() -> None:
    """A changed gain, plant or generator source names another loop; the same inputs the same."""
    from robustarm.fast import loop

    c = ComputedTorque(WRONG_ARM, KP, KD)
    same = loop.description(TwoLinkArm(), ComputedTorque(WRONG_ARM, KP, KD), ())
    assert loop.description(TwoLinkArm(), c, ()) == same
    assert loop.description(TwoLinkArm(), ComputedTorque(WRONG_ARM, KP, [15, 28.5]), ()) != same
    assert loop.description(TwoLinkArm().replace(a1=0.9), c, ()) != same
    assert loop.description(TwoLinkArm(), c, (0,)) != same
    files = {path.name for path in loop._generator_files()}
    assert {"robust.py", "common.py", "plant_c.py", "two_link.py", "rigid_body.py"} <= files
    assert {"loop_c.py", "metrics.py", "options.py", "source.py"} <= files


@pytest.mark.parametrize("name", ["sub", "add", "matvec", "matvec_add", "dot", "norm", "scale"])
def test_primitive_loops_equal_their_numpy_bodies(name: str, rng) -> None:
    M, a, b = rng.standard_normal((3, 3)), rng.standard_normal(3), rng.standard_normal(3)
    numpy_f = getattr(ops, f"{name}_into" if name not in ("dot", "norm") else name)
    loop = ops.COMPILED_AS[numpy_f]
    args = {"sub": (a, b), "add": (a, b), "matvec": (M, a), "matvec_add": (M, a),
            "dot": (a, b), "norm": (a,), "scale": (2.5, a)}[name]  # fmt: skip
    if name in ("dot", "norm"):
        assert loop(*args) == pytest.approx(numpy_f(*args), rel=1e-14)
        return
    out1, out2 = b.copy(), b.copy()
    numpy_f(*args, out1)
    loop(*args, out2)
    np.testing.assert_allclose(out1, out2, rtol=1e-14)


def test_sampled_references_are_shared_read_only_and_exact() -> None:
    """A trajectory's samples on one grid are computed once, shared read-only; another
    trajectory (one number apart, even -0.0 against 0.0) or grid gets its own."""
    from robustarm import Sinusoid
    from robustarm.fast.engine import sample_references

    trajectory = seed_reference()
    refs = sample_references(trajectory, 2000, 1e-3, 2)
    own = trajectory(np.arange(2001) * 1e-3)
    np.testing.assert_array_equal(refs, np.stack([own.q, own.dq, own.ddq]))
    assert not refs.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        refs[0, 0, 0] = 1.0
    assert sample_references(seed_reference(), 2000, 1e-3, 2) is refs  # equal value: shared
    assert sample_references(trajectory, 2000, 2e-3, 2) is not refs
    zero, minus = (Sinusoid((v, 1.0), (0.1, 0.2), (1.0, 2.0)) for v in (0.0, -0.0))
    a, b = sample_references(zero, 10, 1e-3, 2), sample_references(minus, 10, 1e-3, 2)
    assert a is not b
    r = simulate(Plant(TwoLinkArm()), ComputedTorque(TwoLinkArm(), [49, 68], [15, 28]),
                 trajectory, t_final=2.0, engine="compiled")  # fmt: skip
    np.testing.assert_array_equal(r.q_ref, own.q)


def test_a_laws_loop_is_keyed_by_its_code(tmp_path, monkeypatch) -> None:
    """A law's C is taped from its Python: an edit of the law's file names another loop (no
    stale machine code), the same file the same loop."""
    import importlib
    import sys

    from robustarm.fast import loop

    law = """
from dataclasses import dataclass, field
import numpy as np

@dataclass(frozen=True)
class State:
    e: object

@dataclass(frozen=True)
class Law:
    model: object
    k: object
    needs_plant_acceleration: bool = field(default=False, init=False)

    def init(self, q0, dq0, ref0):
        return State(np.zeros(self.model.n))

    def __call__(self, t, q, dq, ref, state, *, plant_acceleration=None):
        e = ref.q - q
        return self.k * e + {extra}(ref.dq - dq), State(e)
"""
    monkeypatch.syspath_prepend(str(tmp_path))
    names = []
    for extra in ("10.0 * ", "10.0 * ", "20.0 * "):
        (tmp_path / "my_law.py").write_text(law.replace("{extra}", extra), encoding="utf-8")
        sys.modules.pop("my_law", None)
        loop._class_source.cache_clear()
        module = importlib.import_module("my_law")
        controller = module.Law(WRONG_ARM, np.array([100.0, 50.0]))
        names.append(loop.description("a plant", controller))
        run = simulate(Plant(TwoLinkArm()), controller, seed_reference(), t_final=0.05,
                       engine="compiled")  # fmt: skip
        ref = simulate(Plant(TwoLinkArm()), controller, seed_reference(), t_final=0.05,
                       engine="reference")  # fmt: skip
        _same_run(run, ref)
    assert names[0] == names[1] != names[2]
