"""``--check``: compile the library, load it, and run the closed loop with it in the Python
controller's place against robustarm's plant, comparing every torque to the Python law's.

The C controller drives the plant (:class:`CheckedController` returns the C torque to the
simulator's reference loop); at each sample the Python controller, with its own state, computes
its torque from the same inputs. The figure is the largest over the run of
‖τ_C − τ_Py‖∞ / max(‖τ_Py‖∞, 1e-9 N·m): relative to the sample's largest torque.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.codegen.source import Library
from robustarm.config.builders import Experiment
from robustarm.control.base import logged_signals
from robustarm.export.build_files import CFLAGS
from robustarm.fast import toolchain
from robustarm.fast.controller_lib import CLibrary
from robustarm.fast.toolchain import CompilerMissingError
from robustarm.simulate import run_simulation
from robustarm.trajectories import Reference
from robustarm.types import Array

TOLERANCE = 1e-10
TORQUE_FLOOR = 1e-9  # N·m: below this a torque difference is compared absolutely


def compiler() -> list[str]:
    """The machine's C compiler, as the compiled engine finds it ($CC, cc, gcc, clang, or the
    ziglang package's); CompilerMissingError saying what to install where there is none."""
    return list(toolchain.compiler())


def compile_shared(lib: Library, folder: Path, *, cxx: bool = False) -> Path:
    """Build ``folder/lib<prefix>.so`` under -Wall -Wextra -Werror -std=c99 -O2 (or as C++)."""
    folder.mkdir(parents=True, exist_ok=True)
    (folder / lib.header_name).write_text(lib.header, encoding="utf-8")
    (folder / lib.source_name).write_text(lib.source, encoding="utf-8")
    out = folder / f"lib{lib.prefix}{'_cxx' if cxx else ''}.so"
    if cxx:
        found = shutil.which("g++") or shutil.which("c++")
        if found is None:
            raise CompilerMissingError("no C++ compiler (g++, c++) on PATH")
        cc = [found]
        flags = ["-x", "c++", "-Wall", "-Wextra", "-Werror", "-std=c++11", "-O2"]
    else:
        cc, flags = compiler(), list(CFLAGS)
    command = [*cc, *flags, "-shared", "-fPIC", str(folder / lib.source_name), "-o", str(out),
               "-lm"]  # fmt: skip
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        first = next((x for x in done.stderr.splitlines() if "error" in x), done.stderr.strip())
        raise RuntimeError(f"{cc[-1]} failed on {lib.source_name}: {first}")
    return out


@dataclass
class CheckedController:
    """The C law in the loop, the Python law beside it on the same inputs (the truth)."""

    python: Any
    c: CLibrary
    worst_torque: float = 0.0
    worst_state: float = 0.0
    steps: int = 0
    statuses: dict[int, int] = field(default_factory=dict)
    needs_plant_acceleration: bool = False
    inputs: list[Array] = field(default_factory=list)  # per sample: t, q, dq, q_d, dq_d, ddq_d

    def init(self, q0: Array, dq0: Array, ref0: Reference) -> Any:
        self.c.init(q0, dq0)
        return self.python.init(q0, dq0, ref0)

    def __call__(
        self, t: float, q: Array, dq: Array, ref: Reference, state: Any, **_: Any
    ) -> tuple[Array, Any]:
        tau_py, state = self.python(t, q, dq, ref, state)
        tau_c, status = self.c.step(t, q, dq, ref)
        self.inputs.append(np.concatenate([[t], q, dq, ref.q, ref.dq, ref.ddq]))
        tau_py = np.asarray(tau_py, dtype=float)
        scale = max(float(np.max(np.abs(tau_py))), TORQUE_FLOOR)
        self.worst_torque = max(self.worst_torque, float(np.max(np.abs(tau_c - tau_py))) / scale)
        logged = np.concatenate(
            [np.ravel(np.asarray(v, dtype=float)) for v in logged_signals(state).values()]
        )
        self.worst_state = max(self.worst_state, _relative(self.c.log(), logged))
        self.statuses[status] = self.statuses.get(status, 0) + 1
        self.steps += 1
        return tau_c, state


def _relative(a: Array, b: Array) -> float:
    if a.shape != b.shape:
        return float("inf")
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1.0), initial=0.0))


@dataclass(frozen=True)
class CheckResult:
    """The check's figures: the worst relative torque and state differences over the run."""

    torque_difference: float
    state_difference: float
    steps: int
    statuses: dict[int, int]
    diverged: bool
    inputs: Array  # (steps, 1 + 5n): what the C read at each sample, in main.c's columns
    metrics: dict[str, Any] = field(default_factory=dict)  # the closed loop's, the C law driving

    @property
    def passed(self) -> bool:
        return self.torque_difference <= TOLERANCE and not self.diverged

    def line(self) -> str:
        return (
            f"max relative torque difference: {self.torque_difference:.3g} over {self.steps} steps"
        )


def check_library(
    lib: Library, experiment: Experiment, folder: Path, *, t_final: float | None = None
) -> CheckResult:
    """Compile ``lib`` in ``folder`` and run the experiment's closed loop with it."""
    import dataclasses

    path = compile_shared(lib, folder)
    n = experiment.plant.n
    checked = CheckedController(experiment.controller, CLibrary(path, lib.prefix, n))
    options = experiment.options
    if t_final is not None:
        options = dataclasses.replace(options, t_final=t_final)
    result = run_simulation(
        experiment.plant, checked, experiment.trajectory, options, engine="reference"
    )
    return CheckResult(
        checked.worst_torque,
        checked.worst_state,
        checked.steps,
        checked.statuses,
        result.diverged,
        np.array(checked.inputs).reshape(len(checked.inputs), 1 + 5 * n),
        result.metrics(),
    )


def inputs_csv(inputs: Array, n: int) -> str:
    """The check's closed-loop inputs as the CSV that main.c reads (a header, then one sample
    per line, every double to the last bit): ``DIR_main logged_inputs.csv`` replays the check."""
    names = ["t"] + [f"{s}_{i + 1}" for s in ("q", "dq", "q_d", "dq_d", "ddq_d") for i in range(n)]
    rows = (",".join(f"{v:.17g}" for v in row) for row in inputs)
    return ",".join(names) + "\n" + "\n".join(rows) + "\n"
