"""FIGAROH's half of ``benchmarks/identify_figaroh.py``; runs in FIGAROH's own environment.

Not part of robustarm (it imports figaroh and Pinocchio, never robustarm). Reads the samples
the other half wrote (``samples.npz``: the cleaned q, q̇, q̈, τ of the estimation and held-out
rows, the URDF's path), identifies the Panda's base parameters with FIGAROH's tools the way
its ``BaseIdentification`` does (the joint-torque regressor with viscous, Coulomb and
armature columns, zero columns eliminated, the double QR, least squares on the base
columns) and its physically consistent LMI fit (``physical_fit.solve_direct_effort_fit``),
and writes what it found as JSON. Run::

    FIGAROH_PYTHON benchmarks/figaroh_side.py samples.npz result.json
"""

from __future__ import annotations

import json
import sys
import time
import traceback
from importlib.metadata import version
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
from figaroh.identification import physical_fit as pf
from figaroh.identification.identification_tools import (
    calculate_first_second_order_differentiation,
    low_pass_filter_data,
)
from figaroh.identification.parameter import (
    add_standard_additional_parameters,
    get_standard_parameters,
)
from figaroh.tools.qrdecomposition import QRDecomposer
from figaroh.tools.regressor import (
    build_regressor_basic,
    build_regressor_reduced,
    get_index_eliminate,
)

CONFIG = {"has_friction": True, "has_actuator_inertia": True, "act_idxv": list(range(7))}


def panda(urdf: str, locked: list[str]) -> SimpleNamespace:
    full = pin.buildModelFromUrdf(urdf)
    ids = [full.getJointId(name) for name in locked]
    model = pin.buildReducedModel(full, ids, pin.neutral(full))
    return SimpleNamespace(model=model, data=model.createData())


def regressor(robot: SimpleNamespace, d: np.lib.npyio.NpzFile, part: str) -> np.ndarray:
    """W (joint-major rows, FIGAROH's layout) of one part's samples."""
    q, dq, ddq = (np.asarray(d[f"{part}_{k}"]) for k in ("q", "dq", "ddq"))
    return build_regressor_basic(robot, q, dq, ddq, CONFIG)


def own_preprocessing(robot: SimpleNamespace, csv: str, t_split: float, cutoff: float) -> dict:
    """The raw CSV's estimation part (t < t_split) through FIGAROH's own filter and
    differentiation instead of robustarm's cleaning: nothing dropped or resampled (FIGAROH
    has no such step), q low-passed, q̇ and q̈ by its differences over the logged stamps."""
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    data = data[data[:, 0] < t_split]
    t, q, tau = data[:, 0], data[:, 1:8], data[:, 15:22]
    # low_pass_filter_data designs butter(5, ts · f / 2): a normalised cutoff of ts·f/2 is
    # f/4 Hz, so 4× the wanted cutoff is passed to get it.
    cfg = {"ts": float(np.median(np.diff(t))), "cut_off_frequency_butterworth": 4 * cutoff}
    border = 25  # what low_pass_filter_data drops at each end (5 × its order 5)
    qf, tf = low_pass_filter_data(q, cfg), t[border:-border]
    q_, dq_, ddq_ = calculate_first_second_order_differentiation(
        robot.model, qf, cfg, dt=np.diff(tf)
    )
    return {"q": q_, "dq": dq_, "ddq": ddq_, "tau": tau[border:-border][:-2]}


def main() -> None:
    samples, result_path = sys.argv[1], sys.argv[2]
    d = np.load(samples, allow_pickle=False)
    robot = panda(str(d["urdf"]), [str(x) for x in d["locked"]])
    out: dict = {"figaroh": version("figaroh"), "pinocchio": pin.__version__}
    params = get_standard_parameters(robot.model, CONFIG)
    params.update(add_standard_additional_parameters(robot.model, CONFIG))
    out["standard_names"] = list(params)
    tau = np.asarray(d["train_tau"]).T.reshape(-1)  # joint-major, as W's rows
    started = time.perf_counter()
    W = regressor(robot, d, "train")
    built = time.perf_counter()
    idx_e, params_r = get_index_eliminate(W, params, tol_e=1e-6)
    W_e = build_regressor_reduced(W, idx_e)
    dec = QRDecomposer(tolerance=1e-6)  # BaseIdentification's default tol_qr
    _, _, expressions, phi_b, _ = dec.double_decomposition(tau, W_e, params_r, params)
    done = time.perf_counter()
    base = dec.get_base_indices()
    W_test = build_regressor_reduced(regressor(robot, d, "test"), idx_e)
    predicted = (W_test[:, base] @ phi_b).reshape(7, -1).T  # back to sample-major
    out.update(
        seconds_regressor=built - started,
        seconds_qr_ls=done - built,
        eliminated=[list(params)[i] for i in idx_e],
        params_r=list(params_r),
        rank=len(base),
        expressions=list(expressions),
        phi_b=phi_b.tolist(),
        M=dec.get_M().tolist(),
        cond_R1=dec.get_diagnostics()["cond_R1"],
        predicted_test=predicted.tolist(),
    )
    own = own_preprocessing(robot, str(d["csv"]), float(d["t_split"]), float(d["cutoff"]))
    W_own = build_regressor_basic(robot, own["q"], own["dq"], own["ddq"], CONFIG)
    tau_own = own["tau"].T.reshape(-1)
    keep = [i for i in range(W_own.shape[1]) if i not in set(idx_e)]
    phi_own, *_ = np.linalg.lstsq(W_own[:, keep][:, base], tau_own, rcond=None)
    out["own_preprocessing"] = {
        "rows": int(own["q"].shape[0]),
        "predicted_test": (W_test[:, base] @ phi_own).reshape(7, -1).T.tolist(),
    }
    # The physically consistent fit, as its selection.run_physical_fit calls it (the prior:
    # the URDF's standard parameters; friction and armature free).
    try:
        started = time.perf_counter()
        names = list(params)
        problem = pf.build_problem(
            W, tau, names, list(robot.model.names[1:]), prior=np.array(list(params.values()))
        )
        record = pf.solve_direct_effort_fit(problem, solver="cvxopt")
        out["physical"] = {
            "seconds": time.perf_counter() - started,
            "status": record.solver_status,
            "accepted": bool(record.accepted),
            "exception": record.exception,
            "min_eig": {k: v["min_eig"] for k, v in record.feasibility.items()},
        }
        if record.theta is not None:
            theta = np.asarray(record.theta)
            W_full_test = regressor(robot, d, "test")
            out["physical"]["predicted_test"] = (W_full_test @ theta).reshape(7, -1).T.tolist()
    except Exception:  # FIGAROH's own failure is a result to report, not a crash here
        out["physical"] = {"error": traceback.format_exc(limit=3)}
    with open(result_path, "w") as f:
        json.dump(out, f)


if __name__ == "__main__":
    main()
