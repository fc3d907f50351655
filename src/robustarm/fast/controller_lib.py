"""A controller's C library alone, loaded with ctypes: for the loops that C does not run whole.

:class:`CLibrary` is the library ``export`` writes, through its four functions (init, step, log,
the state's size). :class:`CompiledController` puts it in a controller's place in the reference
loop — the loop that drives a MuJoCo plant — so that what runs there is the exported C, built
once per content hash into the user's cache (:mod:`.toolchain`). Its state object carries the
law's logged fields (those of the Python state, in their order) read from ``*_log``.
"""

from __future__ import annotations

import ctypes
import dataclasses
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.trajectories import Reference
from robustarm.types import Array

_DOUBLES = ctypes.POINTER(ctypes.c_double)


class CLibrary:
    """The compiled controller through ctypes: one state buffer, init/step/log."""

    def __init__(self, path: Path, prefix: str, n: int) -> None:
        self.dll = ctypes.CDLL(str(path))
        self.n = n
        size = getattr(self.dll, f"{prefix}_state_size")
        size.restype = ctypes.c_ulong
        self.state = ctypes.create_string_buffer(int(size()))
        self._init = getattr(self.dll, f"{prefix}_init")
        self._step = getattr(self.dll, f"{prefix}_step")
        self._step.restype = ctypes.c_int
        self._step.argtypes = [ctypes.c_void_p, ctypes.c_double, *[_DOUBLES] * 6]
        self._log = getattr(self.dll, f"{prefix}_log")
        names = getattr(self.dll, f"{prefix}_log_names")
        names.restype = ctypes.c_char_p
        self.log_names = names().decode().split(",")
        self._log_buffer = (ctypes.c_double * len(self.log_names))()
        self._tau = (ctypes.c_double * n)()

    @staticmethod
    def _ptr(x: Array) -> Any:
        return np.ascontiguousarray(x, dtype=float).ctypes.data_as(_DOUBLES)

    def init(self, q0: Array, dq0: Array) -> None:
        self._init(self.state, self._ptr(q0), self._ptr(dq0))

    def step(self, t: float, q: Array, dq: Array, ref: Reference) -> tuple[Array, int]:
        args = [np.ascontiguousarray(x, dtype=float) for x in (q, dq, ref.q, ref.dq, ref.ddq)]
        status = self._step(self.state, t, *(a.ctypes.data_as(_DOUBLES) for a in args), self._tau)
        return np.array(self._tau[:]), int(status)

    def log(self) -> Array:
        self._log(self.state, self._log_buffer)
        return np.array(self._log_buffer[:])


class CompiledController:
    """``controller``'s exported library in its place (the reference loop's Controller protocol).

    The C keeps the law's memory itself, so one instance runs one run at a time (the reference
    loop's use); the state objects it returns are snapshots of the logged fields."""

    needs_plant_acceleration = False

    def __init__(self, controller: Any) -> None:
        from robustarm.codegen.controller import controller_library
        from robustarm.codegen.source import Provenance
        from robustarm.fast import loop, toolchain
        from robustarm.fast.engine import logged_layout
        from robustarm.fast.loop import PREFIX, PROVENANCE

        n = int(controller.model.n)
        name = loop.description("the controller's library alone", controller)
        found = loop.recorded(name) if name is not None else None
        path = None if found is None else found[0] / toolchain.LIBRARY
        if path is None:  # generate (sympy, the tape) and build it
            lib = controller_library(controller, PREFIX, Provenance(**PROVENANCE))
            files = {lib.header_name: lib.header, lib.source_name: lib.source}
            path = toolchain.build(files, lib.source_name)
            if name is not None:
                loop.record(name, path.parent)
        self.c = CLibrary(path, PREFIX, n)
        self.layout = logged_layout(controller, n)
        self.state_type = dataclasses.make_dataclass(
            "CompiledState", [(name, Any) for name, _ in self.layout], frozen=True
        )

    def _state(self) -> Any:
        values, start = self.c.log(), 0
        fields = {}
        for name, shape in self.layout:
            size = int(np.prod(shape))
            block = values[start : start + size]
            fields[name] = float(block[0]) if shape == () else block.reshape(shape)
            start += size
        return self.state_type(**fields)

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> Any:
        self.c.init(q0, dq0)
        return self._state()

    def __call__(self, t: float, q: Array, dq: Array, ref: Reference, state: Any,
                 **_: Any) -> tuple[Array, Any]:  # fmt: skip
        tau, _status = self.c.step(t, q, dq, ref)
        return tau, self._state()


__all__ = ["CLibrary", "CompiledController"]
