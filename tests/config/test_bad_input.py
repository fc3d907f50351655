"""Every class of bad input tried here: one line naming what and why, exit status 2, nothing
written. Add a row when a new class is found (docs/reliability.md lists them)."""

from __future__ import annotations

from pathlib import Path

import pytest

from robustarm.cli import main

BASE = """
name = "bad"
[trajectory]
type = "raised_cosine"
start = [0.1, 0.2]
amplitude = [0.5, 0.25]
omega = [1, 2]
[controller]
type = "computed_torque"
Kp = [49, 64]
Kd = [28, 48]
[simulation]
t_final = 0.01
"""

# (id, edit of BASE as (old, new), what the message must say)
CASES = [
    (
        "trajectory lengths differ",
        ("start = [0.1, 0.2]", "start = [0.1, 0.2, 0.3]"),
        "trajectory: start has 3 values, amplitude 2: expected one value per joint in each",
    ),
    (
        "ragged matrix",
        ("Kp = [49, 64]", "Kp = [[49, 0], [64]]"),
        "controller.Kp = [[49, 0], [64]]: expected a matrix, rows of equal length",
    ),
    (
        "a 100,000-character name",
        ('name = "bad"', f'name = "{"x" * 100_000}"'),
        "(100002 characters)",
    ),
    (
        "a 100,000-digit expression",
        ("Kp = [49, 64]", f'Kp = ["{"1" * 100_000}", 64]'),
        "(100002 characters): expected a number",
    ),
    ("unknown key", ("[simulation]", "[simulation]\nt_fnal = 2"), "simulation.t_fnal: unknown key"),
    ("wrong type", ("t_final = 0.01", 't_final = "soon"'), "simulation.t_final = 'soon'"),
    ("negative period", ("t_final = 0.01", "t_final = 0.01\ndt_control = -1"), "dt_control"),
    (
        "disturbance half a sinusoid",
        ("[simulation]", "[disturbance]\namplitude = [1, 1]\n[simulation]"),
        "disturbance.amplitude and omega: give both",
    ),
    ("not TOML", ("[controller]", "[controller"), "not valid TOML"),
    (
        "a run too long to integrate",
        ("t_final = 0.01", "t_final = 1e9"),
        "RK4 steps, over the 1e+09 one run may take",
    ),
    (
        "a run too long for memory",
        ("t_final = 0.01", "t_final = 1e5"),
        "would need about 125 GiB of memory, over the limit of",
    ),
    ("substeps past any bound", ("t_final = 0.01", "t_final = 0.01\nsubsteps = 1e20"), "substeps"),
    (
        "a 401-digit integer",
        ("t_final = 0.01", "t_final = 0.01\nsubsteps = 1" + "0" * 400),
        "simulation.substeps",
    ),
]


def _run(tmp_path: Path, text: str, capfd) -> tuple[int, str]:
    path = tmp_path / "experiment.toml"
    path.write_text(text, encoding="utf-8")
    code = main(["run", str(path), "--out", str(tmp_path / "out")])
    return code, capfd.readouterr().err


@pytest.mark.parametrize(("edit", "expected"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capfd, edit, expected) -> None:
    old, new = edit
    assert old in BASE
    code, err = _run(tmp_path, BASE.replace(old, new, 1), capfd)
    assert code == 2
    assert expected in err
    assert len(err.strip().splitlines()) == 1 and len(err) < 1200
    assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["experiment.toml"]


def test_a_utf8_byte_order_mark_is_accepted(tmp_path, capfd) -> None:
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + BASE.encode("utf-8"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "metrics.json").exists()


def test_a_non_xml_urdf_is_one_line_without_urdfdoms_log(tmp_path, capfd) -> None:
    (tmp_path / "arm.urdf").write_text("not xml", encoding="utf-8")
    text = BASE.replace("[trajectory]", f'[plant]\nurdf = "{tmp_path / "arm.urdf"}"\n[trajectory]')
    code, err = _run(tmp_path, text, capfd)
    assert code == 2
    assert err.strip().splitlines() == [
        f"robustarm run: error: plant.urdf: {tmp_path / 'arm.urdf'}: not a valid URDF model "
        "(not XML: syntax error: line 1, column 0)"
    ]


def test_the_python_api_bounds_substeps_and_steps_too() -> None:
    from robustarm.simulate import SimulationOptions

    for substeps in (10**20, 10**400, 1e300):
        with pytest.raises(ValueError, match="substeps"):
            SimulationOptions(t_final=1.0, substeps=substeps)
    with pytest.raises(ValueError, match="RK4 steps, over the"):
        SimulationOptions(t_final=1e6, substeps=1000)
