"""Markers for the arithmetic that both engines run, and the small array primitives it uses.

robustarm keeps one implementation of each model's arithmetic in plain Python functions marked
:func:`kernel`: NumPy runs them as they are (the readable objects call them), and the C
generator (:mod:`robustarm.codegen`) runs the models' kernels on symbols (closed forms, through
sympy) or on recorded values (the tree recursions, :mod:`robustarm.codegen.tape`) to print the
compiled loop's C. A kernel's body therefore sticks to straight arithmetic: scalar arithmetic,
``np.cos``/``np.sqrt``-style functions, indexing ``x[i]``, writes into output arrays
(``out[i, j] = ...``), ``for i in range(x.shape[0])`` loops, and calls to other kernels and to
the primitives below. The laws are the reference loop's; the C of a law written as straight
arithmetic is taped from its Python (:mod:`robustarm.codegen.laws.traced`, which also takes the
elementwise choices at the end of this module), the others' by the hand-written emitters of
:mod:`robustarm.codegen.laws`, step for step (the export check and the golden record hold them
together).

Two other kinds of function sit at the edges of a kernel:

* **primitives** (``sub_into``, ``matvec_into``, ``dot``, ...) have a vectorised NumPy body for
  the reference path and an explicit loop (:func:`compiled_as`) that sums in the order the C
  helpers of :mod:`robustarm.codegen.laws.common` do; only the last bits of a BLAS call may
  differ.
* **boundaries** (:func:`boundary`) are where a kernel reaches a model, a plant or a ρ law. On
  the reference path they call the object (``Model`` methods, the ``plant_acceleration``
  oracle, ``RhoLaw.update``); in the compiled loop they are the generated model functions
  (``model_mass``, ``plant_forward``, …).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

F = TypeVar("F", bound=Callable[..., Any])

KERNELS: list[Callable[..., Any]] = []
"""Every function whose body the compiled engine compiles as it is."""

COMPILED_AS: dict[Callable[..., Any], Callable[..., Any]] = {}
"""Primitive -> its explicit loop (the order the C sums in)."""

BOUNDARIES: dict[str, Callable[..., Any]] = {}
"""Boundary name -> the reference (object-calling) function; robustarm.fast substitutes each."""


def kernel(f: F) -> F:
    """Mark ``f`` as arithmetic both engines run: keep its body straight arithmetic (see above)."""
    KERNELS.append(f)
    return f


def compiled_as(loop: Callable[..., Any]) -> Callable[[F], F]:
    """Give a vectorised primitive the explicit loop in the order the C helpers sum (the
    primitives' test holds the two equal)."""

    def mark(f: F) -> F:
        COMPILED_AS[f] = loop
        return f

    return mark


def boundary(f: F) -> F:
    """Mark ``f`` as a call out of a kernel into an object; the compiled engine replaces it."""
    BOUNDARIES[f.__name__] = f
    return f


# -- primitives: (n,) vectors and (n, n) matrices ---------------------------------------------


def _sub_loop(a: Any, b: Any, out: Any) -> None:
    for i in range(out.shape[0]):
        out[i] = a[i] - b[i]


@compiled_as(_sub_loop)
def sub_into(a: Any, b: Any, out: Any) -> None:
    """out = a − b."""
    np.subtract(a, b, out=out)


def _add_loop(a: Any, b: Any, out: Any) -> None:
    for i in range(out.shape[0]):
        out[i] = a[i] + b[i]


@compiled_as(_add_loop)
def add_into(a: Any, b: Any, out: Any) -> None:
    """out = a + b."""
    np.add(a, b, out=out)


def _matvec_loop(M: Any, v: Any, out: Any) -> None:
    for i in range(out.shape[0]):
        s = 0.0
        for j in range(v.shape[0]):
            s += M[i, j] * v[j]
        out[i] = s


@compiled_as(_matvec_loop)
def matvec_into(M: Any, v: Any, out: Any) -> None:
    """out = M v."""
    np.matmul(M, v, out=out)


def _matvec_add_loop(M: Any, v: Any, out: Any) -> None:
    for i in range(out.shape[0]):
        s = 0.0
        for j in range(v.shape[0]):
            s += M[i, j] * v[j]
        out[i] = out[i] + s


@compiled_as(_matvec_add_loop)
def matvec_add_into(M: Any, v: Any, out: Any) -> None:
    """out = out + M v."""
    out += M @ v


def _dot_loop(a: Any, b: Any) -> float:
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@compiled_as(_dot_loop)
def dot(a: Any, b: Any) -> float:
    """aᵀ b."""
    return float(a @ b)


def _norm_loop(a: Any) -> float:
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * a[i]
    return float(np.sqrt(s))


@compiled_as(_norm_loop)
def norm(a: Any) -> float:
    """‖a‖₂."""
    return float(np.linalg.norm(a))


def _scale_loop(alpha: float, a: Any, out: Any) -> None:
    for i in range(out.shape[0]):
        out[i] = alpha * a[i]


@compiled_as(_scale_loop)
def scale_into(alpha: float, a: Any, out: Any) -> None:
    """out = α a."""
    np.multiply(alpha, a, out=out)


def _fill_loop(value: float, out: Any) -> None:
    for i in range(out.shape[0]):
        out[i] = value


@compiled_as(_fill_loop)
def fill_into(value: float, out: Any) -> None:
    """out[:] = value."""
    out.fill(value)


# -- elementwise choices: NumPy on numbers; on recorded values (codegen.tape) each entry's own
# method, so a law written with them is taped into C conditional expressions ---------------


def _recorded(*xs: Any) -> bool:
    return any(np.asarray(x).dtype == object for x in xs)


def _each(method: str, x: Any, *args: Any) -> Any:
    """``x.method(*args)`` entry by entry (a number's entry by NumPy's function of that name)."""

    def one(v: Any, *a: Any) -> Any:
        own = getattr(v, method, None)
        return own(*a) if own is not None else _NUMPY[method](v, *a)

    return np.frompyfunc(one, 1 + len(args), 1)(x, *args)


def sign(x: Any) -> Any:
    """sgn(x) entry by entry: −1, 0 or 1, NaN for NaN (np.sign)."""
    return _each("sign", x) if _recorded(x) else np.sign(x)


def clip(x: Any, lo: Any, hi: Any) -> Any:
    """min(max(x, lo), hi) entry by entry, NaN for NaN (np.clip)."""
    return _each("clip", x, lo, hi) if _recorded(x, lo, hi) else np.clip(x, lo, hi)


def isfinite(x: Any) -> Any:
    """Whether x is neither NaN nor infinite, entry by entry (np.isfinite)."""
    return _each("isfinite", x) if _recorded(x) else np.isfinite(x)


def where(flag: Any, a: Any, b: Any) -> Any:
    """``a`` where ``flag`` (from :func:`isfinite`), else ``b``, entry by entry (np.where)."""
    return _each("where", flag, a, b) if _recorded(flag) else np.where(flag, a, b)


_NUMPY: dict[str, Callable[..., Any]] = {
    "sign": np.sign, "clip": np.clip, "isfinite": np.isfinite, "where": np.where,
}  # fmt: skip


def components(x: Any) -> Any:
    """``(..., m)`` → ``(m, ...)``: the component-first view a model kernel indexes as ``x[i]``."""
    x = np.asarray(x, dtype=float)
    # (m,) is its own view; the others by transpose, which is np.moveaxis(x, -1, 0) without its
    # argument checks (8 µs a call: most of a batched model call's Python, measured)
    return x if x.ndim == 1 else x.transpose(x.ndim - 1, *range(x.ndim - 1))
