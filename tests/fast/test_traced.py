"""The tape that prints a law's C from its Python (codegen/laws/traced.py): what it refuses, in
one line, so that the law runs in the reference loop instead of as wrong C."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pytest

from robustarm.codegen.laws import no_c
from robustarm.codegen.laws.traced import traced_code
from robustarm.codegen.tape import Tape
from robustarm.config import ConfigError
from robustarm.fast import loop
from robustarm.models import TwoLinkArm

ARM = TwoLinkArm()


@dataclass(frozen=True)
class _State:
    x: object


@dataclass(frozen=True)
class _Compares:
    model: object
    k: object
    needs_plant_acceleration: bool = field(default=False, init=False)

    def init(self, q0, dq0, ref0):
        return _State(np.zeros(2))

    def __call__(self, t, q, dq, ref, state, *, plant_acceleration=None):
        gain = self.k if self.k[0] != 0.0 else 1.0 + self.k  # a branch on a gain's value
        return gain * (ref.q - q), _State(ref.q - q)


@dataclass(frozen=True)
class _Grows:
    model: object
    k: object
    needs_plant_acceleration: bool = field(default=False, init=False)

    def init(self, q0, dq0, ref0):
        return _State(0.0)

    def __call__(self, t, q, dq, ref, state, *, plant_acceleration=None):
        return self.k * (ref.q - q), _State(state.x + (ref.q - q))  # 0-d, then (n,)


@dataclass(frozen=True)
class _Twins:
    model: object
    kp: object
    Kp: object
    needs_plant_acceleration: bool = field(default=False, init=False)

    def init(self, q0, dq0, ref0):
        return _State(np.zeros(2))

    def __call__(self, t, q, dq, ref, state, *, plant_acceleration=None):
        return self.kp * (ref.q - q) + self.Kp * (ref.dq - dq), _State(ref.q - q)


@pytest.mark.parametrize(
    ("law", "words"),
    [
        (_Compares(ARM, np.array([1.0, 2.0])), "compared a recorded value"),
        (_Grows(ARM, np.array([1.0, 2.0])), "keeps its shape"),
        (_Twins(ARM, np.array([1.0, 2.0]), np.array([3.0, 4.0])), "share the C name KP"),
    ],
)
def test_what_cannot_be_taped_is_one_line_and_runs_in_the_reference_loop(law, words) -> None:
    with pytest.raises(ConfigError, match=words):
        traced_code(law)
    assert words in (no_c(law) or "")


def test_a_gains_shape_is_part_of_whether_a_law_tapes() -> None:
    from robustarm.control.super_twisting import SuperTwisting

    law = SuperTwisting(ARM, np.array([5.0, 5.0]), np.array([1.0, 1.0]), np.array([9.0, 9.0]))
    assert no_c(law) is None
    from robustarm.codegen.laws.traced import traced_key

    wider = dataclasses.replace(law)
    object.__setattr__(wider, "k1", np.ones((2, 2)))
    assert traced_key(wider) != traced_key(law)


def test_sign_and_clip_print_numpys_edge_cases() -> None:
    """np.sign(−0.0) is 0.0 (the C's last arm adds 0.0); np.clip with lo > hi gives hi."""
    tape = Tape()
    x = tape.inputs("x", 1)[0]
    sign = tape.lines[x.sign().index][1]
    assert sign.endswith("x[0] + 0.0))")
    clipped = x.clip(3.0, 1.0)
    low = tape.lines[clipped.index][1]
    assert low.startswith("(t") and "> 1.0 ? 1.0" in low  # hi applied last
    assert np.clip(5.0, 3.0, 1.0) == 1.0 and np.clip(0.0, 3.0, 1.0) == 1.0


def test_a_class_without_a_source_file_is_described_by_its_text(monkeypatch) -> None:
    """A law defined at the prompt or in a notebook (a module without a file): no crash, no
    cache key (the loop is then found by its generated text)."""
    import sys
    import types

    monkeypatch.setitem(sys.modules, "at_the_prompt", types.ModuleType("at_the_prompt"))
    made = dataclasses.make_dataclass("AtThePrompt", [("model", object)], frozen=True)
    made.__module__ = "at_the_prompt"
    assert loop.description("a part", made(ARM)) is None
