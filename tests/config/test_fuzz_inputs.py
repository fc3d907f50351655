"""Generated identification logs, tuning files, URDF names and text bound for C: each is read
(or escaped) or refused with one InputError, never another exception and never a hang.

The budget is ROBUSTARM_FUZZ_EXAMPLES examples a test (default 40, what CI runs); before an
issue is resolved it is run once with a large one, e.g. ROBUSTARM_FUZZ_EXAMPLES=3000.
"""

from __future__ import annotations

import contextlib
import os
import tomllib
from pathlib import Path
from xml.sax.saxutils import quoteattr

import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robustarm.codegen.escape import comment_text, identifier, string_literal
from robustarm.experiments import FOLDER
from robustarm.models.tree.build import from_urdf
from robustarm.resources import InputError
from robustarm.workflows.identify.data import read_log
from robustarm.workflows.tune.schema import read_tuning_file

EXAMPLES = int(os.environ.get("ROBUSTARM_FUZZ_EXAMPLES", "40"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
TUNING = FOLDER / "tuning" / "two_link_30pct.toml"

cells = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**400), max_value=10**400).map(str),
    st.text(max_size=12),
    st.sampled_from(["", " ", "nan", "1e400", "-0", "0x10", '"1"', "1,2"]),
)
names = st.one_of(
    st.sampled_from(["t", "q1", "q2", "dq1", "dq2", "tau1", "tau2", "q3", "tau0", "\ufefft"]),
    st.text(max_size=8),
)


@FUZZ
@given(
    header=st.lists(names, min_size=0, max_size=8),
    rows=st.lists(st.lists(cells, max_size=9), max_size=12),
    encoding=st.sampled_from(["utf-8", "utf-8-sig", "latin-1", "utf-16"]),
)
def test_generated_logs_are_read_or_refused(tmp_path_factory, header, rows, encoding) -> None:
    text = ",".join(header) + "\n" + "\n".join(",".join(r) for r in rows)
    path = Path(tmp_path_factory.mktemp("log")) / "log.csv"
    try:
        path.write_bytes(text.encode(encoding, errors="replace"))
    except UnicodeError:
        return
    with contextlib.suppress(InputError):
        log = read_log(path, 2)
        assert log.q.shape[1] == 2 and log.t.size >= 2


tuning_keys = st.sampled_from([
    "samples", "holdout", "trials", "seed", "timeout", "sampler", "base", "name",
    "parameters", "objectives", "constraints", "distributions", "bogus",
])  # fmt: skip
tuning_values = st.one_of(
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=False),
    st.text(max_size=12),
    st.lists(st.integers(), max_size=3),
    st.lists(st.dictionaries(st.text(max_size=6), st.integers(), max_size=3), max_size=3),
)


@FUZZ
@given(st.lists(st.tuples(tuning_keys, tuning_values), min_size=1, max_size=4))
def test_generated_tuning_files_are_read_or_refused(tmp_path_factory, edits) -> None:
    table = tomllib.loads(TUNING.read_text(encoding="utf-8"))
    for key, value in edits:
        table[key] = value
    try:
        text = tomli_w.dumps(table)
    except (TypeError, ValueError):
        return
    folder = Path(tmp_path_factory.mktemp("tuning"))
    path = folder / "tuning.toml"
    path.write_text(text, encoding="utf-8")
    with contextlib.suppress(InputError):
        read_tuning_file(path)


URDF = """<robot name={robot}>
  <link name={base}/>
  <joint name={joint} type="revolute"><parent link={base}/><child link={link}/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name={link}><inertial><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
</robot>"""
xml_text = st.text(
    st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), max_size=20
)


@FUZZ
@given(robot=xml_text, base=xml_text, joint=xml_text, link=xml_text)
def test_generated_urdf_names_build_or_are_refused(robot, base, joint, link) -> None:
    given_names = {"robot": robot, "base": base, "joint": joint, "link": link}
    text = URDF.format(**{k: quoteattr(v) for k, v in given_names.items()})
    with contextlib.suppress(InputError):
        model = from_urdf(text)
        assert model.n == 1


@FUZZ
@given(st.text(max_size=200))
def test_text_for_generated_c_cannot_escape_its_place(text) -> None:
    comment = comment_text(text)
    assert "*/" not in comment and "/*" not in comment and "??" not in comment
    assert "\\" not in comment and "\n" not in comment and "\r" not in comment
    literal = string_literal(text)
    assert literal.startswith('"') and literal.endswith('"')
    assert all(0x20 <= ord(c) < 0x7F for c in literal) and '"' not in literal[1:-1]
    ident = identifier(text)
    assert ident[:1].isalpha() and ident.isascii() and "__" not in ident and len(ident) <= 31
