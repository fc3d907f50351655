"""The notebook HTML of a Result, a BatchResult and a campaign summary (robustarm.display)."""

from __future__ import annotations

import base64
import re
from pathlib import Path

import numpy as np
import pytest

from robustarm.fast.batch import BatchResult
from robustarm.result import Result
from robustarm.workflows.campaign.summary import CampaignSummary

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _images(page: str) -> list[bytes]:
    return [
        base64.b64decode(m) for m in re.findall(r"data:image/png;base64,([A-Za-z0-9+/=]+)", page)
    ]


def _result(diverged: bool = False) -> Result:
    t = np.arange(0.0, 1.0, 0.01)
    q_ref = np.column_stack([np.sin(t), np.cos(t)])
    q = q_ref - np.column_stack([0.1 * np.exp(-t), 0.2 * np.exp(-2 * t)])
    return Result(
        t=t, q=q, dq=np.zeros_like(q), q_ref=q_ref, dq_ref=np.zeros_like(q),
        ddq_ref=np.zeros_like(q), tau=np.ones_like(q), signals={"rho": np.linspace(0, 5, t.size)},
        diverged=diverged, message="state beyond bound" if diverged else "",
    )  # fmt: skip


def test_result_shows_every_metric_and_its_error_plot() -> None:
    result = _result()
    page = result._repr_html_()
    for name in result.metrics():
        if name != "message":
            assert f"<td>{name}</td>" in page
    # the late max error of joint 2 (0.2 e^{-2t} at t = 0.5) is in the table, to 3 digits
    assert f"{result.metrics()['late_max_error'][1]:.3g}" in page
    (image,) = _images(page)
    assert image.startswith(PNG_MAGIC)
    assert "diverged" not in page.split("</strong>")[0]


def test_a_diverged_result_says_so_in_its_title() -> None:
    page = _result(diverged=True)._repr_html_()
    assert "(diverged)" in page.split("</strong>")[0]
    assert "state beyond bound" in page


def _batch(keep_series: bool) -> BatchResult:
    B, T, n = 4, 50, 2
    t = np.linspace(0, 1, T)
    late = np.array([[0.1, 0.2], [0.3, 0.05], [np.nan, np.nan], [0.4, 0.1]])
    q = np.zeros((B, T, n)) if keep_series else None
    return BatchResult(
        t=t, q=q, dq=q, tau=q, q_ref=np.ones((T, n)), dq_ref=np.zeros((T, n)),
        ddq_ref=np.zeros((T, n)), signals={}, metrics={"late_max_error": late},
        diverged=np.array([False, False, True, False]), messages=("",) * B,
        samples=np.full(B, T), dt_control=0.02, log_every=1,
    )  # fmt: skip


@pytest.mark.parametrize("keep_series", [True, False])
def test_batch_result_shows_the_spread_of_its_runs(keep_series: bool) -> None:
    page = _batch(keep_series)._repr_html_()
    assert "4 runs" in page
    assert "<td>diverged</td><td>1</td>" in page
    # worst joint per run: 0.2, 0.3, (diverged: left out), 0.4 -> min / median / max
    assert "0.2 / 0.3 / 0.4" in page
    (image,) = _images(page)
    assert image.startswith(PNG_MAGIC)


def test_campaign_summary_shows_its_table_and_plots(tmp_path: Path) -> None:
    png = tmp_path / "late_error.png"
    png.write_bytes(PNG_MAGIC + b"fake")
    text = "campaign c: 8 of 8 runs\npoint  success\nK=15   100 %"
    page = CampaignSummary(text, (), (tmp_path / "summary.txt", png))._repr_html_()
    assert "campaign c: 8 of 8 runs" in page
    assert "K=15   100 %" in page
    assert _images(page) == [png.read_bytes()]
