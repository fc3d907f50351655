"""``robustarm export``: an experiment's controller as a C library, written and checked.

:func:`export_library` builds the experiment and turns its controller and the controller's
model into C (:mod:`robustarm.codegen`, the generator whose text the compiled
loop includes too); :func:`write_export` writes the
folder atomically (:func:`robustarm.output.folders.atomic_folder`): nothing half-written.
"""

from __future__ import annotations

import datetime
from pathlib import Path
from typing import Any

import numpy as np

from robustarm.codegen.controller import controller_library
from robustarm.codegen.source import Library, Provenance
from robustarm.config import ConfigError, ExperimentConfig
from robustarm.config.builders import Experiment, build
from robustarm.export.build_files import cmakelists, main_c, makefile
from robustarm.output.folders import atomic_folder, check_replaceable

LOGGED_INPUTS = "logged_inputs.csv"  # written by --check: the inputs the checked C loop read
SIL_FILE = "sil.json"  # written by --sil: the metrics of the C law's and the Python law's runs


def export_library(experiment: Experiment, *, version: str, date: str | None = None) -> Library:
    """The experiment's controller as C, its provenance (robustarm ``version``, ``date``:
    now by default) in the header."""
    config = experiment.config
    origin = Provenance(
        experiment=config.name,
        version=version,
        date=date or datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        dt_control=experiment.options.dt_control,
        notes=config.notes,
    )
    return controller_library(experiment.controller, config.name, origin)


def write_export(
    lib: Library, out: Path, *, force: bool = False, extra: dict[str, str] | None = None
) -> list[str]:
    """Write the library, its build files, main.c and ``extra`` (name: text) into ``out``;
    the names written."""
    files = {
        lib.header_name: lib.header,
        lib.source_name: lib.source,
        "main.c": main_c(lib),
        "Makefile": makefile(lib),
        "CMakeLists.txt": cmakelists(lib),
        **(extra or {}),
    }
    with atomic_folder(out, kind="export", force=force) as folder:
        for name, text in files.items():
            (folder / name).write_text(text, encoding="utf-8")
    return list(files)


def run_export(
    config: ExperimentConfig,
    out: Path,
    *,
    version: str,
    force: bool = False,
    check: bool = False,
    sil: bool = False,
) -> tuple[list[str], list[str], bool]:
    """Export (and with ``check`` verify) one experiment: (files, the check's lines, passed);
    the check's last line is ``max relative torque difference: X over N steps``.

    ``sil`` (software in the loop) runs the same closed loop with the compiled library driving
    robustarm's plant, and the Python law alone on that plant, writes both runs' metrics to
    ``sil.json`` and ends with ``SIL late max error: X rad (Python law: Y rad)`` (the worst
    joint's, over the last half of the run)."""
    experiment = build(config)
    check_replaceable(out, kind="export", force=force)
    lib = export_library(experiment, version=version)
    lines: list[str] = []
    passed = True
    extra: dict[str, str] = {}
    if check or sil:
        import tempfile

        from robustarm.export.check import (
            CompilerMissingError,
            check_library,
            compile_shared,
            inputs_csv,
        )

        with tempfile.TemporaryDirectory(prefix="robustarm-export-") as tmp:
            if check:
                try:
                    compile_shared(lib, Path(tmp) / "cxx", cxx=True)
                    lines.append("compiles as C++ too (-x c++ -std=c++11 -Wall -Wextra -Werror)")
                except CompilerMissingError as exc:
                    lines.append(f"C++ not checked: {exc}")
                except RuntimeError as exc:
                    lines.append(f"does not compile as C++: {str(exc).splitlines()[0]}")
            try:
                result = check_library(lib, experiment, Path(tmp) / "c")
            except CompilerMissingError as exc:
                if sil:
                    raise ConfigError(f"--sil needs a C compiler: {exc}") from None
                lines.append(f"check skipped: {exc}")
            except RuntimeError as exc:
                raise ConfigError(f"--{'check' if check else 'sil'}: "
                                  f"{str(exc).splitlines()[0]}") from None  # fmt: skip
            else:
                if check:
                    lines.append(result.line())
                    passed = result.passed
                    # What the checked loop fed the C, for main.c: `make && ./NAME_main
                    # logged_inputs.csv` replays the check outside Python.
                    extra[LOGGED_INPUTS] = inputs_csv(result.inputs, experiment.plant.n)
                if sil:
                    extra[SIL_FILE], line = _software_in_the_loop(experiment, result.metrics)
                    lines.append(line)
    return write_export(lib, out, force=force, extra=extra), lines, passed


def _late_max(metrics: dict[str, Any]) -> float:
    return float(np.max(np.asarray(metrics["late_max_error"], dtype=float)))


def _software_in_the_loop(experiment: Experiment, c_metrics: dict[str, Any]) -> tuple[str, str]:
    """sil.json and the SIL line: the C law's closed loop (already run) beside the Python law's
    on the same plant, conditions and trajectory (the reference loop, as the C's was)."""
    from robustarm.resources import json_text
    from robustarm.simulate import run_simulation

    python = run_simulation(experiment.plant, experiment.controller, experiment.trajectory,
                            experiment.options, engine="reference").metrics()  # fmt: skip
    table = {"c_library": c_metrics, "python_law": python}
    line = (f"SIL late max error: {_late_max(c_metrics):.9g} rad "
            f"(Python law: {_late_max(python):.9g} rad)")  # fmt: skip
    return json_text(table), line
