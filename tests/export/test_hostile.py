"""Hostile text from a shared file never becomes code in the exported C (export/escape.py).

The experiment's name and notes (every law × model family) and a URDF's joint names (the tree
family, every law that exports on trees) are set to values that end the comment, start a
preprocessor line, splice lines, spell trigraphs, reverse the text's direction or carry control
characters. For each, the library must compile under -Wall -Wextra -Werror; its preprocessed text
must be exactly that of the same library with plain text (so no line reached the compiler that
the generator did not write); its object must define exactly the plain library's symbols, the
five API functions the only global ones, and no constructor. Before escape.py, the first value
below ran ``system()`` from ``robustarm export --check`` (the last of the compiling tests).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path
from xml.sax.saxutils import quoteattr

import pytest

from robustarm import __version__
from robustarm.codegen.escape import comment_text, identifier, string_literal
from robustarm.codegen.source import Library, Provenance
from robustarm.config import load_experiment
from robustarm.config.builders import build
from robustarm.experiments import resolve_experiment
from robustarm.export.command import controller_library
from tests.export.test_export import CASES

needs_cc = pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")

INJECTED = "INJECTED"  # every payload defines or names this: it must never reach the compiler
HOSTILE = (
    "x */\n#ifndef PWN\n#define PWN\n__attribute__((constructor)) static void "
    'INJECTED_pwn(void) { extern int system(const char *); system("touch PWNED"); }\n'
    "#endif\n/* y",
    "*/ int INJECTED_1(void) { return 1; } /*",
    '\n#include "/etc/passwd"\nint INJECTED_2;\n',
    "a \\\nint INJECTED_3; /* backslash-newline */",
    "??/\nint INJECTED_4;",  # a trigraph backslash
    "\r#error INJECTED_5\r",
    "\u2028#error INJECTED_6\u2029\x85#error INJECTED_6b",
    "\x0b\x0c\x00\x1b[2J\x7f INJECTED_7",
    "\u202e*/ int INJECTED_8; /*\u202c",  # right-to-left override around a terminator
    "/* nested */ */ */ int INJECTED_9; /* /*",
    "*" * 3 + "/" + "x" * 5000 + " INJECTED_10",
)
API = ("init", "step", "log", "log_names", "state_size")


def _cc() -> str:
    return shutil.which("cc") or "cc"


def _library(case: str, name: str, notes: str, *, prefix_of: str) -> Library:
    experiment, overrides = CASES[case]
    e = build(load_experiment(resolve_experiment(experiment), overrides))
    origin = Provenance(name, __version__, "test", e.options.dt_control, notes)
    return controller_library(e.controller, prefix_of, origin)


def _write(lib: Library, folder: Path) -> Path:
    folder.mkdir(parents=True)
    (folder / lib.header_name).write_text(lib.header, encoding="utf-8")
    (folder / lib.source_name).write_text(lib.source, encoding="utf-8")
    return folder / lib.source_name


def _preprocessed(source: Path) -> str:
    done = subprocess.run(
        [_cc(), "-std=c99", "-E", "-P", str(source)], capture_output=True, text=True, check=True
    )
    return done.stdout


def _symbols(source: Path) -> tuple[set[tuple[str, str]], str]:
    """(kind, name) of every symbol the object defines, and its section headers."""
    obj = source.with_suffix(".o")
    subprocess.run([_cc(), "-std=c99", "-Wall", "-Wextra", "-Werror", "-O0", "-c", str(source),
                    "-o", str(obj)], check=True, capture_output=True)  # fmt: skip
    nm = subprocess.run(["nm", "--defined-only", str(obj)], capture_output=True, text=True,
                        check=True).stdout  # fmt: skip
    sections = subprocess.run(["objdump", "-h", str(obj)], capture_output=True, text=True,
                              check=True).stdout  # fmt: skip
    found = {(line.split()[-2], line.split()[-1]) for line in nm.splitlines() if line.strip()}
    return found, sections


def _assert_only_generated_code(hostile: Library, plain: Library, tmp_path: Path) -> None:
    assert hostile.prefix == plain.prefix
    h_src, p_src = _write(hostile, tmp_path / "hostile"), _write(plain, tmp_path / "plain")
    text = _preprocessed(h_src)
    assert INJECTED not in text
    assert text == _preprocessed(p_src)
    h_syms, sections = _symbols(h_src)
    p_syms, _ = _symbols(p_src)
    assert h_syms == p_syms
    assert {name for kind, name in h_syms if kind.isupper()} == {
        f"{hostile.prefix}_{f}" for f in API
    }
    assert ".init_array" not in sections and ".ctors" not in sections
    for text in (hostile.header, hostile.source):  # the provenance holds the text, made visible
        provenance = text[: text.index("*/")]
        assert "\\" not in provenance and "??" not in provenance


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_hostile_name_and_notes_reach_no_code(tmp_path: Path, case: str) -> None:
    name = "\n".join(HOSTILE[:3]) + " my-arm"
    hostile = _library(case, name, "\n".join(HOSTILE), prefix_of=name)
    plain = _library(case, "plain", "plain", prefix_of=name)
    _assert_only_generated_code(hostile, plain, tmp_path)


URDF_JOINT = """
  <joint name={name} type="revolute">
    <parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{x} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="{child}">
    <inertial><origin xyz="0.25 0 0"/><mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>"""


def _urdf(joint_names: tuple[str, str]) -> str:
    joints = "".join(
        URDF_JOINT.format(name=quoteattr(j), parent=p, child=c, x=x)
        for j, p, c, x in zip(joint_names, ("base", "l1"), ("l1", "l2"), (0.0, 0.5), strict=True)
    )
    return (
        f'<?xml version="1.0"?>\n<robot name="hostile">\n  <link name="base"/>{joints}\n</robot>\n'
    )


TREE_LAWS = {
    "robust": "controller={type='robust', Kp=[49.0, 68.0], Kd=[15.0, 28.0], epsilon=0.07, "
    "vdot_source='difference', rho={type='adaptive', rate=100.0}}",
    "computed torque": "controller={type='computed_torque', Kp=[49.0, 68.0], Kd=[15.0, 28.0]}",
    "sliding mode": "controller={type='sliding_mode', Lambda=[5.0, 5.0], Kd=[20.0, 20.0], "
    "k=[5.0, 5.0], phi=[0.2, 0.2]}",
    "slotine-li": "controller={type='slotine_li', Lambda=[5.0, 5.0], Kd=[20.0, 20.0], "
    f"Gamma=[{', '.join(['1e-3'] * 22)}]}}",  # 10 inertial parameters a link, 2 armatures
}


def _tree_library(folder: Path, law: str, joint_names: tuple[str, str], notes: str) -> Library:
    folder.mkdir()
    (folder / "arm.urdf").write_text(_urdf(joint_names), encoding="utf-8")
    experiment = """name = "hostile_tree"
[plant]
urdf = "arm.urdf"
[trajectory]
type = "hold"
position = [0.1, 0.2]
[controller]
type = "computed_torque"
Kp = [1.0, 1.0]
Kd = [1.0, 1.0]
[simulation]
t_final = 0.01
"""
    (folder / "e.toml").write_text(experiment, encoding="utf-8")
    e = build(load_experiment(folder / "e.toml", (TREE_LAWS[law],)))
    origin = Provenance("hostile_tree", __version__, "test", e.options.dt_control, notes)
    return controller_library(e.controller, "hostile_tree", origin)


@needs_cc
@pytest.mark.slow
@pytest.mark.parametrize("law", sorted(TREE_LAWS))
def test_hostile_urdf_joint_names_reach_no_code(tmp_path: Path, law: str) -> None:
    hostile = _tree_library(tmp_path / "h", law, (HOSTILE[0], HOSTILE[1]), "\n".join(HOSTILE))
    assert "INJECTED" in hostile.header  # the names are shown, as text
    plain = _tree_library(tmp_path / "p", law, ("joint_a", "joint_b"), "plain")
    _assert_only_generated_code(hostile, plain, tmp_path / "c")


@needs_cc
@pytest.mark.slow
def test_export_check_runs_no_code_from_notes(tmp_path: Path) -> None:
    """The reported attack, end to end: before the fix this created PWNED while printing success."""
    notes = HOSTILE[0].replace('"', '\\"').replace("\n", "\\n")
    done = subprocess.run(
        [sys.executable, "-m", "robustarm", "export", "seed_fixed_rho16", "--out", "ctrl",
         "--check", "--set", "controller.vdot_source=difference", "--set",
         "simulation.t_final=0.01", "--set", f'notes="{notes}"'],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert not (tmp_path / "PWNED").exists()
    assert "INJECTED_pwn" in (tmp_path / "ctrl" / "seed_fixed_rho16_controller.h").read_text()


@pytest.mark.parametrize("value", HOSTILE)
def test_comment_text_cannot_leave_its_comment(value: str) -> None:
    text = comment_text(value)
    assert "*/" not in text and "/*" not in text and "??" not in text and "\\" not in text
    assert all(ch == " " or (ch.isprintable() and ch not in "\u2028\u2029") for ch in text)


def test_string_literal_and_identifier() -> None:
    assert string_literal('a"b\\c??/\n') == '"a\\042b\\134c\\077\\077/\\012"'
    for bad in ("int", "_Bool", "__x", "9lives", "", "a b", "x__y", "class", "*/", "a" * 80):
        ident = identifier(bad)
        assert ident and (ident[0].isalpha()) and "__" not in ident, ident
        assert ident not in ("int", "class") and len(ident) <= 31, ident
        assert identifier(ident) == ident
    assert identifier("a" * 80) != identifier("a" * 81)  # long names stay distinct
