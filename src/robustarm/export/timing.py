"""The exported step's cost per tick, measured in C (a ctypes call would cost more than the
step itself): a generated harness calls ``*_step`` ``calls`` times between two
``clock_gettime(CLOCK_MONOTONIC)`` readings, built with the library's flags."""

from __future__ import annotations

import subprocess
import tempfile
from pathlib import Path

import numpy as np

from robustarm.codegen.model_c import c_array
from robustarm.codegen.source import Library
from robustarm.export.build_files import CFLAGS
from robustarm.export.check import compiler
from robustarm.types import Array


def harness(lib: Library, inputs: tuple[Array, Array, Array, Array, Array], calls: int) -> str:
    p, up = lib.prefix, lib.prefix.upper()
    q, dq, qd, dqd, ddqd = (c_array(x) for x in inputs)
    return f"""#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
#include "{lib.header_name}"

int main(void)
{{
    static const double q[{up}_N] = {q}, dq[{up}_N] = {dq};
    static const double qd[{up}_N] = {qd}, dqd[{up}_N] = {dqd}, ddqd[{up}_N] = {ddqd};
    double tau[{up}_N], sink = 0.0;
    struct timespec a, b;
    {p}_state s;
    long k;
    {p}_init(&s, q, dq);
    {p}_step(&s, 0.0, q, dq, qd, dqd, ddqd, tau); /* warm the caches */
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (k = 1; k <= {calls}L; ++k) {{
        {p}_step(&s, 1e-3 * (double)k, q, dq, qd, dqd, ddqd, tau);
        sink += tau[0];
    }}
    clock_gettime(CLOCK_MONOTONIC, &b);
    printf("%.6e %g\\n", ((b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec)) / {calls}.0,
           sink);
    return 0;
}}
"""


def seconds_per_tick(
    lib: Library, inputs: tuple[Array, Array, Array, Array, Array], calls: int = 200_000
) -> float:
    """The median over 3 runs of the harness's seconds per ``*_step`` call."""
    with tempfile.TemporaryDirectory(prefix="robustarm-tick-") as tmp:
        folder = Path(tmp)
        (folder / lib.header_name).write_text(lib.header, encoding="utf-8")
        (folder / lib.source_name).write_text(lib.source, encoding="utf-8")
        (folder / "tick.c").write_text(harness(lib, inputs, calls), encoding="utf-8")
        exe = folder / "tick"
        command = [*compiler(), *CFLAGS, "-I", str(folder), str(folder / "tick.c"),
                   str(folder / lib.source_name), "-lm", "-o", str(exe)]  # fmt: skip
        subprocess.run(command, check=True, capture_output=True)
        runs = [float(subprocess.run([str(exe)], check=True, capture_output=True,
                                     text=True).stdout.split()[0]) for _ in range(3)]  # fmt: skip
    return float(np.median(runs))
