"""Campaigns end to end: deterministic tables, resume after a kill, failed chunks, Dask.

Runs are 0.05–0.2 s long so that the whole file takes seconds; what is tested is the
bookkeeping (which runs, which values, which rows), not the control.
"""

from __future__ import annotations

import dataclasses
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pyarrow.parquet as pq
import pytest

from robustarm.config import ConfigError
from robustarm.workflows.campaign import (
    DaskExecutor,
    LocalExecutor,
    load_campaign,
    run_campaign,
    summarize,
)
from robustarm.workflows.campaign.distributions import UniformDistribution
from robustarm.workflows.campaign.resolved import Campaign
from robustarm.workflows.campaign.sampling import draws, sample_seed
from robustarm.workflows.campaign.storage import FAILURES, PARTS, TABLE

CAMPAIGN = """
base = "seed_adaptive_k1000"
samples = 3
seed = 11
chunk_size = 2
[set]
"simulation.t_final" = {t_final}
[[distributions]]
type = "relative"
target = "plant.params.a1"
percent = 30
[[distributions]]
type = "uniform"
target = "plant.payload"
low = 0.0
high = 1.0
[grid.variants.ct.replace]
controller = {{ type = "computed_torque", Kp = [49, 68], Kd = [15, 28] }}
[grid.variants.online.grid]
"controller.epsilon" = [0.0, 0.07]
"""


def write(tmp_path: Path, text: str, name: str = "campaign.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def rows(folder: Path) -> list[dict[str, Any]]:
    """The results table as rows, NaN made comparable (a run that never settles has NaN)."""
    table = pq.read_table(folder / TABLE)
    return [
        {k: "nan" if isinstance(v, float) and math.isnan(v) else v for k, v in row.items()}
        for row in table.to_pylist()
    ]


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> tuple[Path, list[dict[str, Any]]]:
    """The small campaign run once on 2 local workers: its file and its table."""
    tmp = tmp_path_factory.mktemp("reference")
    path = write(tmp, CAMPAIGN.format(t_final=0.05))
    out = tmp / "out"
    outcome = run_campaign(
        load_campaign(path), out, executor=LocalExecutor(2), progress=False, csv=True
    )
    assert outcome.complete and not outcome.failures
    return path, rows(out)


@pytest.mark.slow
def test_table_has_one_row_per_run_with_values_and_metrics(reference) -> None:
    path, table = reference
    assert [r["run"] for r in table] == list(range(9))
    first = table[0]
    for key in ("point", "sample", "seed", "variant", "controller.epsilon", "plant.params.a1"):
        assert key in first
    for key in ("late_rms_error_1", "late_rms_error_2", "max_torque_2", "diverged", "message"):
        assert key in first
    assert (path.parent / "out" / "results.csv").is_file()
    # Points: ct, online ε = 0, online ε = 0.07; the ct point has no ε (another variant's axis).
    assert [r["variant"] for r in table[::3]] == ["ct", "online", "online"]
    assert [r["controller.epsilon"] for r in table[::3]] == [None, 0.0, 0.07]
    # Common random numbers: sample j is the same plant at every grid point.
    for j in range(3):
        same = {(r["seed"], r["plant.params.a1"], r["plant.payload"]) for r in table[j::3]}
        assert len(same) == 1
    a1 = [r["plant.params.a1"] for r in table]
    assert all(0.7 <= a <= 1.3 for a in a1) and len(set(a1)) == 3


@pytest.mark.slow
def test_same_table_whatever_workers_and_chunk_size(reference, tmp_path) -> None:
    path, expected = reference
    campaign = load_campaign(path)
    for workers, chunk_size in ((1, 1), (2, 5)):
        out = tmp_path / f"w{workers}c{chunk_size}"
        changed = dataclasses.replace(campaign, chunk_size=chunk_size)
        run_campaign(changed, out, executor=LocalExecutor(workers), progress=False)
        assert len(list((out / PARTS).glob("*.parquet"))) == math.ceil(9 / chunk_size)
        assert rows(out) == expected


@pytest.mark.slow
def test_summary_writes_table_and_plots(reference) -> None:
    path, _ = reference
    result = summarize(path.parent / "out")
    assert "ct" in result.text and "online, epsilon=0.07" in result.text
    assert [s.runs for s in result.stats] == [3, 3, 3]
    summary = path.parent / "out" / "summary"
    for name in ("summary.txt", "late_error.png", "worst_error.png"):
        assert (summary / name).is_file(), name
    # 3 samples per point are too few to bin runs by their uncertainty level.
    assert not (summary / "success_vs_uncertainty.png").exists()
    assert (summary / "worst_run" / "series.npz").is_file()


@pytest.mark.slow
def test_existing_folder_needs_resume_and_the_same_campaign(reference, tmp_path) -> None:
    path, _ = reference
    out = path.parent / "out"
    with pytest.raises(ConfigError, match="pass --resume"):
        run_campaign(load_campaign(path), out, progress=False)
    other = write(tmp_path, CAMPAIGN.format(t_final=0.05).replace("seed = 11", "seed = 12"))
    with pytest.raises(ConfigError, match=r"different campaign.*seed: 11 then, now 12"):
        run_campaign(load_campaign(other), out, resume=True, progress=False)
    # Nothing to do: a resumed, complete campaign just reassembles the same table.
    before = rows(out)
    outcome = run_campaign(load_campaign(path), out, resume=True, progress=False)
    assert outcome.complete and rows(out) == before


@pytest.mark.slow
def test_killed_campaign_resumes_to_the_uninterrupted_table(tmp_path) -> None:
    text = CAMPAIGN.format(t_final=0.2).replace("samples = 3", "samples = 10")
    text = text.replace("chunk_size = 2", "chunk_size = 1")  # 30 chunks: time to kill it
    path = write(tmp_path, text)
    out = tmp_path / "killed"
    process = subprocess.Popen(
        [sys.executable, "-m", "robustarm", "campaign", str(path), f"--out={out}", "--workers=1"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own process group: the kill takes its workers too
    )
    try:
        deadline = time.monotonic() + 120
        while not list((out / PARTS).glob("part-*.parquet")) and time.monotonic() < deadline:
            time.sleep(0.02)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    parts = list((out / PARTS).glob("part-*.parquet"))
    assert 1 <= len(parts) < 30, "the campaign was not interrupted"
    assert not (out / TABLE).exists()

    campaign = load_campaign(path)
    outcome = run_campaign(campaign, out, executor=LocalExecutor(2), resume=True, progress=False)
    assert outcome.complete and not outcome.failures
    whole = tmp_path / "whole"
    run_campaign(campaign, whole, executor=LocalExecutor(2), progress=False)
    resumed = rows(out)
    assert [r["run"] for r in resumed] == list(range(30))  # each run once
    assert resumed == rows(whole)


def failing_campaign(tmp_path: Path) -> tuple[Campaign, set[int]]:
    """A campaign whose sampled link mass is negative for some runs (build() rejects them).

    Such a range is refused when a file is read (its edge is checked), so the campaign is read
    with a valid range and the range widened afterwards: what is tested is a chunk that raises
    in a worker, whatever the cause.
    """
    # m_l1 uniform in [-60, 100] kg: negative where u < 0.375. Pick a seed with failures and
    # successes among the 6 samples.
    for seed in range(100):
        bad = {j for j in range(6) if draws(sample_seed(seed, j), 1)[0] < 0.375}
        if 1 <= len(bad) <= 3:
            break
    text = f"""
base = "seed_ct_uncertain"
samples = 6
seed = {seed}
chunk_size = 1
[set]
"simulation.t_final" = 0.05
[[distributions]]
type = "uniform"
target = "plant.params.m_l1"
low = 0.0
high = 100.0
"""
    campaign = load_campaign(write(tmp_path, text, "failing.toml"))
    wide = UniformDistribution("uniform", "plant.params.m_l1", -60.0, 100.0)
    points = tuple(dataclasses.replace(p, distributions=(wide,)) for p in campaign.points)
    return dataclasses.replace(campaign, points=points), bad


@pytest.mark.slow
def test_failing_chunks_are_retried_reported_and_the_rest_stands(tmp_path) -> None:
    campaign, bad = failing_campaign(tmp_path)
    out = tmp_path / "out"
    outcome = run_campaign(campaign, out, executor=LocalExecutor(2), progress=False)
    assert {f.runs for f in outcome.failures} == {(j,) for j in bad}
    assert all(f.attempts == 3 for f in outcome.failures)
    assert all("m_l1" in f.error and "non-negative" in f.error for f in outcome.failures)
    assert [r["run"] for r in rows(out)] == sorted(set(range(6)) - bad)
    assert (out / FAILURES).is_file()
    # A resume retries only the failed chunks (and they fail again, deterministically).
    again = run_campaign(campaign, out, resume=True, progress=False, retries=0)
    assert {f.runs for f in again.failures} == {(j,) for j in bad}
    assert all(f.attempts == 1 for f in again.failures)


@pytest.mark.slow
def test_dask_cluster_gives_the_same_table(reference, tmp_path) -> None:
    distributed = pytest.importorskip("distributed")
    path, expected = reference
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        executor = DaskExecutor(cluster.scheduler_address)
        out = tmp_path / "dask"
        outcome = run_campaign(load_campaign(path), out, executor=executor, progress=False)
        assert outcome.complete
        assert rows(out) == expected
        # Failures on a cluster: retried by Dask, then reported; the other runs stand.
        failing, bad = failing_campaign(tmp_path)
        outcome = run_campaign(failing, tmp_path / "dask_fail", executor=executor, progress=False)
        assert {f.runs for f in outcome.failures} == {(j,) for j in bad}
        assert outcome.n_done == 6 - len(bad)


@pytest.mark.slow
def test_a_diverged_run_is_a_row_not_a_crash(tmp_path) -> None:
    text = """
base = "seed_ct_uncertain"
[set]
"simulation.t_final" = 0.1
[grid]
"simulation.divergence_bound" = [1e6, 0.5]
"""
    out = tmp_path / "out"
    run_campaign(load_campaign(write(tmp_path, text)), out, progress=False)
    calm, wild = rows(out)
    assert calm["diverged"] is False and calm["message"] == ""
    assert wild["diverged"] is True and "diverged at t =" in wild["message"]
    result = summarize(out)
    assert [s.diverged for s in result.stats] == [0, 1]
    assert "diverged" in result.text.splitlines()[-1]
    # The worst run (the diverged one) is re-simulated with its full series.
    assert "divergence_bound = 0.5" in (out / "summary" / "worst_run" / "config.toml").read_text()


def test_the_loops_are_compiled_once_per_variant_before_the_workers_start(tmp_path) -> None:
    from robustarm.workflows.campaign.worker import compile_loops

    campaign = load_campaign(write(tmp_path, CAMPAIGN.format(t_final=0.05)))
    assert {p.variant for p in campaign.points} == {"ct", "online"}
    assert compile_loops(campaign) == 2  # one short run of each variant, not one per point
