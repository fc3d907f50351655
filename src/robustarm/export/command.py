"""``robustarm export``: an experiment's controller as a C library, written and checked.

:func:`export_library` builds the experiment and turns its controller and the controller's
model into C (:mod:`robustarm.codegen`, the generator whose text the compiled
loop includes too); :func:`write_export` writes the
folder atomically (:func:`robustarm.output.folders.atomic_folder`): nothing half-written.
"""

from __future__ import annotations

import datetime
from pathlib import Path

from robustarm.codegen.controller import controller_library
from robustarm.codegen.source import Library, Provenance
from robustarm.config import ConfigError, ExperimentConfig
from robustarm.config.builders import Experiment, build
from robustarm.export.build_files import cmakelists, main_c, makefile
from robustarm.output.folders import atomic_folder, check_replaceable

LOGGED_INPUTS = "logged_inputs.csv"  # written by --check: the inputs the checked C loop read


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
    config: ExperimentConfig, out: Path, *, version: str, force: bool = False, check: bool = False
) -> tuple[list[str], list[str], bool]:
    """Export (and with ``check`` verify) one experiment: (files, the check's lines, passed);
    the last line is ``max relative torque difference: X over N steps``."""
    experiment = build(config)
    check_replaceable(out, kind="export", force=force)
    lib = export_library(experiment, version=version)
    lines: list[str] = []
    passed = True
    extra: dict[str, str] = {}
    if check:
        import tempfile

        from robustarm.export.check import (
            CompilerMissingError,
            check_library,
            compile_shared,
            inputs_csv,
        )

        with tempfile.TemporaryDirectory(prefix="robustarm-export-") as tmp:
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
                lines.append(f"check skipped: {exc}")
            except RuntimeError as exc:
                raise ConfigError(f"--check: {str(exc).splitlines()[0]}") from None
            else:
                lines.append(result.line())
                passed = result.passed
                # What the checked loop fed the C, for main.c: `make && ./NAME_main
                # logged_inputs.csv` replays the check outside Python.
                extra[LOGGED_INPUTS] = inputs_csv(result.inputs, experiment.plant.n)
    return write_export(lib, out, force=force, extra=extra), lines, passed
