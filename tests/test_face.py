"""The package faces load their names lazily: importing robustarm pays for none of the heavy
dependencies, and every public name still resolves to the object its module defines."""

from __future__ import annotations

import ast
import importlib
import inspect
import subprocess
import sys

import pytest

LAZY_FACES = ["robustarm", "robustarm.workflows.campaign"]
HEAVY = ["matplotlib", "scipy", "numba", "pinocchio", "sympy", "pyarrow", "tqdm", "numpy"]


def test_importing_robustarm_and_its_command_line_parser_imports_no_heavy_dependency() -> None:
    code = (
        "import sys, robustarm, robustarm.cli; robustarm.cli.build_parser(); "
        f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


@pytest.mark.parametrize(
    ("face", "name"), [("robustarm", "simulate"), ("robustarm.workflows.campaign", "summary")]
)
def test_a_public_name_shared_with_a_submodule_stays_the_public_object(
    face: str, name: str
) -> None:
    # Importing the submodule first binds the module on the package; the face keeps the function.
    code = (
        f"import inspect, {face}.{name}, {face} as face; "
        f"print(inspect.isfunction(face.{name}), inspect.isfunction(getattr(face, {name!r})))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "True"]


def _type_checking_imports(face: str) -> dict[str, str]:
    """name -> module of the ``if TYPE_CHECKING:`` imports in the face's source."""
    tree = ast.parse(inspect.getsource(importlib.import_module(face)))
    block = next(
        n for n in tree.body if isinstance(n, ast.If) and ast.unparse(n.test) == "TYPE_CHECKING"
    )
    return {a.name: n.module for n in block.body if isinstance(n, ast.ImportFrom) for a in n.names}


@pytest.mark.parametrize("face", LAZY_FACES)
def test_a_lazy_face_lists_each_name_once_and_every_name_resolves_to_its_home(face: str) -> None:
    module = importlib.import_module(face)
    homes = vars(module)["_HOMES"]
    assert _type_checking_imports(face) == homes  # what type checkers see is what loads
    assert set(module.__all__) - {"__version__"} == set(homes)
    for name, home in homes.items():
        assert getattr(module, name) is getattr(importlib.import_module(home), name)
    assert set(homes) <= set(dir(module))
    with pytest.raises(AttributeError, match="no_such_name"):
        _ = module.no_such_name
