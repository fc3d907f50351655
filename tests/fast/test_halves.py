"""A plant's q̈ in two halves (codegen.plant_c: plant_prepare once per state, plant_finish per
torque) equals plant_forward's to the bit, for a solve (the two-link arm) and a taped ABA (the
SCARA tree, with friction): the compiled loop prepares a sample's true state once for the two q̈
a law that reads the plant's (V̇) needs there."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from robustarm.codegen.plant_c import plant_code
from robustarm.codegen.tape import Tape, split, straight_line
from robustarm.fast import toolchain
from robustarm.models import TwoLinkArm
from robustarm.models.friction import Friction
from robustarm.models.robots import load_robot
from robustarm.models.tree.model import PinocchioModel

WRAPPERS = """
void forward(const double *p, const double *q, const double *dq, const double *tau, double *ddq)
{ plant_forward(p, q, dq, tau, ddq); }

void halves(const double *p, const double *q, const double *dq, const double *taus, long m,
            double *ddqs)
{
    double shared[SHARED];
    long k;
    plant_prepare(p, q, dq, shared);
    for (k = 0; k < m; ++k) plant_finish(p, q, dq, shared, taus + k * N, ddqs + k * N);
}
"""


def _library(model, varying: tuple[int, ...]) -> tuple[ctypes.CDLL, int]:
    code = plant_code(model, varying, halves=True)
    assert code.shared > 0
    n = int(model.n)
    head = f"#include <math.h>\n#define N {n}\n#define SHARED {code.shared}\n"
    path = toolchain.build({"halves.c": head + code.text + WRAPPERS}, "halves.c")
    return ctypes.CDLL(str(path)), n


def _pointer(a: np.ndarray) -> ctypes.c_void_p:
    return ctypes.c_void_p(a.ctypes.data)


@pytest.mark.parametrize("name", ["two-link arm", "scara tree with friction"])
def test_the_halves_give_plant_forwards_bits(name: str) -> None:
    if name == "two-link arm":
        model, varying = TwoLinkArm().replace(a1=0.8), tuple(range(16))
    else:
        tree = load_robot("scara_pinocchio").pinocchio_model()
        friction = Friction(viscous=(0.3, 0.2, 0.4, 0.1), coulomb=(0.2,) * 4)
        model, varying = PinocchioModel(tree, friction), ()
    library, n = _library(model, varying)
    theta = np.asarray(getattr(model, "theta", np.zeros(0)), dtype=float)
    p = np.ascontiguousarray(theta[list(varying)]) if varying else np.zeros(1)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, dq = rng.uniform(-2, 2, n), rng.normal(0, 2, n)
        taus = rng.normal(0, 20, (3, n))
        one = np.empty((3, n))
        for k in range(3):
            ddq = np.empty(n)
            library.forward(_pointer(p), _pointer(q), _pointer(dq), _pointer(taus[k]),
                            _pointer(ddq))  # fmt: skip
            one[k] = ddq
        two = np.empty((3, n))
        library.halves(_pointer(p), _pointer(q), _pointer(dq), _pointer(taus), ctypes.c_long(3),
                       _pointer(two))  # fmt: skip
        assert (
            np.all(np.isfinite(one)) and one.view(np.int64).tolist() == two.view(np.int64).tolist()
        )


def test_split_puts_what_reads_the_input_second_and_keeps_the_order() -> None:
    tape = Tape()
    a, f = tape.inputs("a", 2), tape.inputs("f", 1)
    s = a[0] * a[1]  # reads a only: first
    c = s.cos()  # first
    u = f[0] - c  # second
    out = [("y[0]", u * s), ("y[1]", c)]  # y[0] second; y[1] is a first-part value
    first, second, size = split(tape, out, "f")
    assert not any("f[" in line for line in first)
    assert size == 2  # s and c are read by the second part
    whole = [line.strip() for line in straight_line(tape, out)]
    body = [x.strip() for x in first + second if "shared[" not in x]
    assert body == whole  # the same statements in the same order


def test_the_halves_are_generated_only_where_asked() -> None:
    for model in (TwoLinkArm(), load_robot("scara_pinocchio").pinocchio_model()):
        model = model if hasattr(model, "theta") else PinocchioModel(model)
        plain = plant_code(model)
        assert plain.shared == 0 and "plant_prepare" not in plain.text
        assert "plant_prepare" in plant_code(model, halves=True).text
