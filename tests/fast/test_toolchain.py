"""The compiled loop's build: the exported controller inside it, the cache, no compiler.

Each test builds into a cache folder of its own (``ROBUSTARM_CACHE``), so what it finds there is
what it built.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest

from robustarm import (
    AdaptiveRho,
    Plant,
    RobustInverseDynamics,
    TwoLinkArm,
    seed_reference,
    simulate,
)
from robustarm.fast import loop, toolchain

WRONG = TwoLinkArm().replace(a1=0.5, a2=0.7)
DESIGN = RobustInverseDynamics(WRONG, [49, 68], [15, 28], AdaptiveRho(1000.0), epsilon=0.07,
                               vdot_source="difference")  # fmt: skip


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("ROBUSTARM_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(loop, "_LOADED", {})
    return tmp_path / "cache"


def _body(text: str) -> str:
    """A library's text after its provenance comment (which names the date and experiment)."""
    return text[text.index("*/") :]


def test_the_loop_compiles_the_exported_controller_byte_for_byte(cache: Path) -> None:
    from robustarm import __version__
    from robustarm.codegen.source import Provenance
    from robustarm.export.command import controller_library

    built = loop.compiled_loop(TwoLinkArm(), DESIGN)
    origin = Provenance("some experiment", __version__, "2026-12-20", 1e-3)
    exported = controller_library(DESIGN, loop.PREFIX, origin)
    on_disk = (built.folder / f"{loop.PREFIX}_controller.c").read_text(encoding="utf-8")
    assert on_disk == built.controller_source
    assert _body(on_disk) == _body(exported.source)  # only the provenance comment differs
    header = (built.folder / f"{loop.PREFIX}_controller.h").read_text(encoding="utf-8")
    assert _body(header) == _body(exported.header)
    unit = (built.folder / "loop.c").read_text(encoding="utf-8")
    assert f'#include "{loop.PREFIX}_controller.c"' in unit  # the file itself, not a copy


def test_designs_that_differ_only_in_the_law_s_numbers_share_one_build(cache: Path) -> None:
    """A tuning's trials: the second design loads the first's library and sets its own gains,
    ε and ρ law at run time; each run still equals the reference loop's."""
    import dataclasses

    other = dataclasses.replace(DESIGN, Kp=np.diag([30.0, 90.0]), Kd=np.diag([9.0, 31.0]),
                                epsilon=0.2, rho_law=AdaptiveRho(300.0, rho_max=50.0))  # fmt: skip
    first = loop.compiled_loop(TwoLinkArm(), DESIGN)
    second = loop.compiled_loop(TwoLinkArm(), other)
    assert second.folder == first.folder and second.law != first.law
    assert len(list((cache / "loops").iterdir())) == 1
    for design in (other, DESIGN, other):  # set back and forth: the numbers are the design's
        fast = simulate(Plant(TwoLinkArm()), design, seed_reference(), t_final=2.0,
                        engine="compiled")  # fmt: skip
        reference = simulate(Plant(TwoLinkArm()), design, seed_reference(), t_final=2.0,
                             engine="reference")  # fmt: skip
        np.testing.assert_allclose(fast.q, reference.q, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(fast.signals["rho"], reference.signals["rho"], rtol=1e-12)


def test_a_fresh_process_loads_the_built_loop_without_generating_it(cache: Path) -> None:
    loop.compiled_loop(TwoLinkArm(), DESIGN)
    script = textwrap.dedent("""
        import robustarm.codegen.controller as generator
        from robustarm import AdaptiveRho, RobustInverseDynamics, TwoLinkArm
        from robustarm.fast import loop
        def refuse(*a, **k):
            raise AssertionError("generated again")
        generator.controller_library = refuse
        wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
        design = RobustInverseDynamics(wrong, [49, 68], [15, 28], AdaptiveRho(1000.0),
                                       epsilon=0.07, vdot_source="difference")
        print(loop.compiled_loop(TwoLinkArm(), design).folder)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          check=False)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()).parent == cache / "loops"


def test_two_processes_building_one_loop_at_once_both_get_a_working_loop(cache: Path) -> None:
    script = textwrap.dedent("""
        import numpy as np
        from robustarm import (AdaptiveRho, Plant, RobustInverseDynamics, TwoLinkArm,
                               seed_reference, simulate)
        wrong = TwoLinkArm().replace(a1=0.5, a2=0.7)
        design = RobustInverseDynamics(wrong, [49, 68], [15, 28], AdaptiveRho(1000.0),
                                       epsilon=0.07, vdot_source="difference")
        r = simulate(Plant(TwoLinkArm()), design, seed_reference(), t_final=1.0,
                     engine="compiled")
        print(repr(float(r.q[-1, 0])), repr(float(r.signals["rho"][-1])))
    """)
    runs = [subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True) for _ in range(2)]  # fmt: skip
    outputs = [run.communicate(timeout=300) for run in runs]
    for run, (_, err) in zip(runs, outputs, strict=True):
        assert run.returncode == 0, err
    assert outputs[0][0] == outputs[1][0]
    reference = simulate(Plant(TwoLinkArm()), DESIGN, seed_reference(), t_final=1.0,
                         engine="reference")  # fmt: skip
    q_end, rho_end = (float(v) for v in outputs[0][0].split())
    assert q_end == pytest.approx(float(reference.q[-1, 0]), rel=1e-12)
    assert rho_end == pytest.approx(float(reference.signals["rho"][-1]), rel=1e-12)
    built = [p for p in (cache / "loops").iterdir()]
    assert len(built) == 1 and not built[0].name.startswith(".build")  # one loop, no leftovers


def test_without_a_compiler_one_line_says_what_to_install_and_the_reference_loop_runs(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    simulate_module = importlib.import_module("robustarm.simulate")  # the module, not the function

    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(toolchain, "zig_compiler", lambda: None)
    toolchain.compiler.cache_clear()
    simulate_module._say_once_if_no_compiler.cache_clear()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            r = simulate(Plant(TwoLinkArm()), DESIGN, seed_reference(), t_final=0.5)
        lines = [str(w.message) for w in caught]
        assert lines == [toolchain.INSTALL]
        assert "install" in lines[0] and "reference loop" in lines[0]
        reference = simulate(Plant(TwoLinkArm()), DESIGN, seed_reference(), t_final=0.5,
                             engine="reference")  # fmt: skip
        np.testing.assert_array_equal(r.q, reference.q)
        with pytest.raises(ValueError, match="no C compiler"):
            simulate(Plant(TwoLinkArm()), DESIGN, seed_reference(), t_final=0.5,
                     engine="compiled")  # fmt: skip
        assert not (cache / "loops").exists()
    finally:
        toolchain.compiler.cache_clear()
        simulate_module._say_once_if_no_compiler.cache_clear()


def test_a_privileged_design_compiles_for_simulation_and_export_still_refuses_it() -> None:
    from robustarm.codegen.controller import controller_library
    from robustarm.codegen.source import Provenance
    from robustarm.config import ConfigError

    design = RobustInverseDynamics(WRONG, [49, 68], [15, 28], AdaptiveRho(1000.0), epsilon=0.07)
    assert design.vdot_source == "plant_acceleration"
    origin = Provenance("x", "0", "today", 1e-3)
    with pytest.raises(ConfigError, match="privileged"):
        controller_library(design, "x", origin)
    simulated = controller_library(design, "x", origin, simulated=True)
    assert "plant_acceleration(s->plant" in simulated.source
    fast = simulate(Plant(TwoLinkArm()), design, seed_reference(), t_final=2.0,
                    engine="compiled")  # fmt: skip
    reference = simulate(Plant(TwoLinkArm()), design, seed_reference(), t_final=2.0,
                         engine="reference")  # fmt: skip
    np.testing.assert_allclose(fast.q, reference.q, rtol=0, atol=1e-12)
