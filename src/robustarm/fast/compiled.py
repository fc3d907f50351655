"""numba's view of the kernels: every marked function registered, each boundary given its
implementation over the packed objects of :mod:`robustarm.fast.packed`.

Importing this module imports numba and registers with it every function marked in
:mod:`robustarm.kernels`: each :func:`~robustarm.kernels.kernel` is compiled from its own body
(``register_jitable``), each primitive from its loop, and each boundary is given an
implementation chosen *when it is typed* by the class of the packed object it receives: a
:class:`~robustarm.fast.packed.TwoLinkPacked` model gets the two-link arithmetic, a
:class:`~robustarm.fast.packed.TreePacked` the recursions of
:mod:`robustarm.models.tree.recursions.rigid_body`,
a packed ρ law or gain its own update. Registering compiles nothing: a loop compiled for one
family and law (:mod:`robustarm.fast.loops`) types, and so compiles, only what it reaches.

numba's disk cache checks only the file of the function it caches, so each loop closes over a
:func:`fingerprint` of the files its code comes from (:func:`reachable_files`).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import inspect
import os
from collections.abc import Callable, Iterable
from pathlib import Path
from types import FunctionType, ModuleType
from typing import Any, NamedTuple

import numba
import numpy as np
from numba.extending import overload, register_jitable

# The kernels of these modules are marked when they are imported; import them before the
# registration below (the models' and laws' own come with the imports that follow).
import robustarm.integrators
import robustarm.metrics
import robustarm.options  # noqa: F401
from robustarm import kernels as ops
from robustarm.control import base as control_base
from robustarm.control import gains as control_gains
from robustarm.control import rho as control_rho
from robustarm.fast import packed, rigid_body
from robustarm.models.closed_form import scara, two_link

# Compiled without numba's reference counting (NRT): every array the loop touches is allocated
# by NumPy outside it, and with NRT each call into a small kernel would pay an atomic
# increment and decrement per array argument — measured at 5–10x the kernels' arithmetic.
OPTIONS: dict[str, Any] = {"_nrt": False, "error_model": "numpy"}

# Only the plant's dynamics on the RK4 path (state_derivative -> plant_acceleration_into ->
# the family's forward_dynamics) is inlined at numba's IR level: LLVM's inliner declines calls
# with this many (exploded array) arguments. An IR-inlined kernel is typed again at every call
# site. Measured on the two-link robust loop (CPU seconds, a loaded 2-core machine): this
# choice 16 s to compile; inlining the laws as well 24 s for runs ~15 % shorter; inlining
# nothing ~13 s for runs ~50 % longer.
for _f in ops.KERNELS:
    register_jitable(**OPTIONS)(_f)

_JIT: Any = OPTIONS  # numba's stubs type jit_options narrowly
for _f, _loop in ops.COMPILED_AS.items():
    overload(_f, strict=False, jit_options=_JIT)(lambda *a, _loop=_loop, **k: _loop)


def jitable(f: Any) -> Any:
    return register_jitable(**OPTIONS)(f)


# -- model families ----------------------------------------------------------------------------


class Family(NamedTuple):
    """A model family's implementations of the model boundaries (see control.base)."""

    inverse_dynamics: Callable[..., None]  # out = B y + n
    forward_dynamics: Callable[..., None]  # out = B⁻¹(τ − n)
    mass_and_bias: Callable[..., None]  # B, n
    terms: Callable[..., None]  # B, C, g


@jitable
def friction_entry(fv: float, fs: float, dq: float) -> float:
    """F_v q̇ + F_s sgn(q̇) of one joint (eq. 2.48), as :class:`~robustarm.models.Friction`."""
    return fv * dq + fs * np.sign(dq)


@jitable
def solve_spd_into(B: Any, L: Any, out: Any) -> None:
    """out = B⁻¹ out for B symmetric positive definite, in place (L: scratch)."""
    n = out.shape[0]
    if n == 2:  # the two-link arm: Cramer's rule is a third of the latency of a factorisation
        det = B[0, 0] * B[1, 1] - B[0, 1] * B[1, 0]
        r0, r1 = out[0], out[1]
        out[0] = (B[1, 1] * r0 - B[0, 1] * r1) / det
        out[1] = (B[0, 0] * r1 - B[1, 0] * r0) / det
        return
    # B = L Lᵀ, then forward and back substitution in place in out.
    for j in range(n):
        s = B[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        L[j, j] = np.sqrt(s)
        for i in range(j + 1, n):
            s = B[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    for i in range(n):
        s = out[i]
        for k in range(i):
            s -= L[i, k] * out[k]
        out[i] = s / L[i, i]
    for i in range(n - 1, -1, -1):
        s = out[i]
        for k in range(i + 1, n):
            s -= L[k, i] * out[k]
        out[i] = s / L[i, i]


def closed_form_family(module: ModuleType) -> Family:
    """The boundaries of a closed-form model whose kernels B, C, g live in ``module``."""
    mass_matrix_into, coriolis_into = module.mass_matrix_into, module.coriolis_into
    gravity_into = module.gravity_into

    def terms(model: Any, q: Any, dq: Any, B: Any, C: Any, g: Any, work: Any) -> None:
        mass_matrix_into(model.theta, q, B)
        coriolis_into(model.theta, q, dq, C)
        gravity_into(model.theta, q, g)

    def inverse_dynamics(model: Any, q: Any, dq: Any, y: Any, out: Any, work: Any) -> None:
        """out = B(q) y + (C(q, q̇) q̇ + F(q̇)) + g(q), the sums in the order of models.base."""
        n = q.shape[0]
        B, C, g = work[0:n], work[n : 2 * n], work[3 * n]
        terms(model, q, dq, B, C, g, work)
        for i in range(n):
            by, cd = 0.0, 0.0
            for j in range(n):
                by += B[i, j] * y[j]
                cd += C[i, j] * dq[j]
            out[i] = by + ((cd + friction_entry(model.fv[i], model.fs[i], dq[i])) + g[i])

    def forward_dynamics(model: Any, q: Any, dq: Any, tau: Any, out: Any, work: Any) -> None:
        """out = B⁻¹(τ − n(q, q̇))."""
        n = q.shape[0]
        B, C, L, g = work[0:n], work[n : 2 * n], work[2 * n : 3 * n], work[3 * n]
        terms(model, q, dq, B, C, g, work)
        for i in range(n):
            cd = 0.0
            for j in range(n):
                cd += C[i, j] * dq[j]
            out[i] = tau[i] - ((cd + friction_entry(model.fv[i], model.fs[i], dq[i])) + g[i])
        solve_spd_into(B, L, out)

    def mass_and_bias(model: Any, q: Any, dq: Any, B: Any, nb: Any, work: Any) -> None:
        n = q.shape[0]
        C, g = work[n : 2 * n], work[3 * n]
        terms(model, q, dq, B, C, g, work)
        for i in range(n):
            cd = 0.0
            for j in range(n):
                cd += C[i, j] * dq[j]
            nb[i] = (cd + friction_entry(model.fv[i], model.fs[i], dq[i])) + g[i]

    inline = register_jitable(inline="always", **OPTIONS)
    return Family(jitable(inverse_dynamics), inline(forward_dynamics), jitable(mass_and_bias),
                  jitable(terms))  # fmt: skip


def _tree_inverse_dynamics(model: Any, q: Any, dq: Any, y: Any, out: Any, work: Any) -> None:
    # One recursive Newton–Euler pass, as PinocchioModel.inverse_dynamics.
    rigid_body.rnea_into(model.theta, q, dq, y, out, work)
    for i in range(q.shape[0]):
        out[i] = out[i] + friction_entry(model.fv[i], model.fs[i], dq[i])


def _tree_forward_dynamics(model: Any, q: Any, dq: Any, tau: Any, out: Any, work: Any) -> None:
    # The articulated-body algorithm on τ − F(q̇), as PinocchioModel's.
    for i in range(q.shape[0]):
        out[i] = tau[i] - friction_entry(model.fv[i], model.fs[i], dq[i])
    rigid_body.aba_into(model.theta, q, dq, out, out, work)


def _tree_mass_and_bias(model: Any, q: Any, dq: Any, B: Any, nb: Any, work: Any) -> None:
    # B by the CRBA, n by Newton–Euler with q̈ = 0 (Pinocchio's nle).
    rigid_body.crba_into(model.theta, q, B, work)
    rigid_body.bias_into(model.theta, q, dq, nb, work)
    for i in range(q.shape[0]):
        nb[i] = nb[i] + friction_entry(model.fv[i], model.fs[i], dq[i])


def _tree_terms(model: Any, q: Any, dq: Any, B: Any, C: Any, g: Any, work: Any) -> None:
    rigid_body.terms_into(model.theta, q, dq, B, C, g, work)


FAMILIES: dict[type, Family] = {
    packed.TwoLinkPacked: closed_form_family(two_link),
    packed.ScaraPacked: closed_form_family(scara),
    packed.TreePacked: Family(
        jitable(_tree_inverse_dynamics),
        jitable(_tree_forward_dynamics),
        jitable(_tree_mass_and_bias),
        jitable(_tree_terms),
    ),
}


# -- ρ laws and gains --------------------------------------------------------------------------


def _rho_update(law: Any, rho: float, xi_norm: float, z_norm: float, K_norm: float,
                Vdot: float, dt: float) -> float:  # fmt: skip
    """ρ_k of the law's kind (see :class:`~robustarm.fast.packed.RhoPacked`)."""
    p = law.p
    if law.kind == packed.FIXED_RHO:
        return p[0]
    if law.kind == packed.BOUND_RHO:
        return control_rho.bound_rho(p[0], p[1], p[2], p[3], xi_norm, K_norm)
    return control_rho.adaptive_rho_step(p[0], p[1], p[2], p[3], p[4], p[5], rho, z_norm, Vdot, dt)


def _gain_into(gain: Any, e: Any, de: Any, out: Any) -> None:
    """The gain matrix at (e, ė), of its kind (:class:`~robustarm.fast.packed.GainPacked`)."""
    n = e.shape[0]
    M, P = gain.M, gain.P
    for i in range(n):
        for j in range(n):
            out[i, j] = M[i, j]
    if gain.kind == packed.PROPORTIONAL_GAIN:
        for i in range(n):
            out[i, i] = control_gains.proportional_gain_entry(P[0, i], P[1, i], e[i])
    elif gain.kind == packed.DERIVATIVE_GAIN:
        for i in range(n):
            out[i, i] = control_gains.derivative_gain_entry(P[0, i], P[1, i], P[2, i], e[i], de[i])


RHO_LAWS: dict[type, Any] = {packed.RhoPacked: jitable(_rho_update)}
GAINS: dict[type, Any] = {packed.GainPacked: jitable(_gain_into)}


# -- the boundaries, chosen by the packed object's class when typed ----------------------------


def _chooser(table: dict[type, Any], attribute: str | None = None) -> Callable[..., Any]:
    def choose(obj: Any, *args: Any, **kwargs: Any) -> Any:
        impl = table.get(getattr(obj, "instance_class", type(None)))
        if impl is None:
            return None  # not a packed object numba knows: no implementation
        return impl if attribute is None else getattr(impl, attribute)

    return choose


SUBSTITUTES: dict[str, Callable[..., Any]] = {
    "inverse_dynamics_into": _chooser(FAMILIES, "inverse_dynamics"),
    "model_terms_into": _chooser(FAMILIES, "terms"),
    "mass_and_bias_into": _chooser(FAMILIES, "mass_and_bias"),
    "plant_acceleration_into": _chooser(FAMILIES, "forward_dynamics"),
    "rho_update": _chooser(RHO_LAWS),
    "gain_into": _chooser(GAINS),
}
if set(SUBSTITUTES) != set(ops.BOUNDARIES):
    raise RuntimeError(f"compiled substitutes {sorted(SUBSTITUTES)} != {sorted(ops.BOUNDARIES)}")
for _name, _choose in SUBSTITUTES.items():
    _inline: Any = "always" if _name == "plant_acceleration_into" else "never"
    overload(ops.BOUNDARIES[_name], strict=False, jit_options=_JIT, inline=_inline)(_choose)


def state_derivative(plant: Any, x: Any, tau: Any, out: Any, work: Any) -> None:
    """ẋ = [q̇, q̈] of the plant at x = [q, q̇] under the held τ."""
    n = x.shape[0] // 2
    for i in range(n):
        out[i] = x[n + i]
    control_base.plant_acceleration_into(plant, x[:n], x[n:], tau, out[n:], work)


register_jitable(inline="always", **OPTIONS)(state_derivative)


def scratch(n: int, batch: tuple[int, ...] = (), *, tree: bool = False) -> tuple[Any, ...]:
    """The scratch arrays of a loop (vectors, matrices, stages, work), with leading ``batch``
    axes, for models of n joints (``tree``: a tree model or plant among them, whose recursions
    keep per-body rows in work)."""
    rows = max(3 * n + 4, rigid_body.WORK_ROWS) if tree else 3 * n + 4
    return (
        np.zeros((*batch, 9, n)),
        np.zeros((*batch, 4, n, n)),
        np.zeros((*batch, 7, 2 * n)),
        np.zeros((*batch, rows, n)),
    )


# -- fingerprints ------------------------------------------------------------------------------


def _functions_in(obj: Any) -> Iterable[Any]:
    if isinstance(obj, Family):
        yield from obj
    elif isinstance(obj, dict):
        yield from obj.values()
    else:
        yield obj


def _code_names(code: Any) -> set[str]:
    names = set(code.co_names) | set(code.co_freevars)
    for const in code.co_consts:
        if inspect.iscode(const):
            names |= _code_names(const)
    return names


def reachable_files(roots: Iterable[Any]) -> list[Path]:
    """The source files of ``roots`` and of every robustarm function they call, followed
    through globals, module attributes and closures (primitives to their compiled loops;
    boundaries are not followed: their substitutes for a loop are among its roots)."""
    boundaries = set(ops.BOUNDARIES.values())
    stack = [f for root in roots for f in _functions_in(root)]
    seen: set[Any] = set()
    files: set[Path] = set()
    while stack:
        f = stack.pop()
        if not isinstance(f, FunctionType) or f in seen or f in boundaries:
            continue
        if not f.__module__.startswith("robustarm"):
            continue
        seen.add(f)
        files.add(Path(inspect.getsourcefile(f) or ""))
        if f in ops.COMPILED_AS:
            stack.append(ops.COMPILED_AS[f])
        names = _code_names(f.__code__)
        cells = dict(zip(f.__code__.co_freevars, f.__closure__ or (), strict=True))
        for name in names:
            obj = cells[name].cell_contents if name in cells else f.__globals__.get(name)
            if isinstance(obj, ModuleType) and obj.__name__.startswith("robustarm"):
                stack.extend(getattr(obj, a) for a in names if hasattr(obj, a))
            elif obj is not None:
                stack.extend(_functions_in(obj))
    return sorted(files)


def fingerprint(files: Iterable[Path]) -> int:
    """A hash of the files' contents (and numba's version): the cache key of a loop."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(set(files)):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return int(digest.hexdigest()[:15], 16)


def named_for(f: FunctionType, *key: Any) -> FunctionType:
    """``f``, renamed for ``key`` (classes by name): one name per loop that a factory builds.

    numba names compiled code by the function's qualified name, a counter of the process that
    compiled it and the argument types — not by the closure's contents — and a loop carries the
    functions it calls as weak symbols. Two loops of one factory compiled in two processes (two
    campaign workers, two pytest workers) could so carry one name for two codes: a process that
    loaded both ran the first one's single loop inside the second's batch loop (wrong numbers,
    or an abort, seen with the computed-torque and robust batch loops of the two-link arm).
    """
    suffix = "_".join(k.__name__ if isinstance(k, type) else str(k) for k in key)
    f.__name__ = f"{f.__name__}_{suffix}"
    f.__qualname__ = f"{f.__qualname__}_{suffix}"
    return f


def guard_disk_cache(dispatcher: Any) -> None:
    """Make a cached function's disk cache safe for several processes and for upgrades.

    numba keeps one index per function (its loops, built per key by one factory, share one) and
    names a new entry's data file after the entries it finds in the index. Two processes
    compiling two loops at once both read the index, both take the next number, and each writes
    its index and its data: the index of one could end up naming the data of the other, and a
    later run load another loop's machine code (wrong numbers, or an abort — seen with three
    pytest workers). Saving is therefore serialised across processes by a lock file beside the
    index, so each writer reads the index the previous one left.

    numba also unpickles an index before it checks that it is fresh, and the index names the
    classes of its signatures: one written before a packed class was renamed (an upgrade leaves
    the old ``__pycache__`` beside the new sources) raised AttributeError on every run. Such an
    index is removed, and the loop compiles afresh.
    """
    cache_file: Any = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    load = getattr(cache_file, "_load_index", None)
    path = getattr(cache_file, "_index_path", None)
    save = getattr(cache_file, "save", None)
    if load is None or path is None or save is None:  # not cached, or a numba laid out otherwise
        return
    try:
        load()
    except Exception:  # an unpickling error of any kind: the index is unusable as it is
        with contextlib.suppress(OSError):
            os.remove(path)

    def locked_save(key: Any, data: Any) -> None:
        try:
            lock = open(f"{path}.lock", "a")  # noqa: SIM115 (held until the save is done)
        except OSError:  # an unwritable cache folder: numba's own save reports what it can
            save(key, data)
            return
        with lock:
            fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file is closed
            save(key, data)

    cache_file.save = locked_save


def fingerprint_of(*roots: Any) -> int:
    """:func:`fingerprint` of the files reachable from ``roots`` (for compiled entry points
    outside the loops, e.g. the tests' calls of the tree recursions)."""
    return fingerprint(reachable_files(roots))
