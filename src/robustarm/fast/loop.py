"""One compiled loop: a controller design on a plant family, built from generated C and loaded.

:func:`compiled_loop` generates the controller's library (:mod:`robustarm.codegen.controller`,
the text ``export`` writes), the plant's forward dynamics with the entries a batch varies as
run-time inputs (:mod:`robustarm.codegen.plant_c`) and the loop around them
(:mod:`.loop_c`), builds them (:mod:`.toolchain`) and returns a :class:`CompiledLoop` whose
:meth:`~CompiledLoop.run` runs a batch over threads. Generating C takes sympy or the tape
(milliseconds to seconds), so what it was generated from is remembered: in this process by
value, across processes by a *description* of the inputs (every number of the design and the
plant, robustarm's version and the generator's own source files) that names the built loop.
"""

from __future__ import annotations

import contextlib
import ctypes
import dataclasses
import functools
import hashlib
import inspect
import os
import threading
from collections.abc import Iterable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robustarm import codegen
from robustarm.fast import loop_c, toolchain
from robustarm.fast.conditions import Conditions, defines, extra_log
from robustarm.types import Array, Index

PREFIX = "loop"  # the controller's C prefix inside a loop (its functions are loop_step, …)
# The provenance comment of a loop's controller library: the one part of its text that differs
# from the file ``export`` writes (which names the experiment, the version and the date).
PROVENANCE: dict[str, Any] = {
    "experiment": "robustarm's compiled loop",
    "version": "",
    "date": "",
    "dt_control": 0.0,
}


@dataclass(frozen=True)
class CompiledLoop:
    """A built loop: ``run`` fills a batch's arrays; ``log_size`` doubles per logged sample of
    the law; ``varying`` the plant's packed entries read per run; ``folder`` its sources (the
    controller file as generated for the first design built there: another design of the same
    shape differs from it only in the constants' values, which ``law`` holds)."""

    library: ctypes.CDLL
    n: int
    log_size: int
    varying: tuple[int, ...]
    folder: Path
    controller_source: str
    conditions: Conditions = field(default_factory=Conditions)
    law: tuple[float, ...] = ()  # this design's numbers, set before each batch (loop_c.SET_LAW)
    # What the engine derives once per loop (the logged layout): a loop in this process is
    # one description, i.e. every number and class source of its design and conditions
    memo: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def signal_rows(self) -> int:
        """Rows logged per sample: the law's ``*_log`` and the conditions' signals."""
        return self.log_size + self.n * len(self.conditions.signals(self.n))

    def run(self, P: Array, x: Array, refs: Array, *, dt: float, substeps: int, bound: float,
            log_every: int, rows: int, late_start: float, tolerance: float, series: Array,
            signals: Array, acc: Array, threads: int = 1, noise: Array | None = None,
            mujoco: tuple[Any, Any] | None = None,
            metrics: bool = True) -> tuple[Index, Array]:  # fmt: skip
        """Run every row of the batch; (outcome, rho_final) per run. The arrays are C-ordered
        float64: P (B, len(varying)), x (B, 2n) overwritten with the last states, refs
        (3, steps + 1, n), series (B, 3, rows, n), signals (B, log_size, rows), acc
        (B, RUNNING_ROWS, n), noise (B, steps + 1, columns) the sensors' draws
        (:func:`~robustarm.fast.conditions.noise_table`; None without noisy sensors); mujoco:
        (mjModel, mjData) per run (``mujoco``'s objects) where MuJoCo steps the plant;
        ``metrics``: the running metrics accumulated into ``acc`` (a single run's Result
        computes its own from the series: the loop skips them). Threads split the batch;
        ctypes lets go of the GIL meanwhile."""
        B = x.shape[0]
        steps = refs.shape[1] - 1
        outcome = np.zeros(B, dtype=np.int64)
        rho_final = np.zeros(B)
        if noise is None:
            noise = np.zeros((B, steps + 1, 0))
        kq, kdq = self.conditions.noise_columns
        if noise.shape != (B, steps + 1, kq + kdq):
            raise ValueError(f"noise has shape {noise.shape}: expected {(B, steps + 1, kq + kdq)}")
        noise = noise if noise.size else np.zeros(1)  # a pointer to read nothing through
        for a in (P, x, refs, series, signals, acc, noise):
            if a.dtype != np.float64 or not a.flags.c_contiguous:
                raise ValueError("the compiled loop takes C-ordered float64 arrays")
        models = datas = None
        if mujoco is not None:  # the addresses of MuJoCo's structs, one per run
            models = (ctypes.c_void_p * B)(*(m._address for m in mujoco[0]))
            datas = (ctypes.c_void_p * B)(*(d._address for d in mujoco[1]))
        function = getattr(self.library, loop_c.ENTRY)
        function.restype = None
        L, D = ctypes.c_long, ctypes.c_double
        pointer = ctypes.c_void_p

        def call(b0: int, b1: int) -> None:
            function(
                L(b0), L(b1), L(P.shape[1] if P.ndim == 2 else 0), pointer(P.ctypes.data),
                pointer(x.ctypes.data), pointer(refs.ctypes.data), L(steps), D(dt), L(substeps),
                D(bound), L(log_every), L(rows), D(late_start), D(tolerance),
                pointer(series.ctypes.data), pointer(signals.ctypes.data),
                pointer(acc.ctypes.data), pointer(outcome.ctypes.data),
                pointer(rho_final.ctypes.data), ctypes.c_int(int(metrics)),
                pointer(noise.ctypes.data),
                models, datas,
            )  # fmt: skip

        threads = max(1, min(int(threads), B))
        with _law_set(self):
            if threads == 1:
                call(0, B)
            else:
                edges = np.linspace(0, B, threads + 1).astype(int)
                with ThreadPoolExecutor(threads) as pool:
                    list(pool.map(call, edges[:-1], edges[1:]))
        return outcome, rho_final


# -- descriptions: what a loop was generated from, without generating it -------------------


def _generator_files() -> list[Path]:
    """The sources whose text makes the C: the generator, the loop, the models' kernels."""
    from robustarm import control, kernels, metrics, options
    from robustarm.models import closed_form
    from robustarm.models.tree import recursions

    # control/: the laws' C is taped from their Python (and the helpers they call)
    roots = [codegen, closed_form, recursions, control]
    files = [Path(inspect.getsourcefile(m) or "").parent for m in roots]
    paths = [p for folder in files for p in sorted(folder.rglob("*.py"))]
    from robustarm.fast import conditions

    modules = (loop_c, conditions, kernels, metrics, options)
    return paths + [Path(inspect.getsourcefile(m) or "") for m in modules]


_GENERATOR: list[str] = []


def _generator_stamp() -> str:
    if not _GENERATOR:
        digest = hashlib.sha256()
        for path in _generator_files():
            digest.update(path.name.encode() + path.read_bytes())
        _GENERATOR.append(digest.hexdigest())
    return _GENERATOR[0]


@functools.cache
def _class_source(cls: type) -> bytes:
    """A hash of the files that define ``cls`` and its bases (ValueError where one has none: a
    class made at the prompt or in a notebook is described by its generated text instead)."""
    digest = hashlib.sha256()
    for klass in cls.__mro__:
        if klass is object:
            continue
        try:
            path = inspect.getsourcefile(klass)
        except (TypeError, OSError):  # a built-in, or a class of __main__ without a file
            path = None
        if path is None or not Path(path).is_file():
            raise ValueError(f"{klass.__qualname__} has no source file")
        digest.update(Path(path).read_bytes())
    return digest.digest()


@functools.cache
def _dataclass_header(cls: type) -> tuple[bytes, bytes, tuple[str, ...]]:
    """A dataclass's name, its source hash and its init fields' names, once per class."""
    names = tuple(f.name for f in dataclasses.fields(cls) if f.init)
    return cls.__qualname__.encode(), _class_source(cls), names


def _describe(obj: Any, out: list[bytes], depth: int = 0) -> None:
    """Every number and name of ``obj`` into ``out`` (ValueError where one is not data).

    It runs on every simulate (the loop's name in this process): the checks are ordered by
    how often they match (floats and dataclasses first) and a dataclass's fields are read once
    per class, 280 → 130 µs for the seed's robust law (a tenth of a 10 s run's Python)."""
    if depth > 40:
        raise ValueError("too deep to describe")
    kind: type = type(obj)
    if kind is float or kind is int or kind is str or kind is bool or obj is None:
        out.append(f"{kind.__name__}:{obj!r}".encode())
    elif kind is np.ndarray:
        out.append(f"array{obj.dtype}{obj.shape}".encode())
        out.append(np.ascontiguousarray(obj).tobytes())
    elif kind is tuple or kind is list:
        out.append(f"seq{len(obj)}".encode())
        for item in obj:
            _describe(item, out, depth + 1)
    elif kind.__name__ == "PinocchioModel":  # a pinocchio.Model inside: its packed form
        from robustarm.models.tree.recursions.tree_pack import pack_tree

        packed = pack_tree(obj.tree)
        if isinstance(packed, str):
            raise ValueError(packed)
        out.append(b"PinocchioModel")
        _describe((packed, obj.joint_friction, tuple(obj.joint_names)), out, depth + 1)
    elif dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        name, source, fields = _dataclass_header(kind)
        out.append(name)
        out.append(source)  # a law's C is taped from its class's code
        for f in fields:
            _describe(getattr(obj, f), out, depth + 1)
    elif isinstance(obj, bool | int | float | str):  # subclasses: numpy's scalars, IntEnum
        out.append(f"{kind.__name__}:{obj!r}".encode())
    elif isinstance(obj, np.ndarray | tuple | list):
        _describe(np.asarray(obj) if isinstance(obj, np.ndarray) else list(obj), out, depth)
    elif isinstance(obj, dict):
        out.append(f"dict{len(obj)}".encode())
        for key in sorted(obj, key=repr):
            _describe(key, out, depth + 1)
            _describe(obj[key], out, depth + 1)
    else:
        raise ValueError(f"a {kind.__name__} is not plain data")


def description(*parts: Any) -> str | None:
    """A hash of every number in ``parts`` and of the generator, or None where some part is
    not plain data (then the loop is generated to be found: its key is its text)."""
    out: list[bytes] = [_generator_stamp().encode()]
    try:
        _describe(parts, out)
    except ValueError:
        return None
    framed = b"".join(len(chunk).to_bytes(8, "little") + chunk for chunk in out)
    return hashlib.sha256(framed).hexdigest()[:32]


# -- building ---------------------------------------------------------------------------------

_LOADED: dict[str, CompiledLoop] = {}


@dataclass
class _Slot:
    """A library's law numbers in this process: which design's are set, how many runs use them."""

    numbers: tuple[float, ...] | None = None
    running: int = 0
    changed: threading.Condition = field(default_factory=threading.Condition)


_SLOTS: dict[Path, _Slot] = {}
_SLOTS_LOCK = threading.Lock()


@contextlib.contextmanager
def _law_set(loop: CompiledLoop) -> Iterator[None]:
    """The loop's law numbers in its library for the block: runs of one design share them
    (threads at once), another design waits until they are done (the numbers are globals)."""
    with _SLOTS_LOCK:
        slot = _SLOTS.setdefault(loop.folder, _Slot())
    with slot.changed:
        while slot.running and slot.numbers != loop.law:
            slot.changed.wait()
        if slot.numbers != loop.law:
            law = np.ascontiguousarray(loop.law, dtype=float) if loop.law else np.zeros(1)
            setter = getattr(loop.library, loop_c.SET_LAW)
            setter.restype = None
            setter(ctypes.c_void_p(law.ctypes.data))
            slot.numbers = loop.law
        slot.running += 1
    try:
        yield
    finally:
        with slot.changed:
            slot.running -= 1
            slot.changed.notify_all()


def index_path(name: str) -> Path:
    """Where the index names the folder built for a description."""
    return toolchain.cache_root() / "index" / name


def recorded(name: str) -> tuple[Path, tuple[float, ...]] | None:
    """The built folder a description names and the law's numbers for it, or None."""
    path = index_path(name)
    if not path.is_file():
        return None
    folder, _, numbers = path.read_text(encoding="utf-8").partition("\n")
    built = Path(folder.strip())
    if not (built / toolchain.LIBRARY).is_file():
        return None
    return built, tuple(float.fromhex(v) for v in numbers.split())


def _load(folder: Path, n: int, varying: tuple[int, ...], conditions: Conditions,
          law: tuple[float, ...]) -> CompiledLoop:  # fmt: skip
    meta = (folder / "loop.meta").read_text(encoding="utf-8").split()
    log_size = int(meta[0])
    source = (folder / f"{PREFIX}_controller.c").read_text(encoding="utf-8")
    library = toolchain.load(folder / toolchain.LIBRARY)
    return CompiledLoop(library, n, log_size, varying, folder, source, conditions, law)


def compiled_loop(
    plant_model: Any,
    controller: Any,
    varying: Iterable[int] = (),
    conditions: Conditions | None = None,
    after: Any = None,
    *,
    mujoco: bool = False,
) -> CompiledLoop:
    """The loop of ``controller`` on a plant of ``plant_model``'s family, the packed entries
    ``varying`` read per run (the others folded from ``plant_model``), under ``conditions``
    (``after``: the plant's model after its payload change); ``mujoco``: MuJoCo steps the plant
    (its model and data are run-time inputs: one loop serves every MuJoCo plant of the size).
    Raises ConfigError where the generator has no C for a part, CompilerMissingError where no
    compiler is found."""
    varying = tuple(int(k) for k in varying)
    conditions = conditions or Conditions()
    n = int(plant_model.n)
    shown = ("MuJoCo", n, mujoco_flags()) if mujoco else plant_model
    name = description(shown, controller, varying, conditions, after)
    if name is not None and name in _LOADED:
        return _LOADED[name]
    found = recorded(name) if name is not None else None
    if name is not None and found is not None:
        loop = _load(found[0], n, varying, conditions, found[1])
        _LOADED[name] = loop
        return loop
    # The generator imports sympy (0.3 s): only where a loop is generated, never to load one.
    from robustarm.codegen.controller import controller_library
    from robustarm.codegen.plant_c import plant_code
    from robustarm.codegen.source import Provenance

    lib = controller_library(controller, PREFIX, Provenance(**PROVENANCE), simulated=True)
    privileged = getattr(controller, "vdot_source", "") == "plant_acceleration"
    # a law that reads the plant's q̈ (V̇) needs it twice at a sample: the plant's halves then
    plant = None if mujoco else plant_code(plant_model, varying, halves=privileged)
    names = lib.log_names
    rho = names.index("rho") if "rho" in names else None
    log_size = len(names)
    later = None if after is None else plant_code(after, (), prefix="after", halves=privileged)
    # the halves where every plant of the loop has them: room for the larger's values
    sizes = [code.shared for code in (plant, later) if code is not None]
    shared = max(sizes) if sizes and all(sizes) else 0
    unit = loop_c.loop_source(
        lib, "" if plant is None else plant.text, privileged=privileged, rho_index=rho,
        mujoco=mujoco, shared=shared,
        conditions=defines(conditions),
        extra_log=extra_log(conditions, n, f"{PREFIX.upper()}_LOG_SIZE"),
        signals=log_size + n * len(conditions.signals(n)),
        after="" if later is None else later.text,
    )  # fmt: skip
    meta = f"{log_size}\n"
    files = {lib.header_name: lib.header, lib.source_name: lib.source, "loop.c": unit,
             "loop.meta": meta}  # fmt: skip
    # Named by the law's shape: a design that differs only in the constants' values loads this
    # build and sets its numbers (no compiler run per tuning trial).
    path = toolchain.build(files, "loop.c", key={"controller": lib.shape, "loop.c": unit,
                                                 "loop.meta": meta},
                           flags=mujoco_flags() if mujoco else ())  # fmt: skip
    law = tuple(v for c in lib.constants for v in c.values)
    source = (path.parent / lib.source_name).read_text(encoding="utf-8")
    loop = CompiledLoop(toolchain.load(path), n, log_size, varying, path.parent, source,
                        conditions, law)  # fmt: skip
    if name is not None:
        record(name, path.parent, law)
        _LOADED[name] = loop
    return loop


@functools.cache
def mujoco_flags() -> tuple[str, ...]:
    """The compiler flags of a loop that calls MuJoCo: the ``mujoco`` package's headers and its
    library (linked by path, found again at load time through the rpath); ConfigError where
    the package is missing or ships no library to link."""
    import importlib.util

    from robustarm.resources import ConfigError

    spec = importlib.util.find_spec("mujoco")
    if spec is None or spec.origin is None:
        raise ConfigError("a MuJoCo plant needs the mujoco package: pip install mujoco")
    folder = Path(spec.origin).parent
    found = sorted(folder.glob("libmujoco.so*")) + sorted(folder.glob("libmujoco*.dylib"))
    if not (folder / "include" / "mujoco" / "mujoco.h").is_file() or not found:
        raise ConfigError(f"the mujoco package in {folder} has no C header or library to link")
    return (f"-I{folder / 'include'}", str(found[0]), f"-Wl,-rpath,{folder}")


def record(name: str, folder: Path, law: tuple[float, ...] = ()) -> None:
    """Remember which built loop a description names and the law's numbers for it (atomically:
    readers see all or none)."""
    index = index_path(name)
    index.parent.mkdir(parents=True, exist_ok=True)
    temporary = index.with_name(f".{index.name}.{os.getpid()}")
    numbers = " ".join(float(v).hex() for v in law)
    temporary.write_text(f"{folder}\n{numbers}\n", encoding="utf-8")
    os.replace(temporary, index)


__all__ = ["CompiledLoop", "compiled_loop", "description", "record", "recorded"]
