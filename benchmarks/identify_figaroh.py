"""robustarm identify against FIGAROH on one Panda log (issue 14; docs/identification.md,
"Compared with FIGAROH").

FIGAROH (https://github.com/thanhndv212/figaroh, on PyPI as ``figaroh``) runs in its own
environment, never robustarm's: make it once with ::

    python3 -m venv /tmp/figvenv
    /tmp/figvenv/bin/pip install figaroh example-robot-data-loaders==5.0.0

then run ::

    python benchmarks/identify_figaroh.py [--figaroh-python /tmp/figvenv/bin/python] [--out DIR]

One dataset: the log of ``benchmarks/identify_panda.py`` (20,000 records made to look real,
noise 0.3 N·m, viscous and Coulomb friction, masses and inertias 15 % above the URDF's).
robustarm cleans it (repeats dropped, resampled, 2 Hz zero-phase low-pass, derivatives) and
identifies it; the cleaned estimation and held-out samples (q, q̇, q̈, τ) are written to
``samples.npz``, which ``benchmarks/figaroh_side.py`` reads in FIGAROH's environment, so both
estimate from the same rows and are validated on the same rows. Prints a Markdown table
(and writes ``comparison.json`` with ``--out``). Not a test: nothing here is asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from identify_panda import import_paths, panda_log

LOCKED = ("panda_finger_joint1", "panda_finger_joint2")


def figaroh_name(name: str) -> str:
    """robustarm's column name → FIGAROH's ("panda_joint2.mx" → "mx_panda_joint2",
    "Fv_2" → "fv_panda_joint2")."""
    if "." in name:
        joint, quantity = name.split(".")
        return f"{quantity}_{joint}"
    kind, k = name.split("_")
    return f"{kind.lower()}_panda_joint{k}"


def rms(measured: np.ndarray, predicted: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean((measured - predicted) ** 2, axis=0))


def min_pseudo_inertia_eig(pi: np.ndarray, n: int) -> float:
    from robustarm.workflows.identify.physical import pseudo_inertia

    return min(float(np.linalg.eigvalsh(pseudo_inertia(b))[0]) for b in pi[: 10 * n].reshape(n, 10))


def robustarm_side(csv: Path, tmp: Path) -> tuple[dict, object, float, float]:
    """The command's wall time, then the same identification in process (for its arrays)."""
    from robustarm.models.robots import load_robot
    from robustarm.workflows.identify import Cleaning, IdentifyOptions, identify, read_log

    command = [sys.executable, "-m", "robustarm", "identify", str(csv), "--robot", "panda",
               "--out", str(tmp / "robustarm"), "--cutoff", "2"]  # fmt: skip
    started = time.perf_counter()
    subprocess.run(command, capture_output=True, text=True, check=True)
    command_seconds = time.perf_counter() - started
    report = json.loads((tmp / "robustarm" / "identification.json").read_text())
    start = load_robot("panda")
    started = time.perf_counter()
    ident = identify([read_log(csv, 7)], start, IdentifyOptions(cleaning=Cleaning(cutoff=2.0)))
    return report, ident, command_seconds, time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--figaroh-python", default="/tmp/figvenv/bin/python")
    parser.add_argument("--out", type=Path, default=None, help="keep samples and results here")
    args = parser.parse_args()
    root = import_paths()
    from robustarm.models.robots import _example_robot_urdf

    with tempfile.TemporaryDirectory() as scratch:
        tmp = args.out or Path(scratch)
        tmp.mkdir(parents=True, exist_ok=True)
        csv = tmp / "panda.csv"
        panda_log(csv)
        report, ident, command_s, identify_s = robustarm_side(csv, tmp)
        tr, te = ident.train, ident.test  # type: ignore[attr-defined]
        np.savez(
            tmp / "samples.npz", urdf=_example_robot_urdf("panda_description/urdf/panda.urdf"),
            locked=np.array(LOCKED), csv=str(csv), t_split=float(te.t[0]), cutoff=2.0,
            train_q=tr.q, train_dq=tr.dq, train_ddq=tr.ddq,
            train_tau=tr.tau, test_q=te.q, test_dq=te.dq, test_ddq=te.ddq, test_tau=te.tau,
        )  # fmt: skip
        side = root / "benchmarks" / "figaroh_side.py"
        figaroh_s = {}
        # Twice: as installed (OpenBLAS's default threads) and on one BLAS thread, the setting
        # robustarm now uses itself; the numbers are the same, the times are not.
        for label, env in (("default", {}), ("one_thread", {"OPENBLAS_NUM_THREADS": "1"})):
            started = time.perf_counter()
            done = subprocess.run(
                [args.figaroh_python, str(side), str(tmp / "samples.npz"),
                 str(tmp / f"figaroh_{label}.json")],
                capture_output=True, text=True, check=False, env={**os.environ, **env},
            )  # fmt: skip
            figaroh_s[label] = time.perf_counter() - started
            if done.returncode != 0:
                sys.exit(f"FIGAROH's side failed (exit {done.returncode}):\n{done.stderr[-3000:]}")
            timing = json.loads((tmp / f"figaroh_{label}.json").read_text())
            figaroh_s[f"{label}_qr_ls"] = timing["seconds_qr_ls"]
            figaroh_s[f"{label}_regressor"] = timing["seconds_regressor"]
            figaroh_s[f"{label}_physical"] = timing.get("physical", {}).get("seconds")
        fig = json.loads((tmp / "figaroh_default.json").read_text())
        comparison = compare(ident, fig)
        comparison["seconds"] = {
            "robustarm_command": command_s, "robustarm_identify": identify_s,
            "figaroh": figaroh_s,
        }  # fmt: skip
        comparison["rows"] = {"estimate": int(tr.t.size), "held_out": int(te.t.size)}
        comparison["versions"] = {"figaroh": fig["figaroh"], "pinocchio_figaroh": fig["pinocchio"]}
        comparison["robustarm_command_rms_all"] = report["validation"]["identified"][
            "rms_residual_all"
        ]
        if args.out:
            (tmp / "comparison.json").write_text(json.dumps(comparison, indent=1))
    print(json.dumps(comparison, indent=1))


def compare(ident, fig: dict) -> dict:  # type: ignore[no-untyped-def]
    """Base parameters in a common base, held-out RMS, physical consistency."""
    names = [figaroh_name(n) for n in ident.names]
    col = {name: i for i, name in enumerate(names)}
    p, n = len(names), ident.start.n
    # FIGAROH's M maps its remaining parameters to its base; scatter it onto robustarm's
    # columns, then express robustarm's base as combinations of FIGAROH's: K = T M.
    M_r = np.asarray(fig["M"])
    M = np.zeros((M_r.shape[0], p))
    for j, name in enumerate(fig["params_r"]):
        M[:, col[name]] = M_r[:, j]
    K = ident.base.combination
    T = K @ np.linalg.pinv(M)
    same_space = float(np.linalg.norm(K - T @ M) / np.linalg.norm(K))
    phi_fig = T @ np.asarray(fig["phi_b"])
    ols, wls = ident.ols, ident.fit
    diff = np.abs(phi_fig - ols.value)
    scale = np.maximum(np.abs(ols.value), 1e-6 * np.abs(ols.value).max())
    measured = ident.test.tau
    from robustarm.models.regressors import model_regressor
    from robustarm.workflows.identify.pipeline import stacked

    W_test, _ = stacked(model_regressor(ident.start), ident.test, ident.terms)
    Wb = ident.base.reduce(W_test)
    held = {
        "robustarm WLS": rms(measured, (Wb @ wls.value).reshape(-1, n)),
        "robustarm OLS": rms(measured, (Wb @ ols.value).reshape(-1, n)),
        "robustarm physical": ident.validation["physical"].rms_residual,
        "FIGAROH OLS": rms(measured, np.asarray(fig["predicted_test"])),
        "start URDF": ident.validation["start"].rms_residual,
    }
    own = fig["own_preprocessing"]
    held["FIGAROH OLS, its own filter and differentiation on the raw log"] = rms(
        measured, np.asarray(own["predicted_test"])
    )
    physical = fig.get("physical", {})
    if "predicted_test" in physical:
        held["FIGAROH physical (LMI)"] = rms(measured, np.asarray(physical["predicted_test"]))
    pi_phys = ident.parametrisation.pi(ident.theta)
    return {
        "rank": {"robustarm": ident.base.rank, "figaroh": fig["rank"]},
        "figaroh_own_preprocessing_rows": own["rows"],
        "eliminated_by_figaroh": fig["eliminated"],
        "base_space_mismatch": same_space,
        "base_ols_max_relative_difference": float(np.max(diff / scale)),
        "base_ols_max_difference_in_std": float(np.max(diff / np.maximum(ols.std, 1e-300))),
        "base_wls_vs_figaroh_max_difference_in_std": float(
            np.max(np.abs(phi_fig - wls.value) / np.maximum(wls.std, 1e-300))
        ),
        "condition": {
            "robustarm_unit_columns": wls.condition_number,
            "figaroh_cond_R1": fig["cond_R1"],
        },
        "held_out_rms": {k: [float(x) for x in v] for k, v in held.items()},
        "held_out_rms_all": {k: float(np.sqrt(np.mean(v**2))) for k, v in held.items()},
        "robustarm_physical_min_pseudo_inertia_eig": min_pseudo_inertia_eig(pi_phys, n),
        "figaroh_physical": {k: v for k, v in physical.items() if k != "predicted_test"},
    }


if __name__ == "__main__":
    main()
