"""Package faces that load their public names on first use (PEP 562 with one addition).

A face lists each public name with the module that defines it and calls :func:`lazy_face`;
``import robustarm`` then costs milliseconds instead of importing matplotlib, scipy, Pinocchio
and sympy, and each name is imported when first read. The face keeps its eager imports under
``if TYPE_CHECKING:`` for type checkers (a test checks the two lists agree).
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import Any


class LazyFace(types.ModuleType):
    """A package module whose missing public names are imported from their home on access."""

    def __getattr__(self, name: str) -> Any:
        home = self.__dict__["_HOMES"].get(name)
        if home is None:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(home), name)
        setattr(self, name, value)  # later look-ups find it without this method
        return value

    def __setattr__(self, name: str, value: Any) -> None:
        # The import system binds each loaded submodule on its package. Where a public name is
        # also a submodule's (the function robustarm.simulate in the module robustarm.simulate),
        # keep the public object, as the eager `from robustarm.simulate import simulate` did.
        if (
            isinstance(value, types.ModuleType)
            and self.__dict__["_HOMES"].get(name) == value.__name__
        ):
            value = getattr(value, name, value)
        super().__setattr__(name, value)

    def __dir__(self) -> list[str]:
        return sorted({*super().__dir__(), *self.__dict__["_HOMES"]})


def lazy_face(module_name: str, homes: dict[str, str]) -> None:
    """Make the module ``module_name`` a :class:`LazyFace` serving ``homes`` (name -> module)."""
    module = sys.modules[module_name]
    module.__dict__["_HOMES"] = homes
    module.__class__ = LazyFace
