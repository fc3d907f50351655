"""Identification runs its linear algebra on one BLAS thread, whatever the caller had set
(workflows/identify/blas.py says why), and gives the caller's setting back."""

from __future__ import annotations

import numpy as np
import pytest

from robustarm.workflows.identify import Cleaning, IdentifyOptions, identify, pipeline
from robustarm.workflows.identify.synthetic import sampled_log
from tests.workflows.identify.identify_arms import GEARS, exciting

threadpoolctl = pytest.importorskip("threadpoolctl")


def _blas_threads() -> set[int]:
    return {
        int(p["num_threads"]) for p in threadpoolctl.threadpool_info() if p["user_api"] == "blas"
    }


def test_identify_factors_on_one_blas_thread_and_restores_the_callers(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from robustarm.models.closed_form.two_link import TwoLinkArm

    if not _blas_threads():
        pytest.skip("threadpoolctl finds no BLAS library to limit in this environment")
    seen: list[set[int]] = []
    original = pipeline.base_by_qr

    def recording(W: np.ndarray):  # type: ignore[no-untyped-def]
        seen.append(_blas_threads())
        return original(W)

    monkeypatch.setattr(pipeline, "base_by_qr", recording)
    start = TwoLinkArm(GEARS)
    log = sampled_log(start, exciting(start), 4.0, dt=2e-3)
    options = IdentifyOptions(cleaning=Cleaning(cutoff=0.0), physical=False)
    with threadpoolctl.threadpool_limits(limits=2, user_api="blas"):
        before = _blas_threads()
        identify([log], start, options)
        after = _blas_threads()
    assert seen == [{1}]
    assert after == before
