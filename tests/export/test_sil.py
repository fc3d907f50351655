"""``robustarm export --sil``: the compiled library in closed loop, beside the Python law."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
LINE = re.compile(r"^SIL late max error: (\S+) rad \(Python law: (\S+) rad\)$", re.MULTILINE)


@needs_cc
def test_the_seed_robust_law_as_c_reproduces_the_python_law(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The seed's online-ρ law with V̇ by difference and its boundary layer: the same late max
    error to 1e-9 relative (measured: equal), from the line and from sil.json. 3 s of the run
    (ρ has risen and the layer is met by then; the 10 s comparison of the exported law with
    the Python one is tests/export/test_export.py's, without the per-tick calls)."""
    out = tmp_path / "sil"
    argv = ["export", "seed_adaptive_k1000_eps007", "--out", str(out), "--sil", "--set",
            "controller.vdot_source=difference", "--set", "simulation.t_final=3"]  # fmt: skip
    assert main(argv) == 0
    printed = capsys.readouterr().out
    found = LINE.search(printed)
    assert found is not None, printed
    c_late, python_late = (float(x) for x in found.groups())
    assert c_late == pytest.approx(python_late, rel=1e-9)
    table = json.loads((out / "sil.json").read_text(encoding="utf-8"))
    assert set(table) == {"c_library", "python_law"}
    for name, value in table["python_law"].items():
        if isinstance(value, list | float | int) and not isinstance(value, bool):
            np.testing.assert_allclose(table["c_library"][name], value, rtol=1e-9, err_msg=name)
    assert float(np.max(table["c_library"]["late_max_error"])) == pytest.approx(c_late, rel=1e-8)


def test_sil_of_a_privileged_design_is_one_line_exit_2_and_nothing_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "sil"
    assert main(["export", "seed_adaptive_k1000", "--out", str(out), "--sil"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "privileged" in err[0] and "vdot_source=difference" in err[0]
    assert not out.exists()
