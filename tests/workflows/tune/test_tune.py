"""``robustarm tune`` end to end on tiny budgets: a few trials, a handful of plants, 0.3 s runs.

The study's bookkeeping (resume after a kill, two processes on one study, the seed), the
outputs' contract (a constraint marked "every" on every hold-out plant, best.toml re-running to
its reported score) and bad files (one line, exit 2, no folder).
"""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from robustarm.cli import main
from robustarm.config import ConfigError, load_experiment
from robustarm.workflows.tune import load_tuning, score_design, tune
from robustarm.workflows.tune.plants import evaluate
from robustarm.workflows.tune.scoring import score

TINY = """
base = "seed_adaptive_k1000_eps007"
uncertainty = "seed_uncertain_30pct"
samples = 4
holdout = 6
seed = 7
trials = 4
[set]
"simulation.t_final" = 0.3
[[parameters]]
type = "natural"
omega_n = [3.0, 20.0]
zeta = [0.5, 2.0]
[[parameters]]
type = "float"
target = "controller.rho.rate"
low = 10.0
high = 3000.0
log = true
[[objectives]]
metric = "late_max_error"
statistic = "p95"
[[constraints]]
metric = "max_torque"
max = [12000.0, 5000.0]
at = "every"
"""


def _file(folder: Path, text: str = TINY, name: str = "tiny.toml") -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def tuned(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    folder = tmp_path_factory.mktemp("tune")
    outcome = tune(_file(folder), folder / "out", threads=1, quiet=True)
    return folder, outcome.report


def test_contract(tuned: tuple[Path, dict]) -> None:
    folder, _report = tuned
    out = folder / "out"
    for name in ("tuning.json", "best.toml", "study.sqlite"):
        assert (out / name).is_file(), name
    data = json.loads((out / "tuning.json").read_text(encoding="utf-8"))
    assert data["objective"].startswith("minimize p95 of late_max_error")
    assert data["trials"]["in_study"] == 4
    assert set(data["best_params"]) == {"omega_n[1]", "zeta[1]", "omega_n[2]", "zeta[2]", "rate"}
    for part in ("start", "best"):
        held = data[part]["holdout"]
        assert held["size"] == 6
        for stat in ("mean", "p50", "p95", "max"):
            assert stat in held["metrics"]["late_max_error"]
    # The start was trial 0, so the best is no worse on the tuning plants.
    assert data["best"]["value"][0] <= data["start"]["value"][0]


def test_every_constraint_holds_on_every_holdout_plant(tuned: tuple[Path, dict]) -> None:
    folder, report = tuned
    tuning = load_tuning(folder / "tiny.toml")
    assert report["best"]["holdout"]["constraints"][0]["met"]
    ev = evaluate(tuning.plants(holdout=True), tuning.design(report["best_params"]))
    assert ev.metrics["max_torque"].shape == (6, 2)
    assert np.all(ev.metrics["max_torque"] <= np.array([12000.0, 5000.0]))


def test_best_toml_reruns_to_the_reported_score(tuned: tuple[Path, dict]) -> None:
    folder, report = tuned
    best = folder / "out" / "best.toml"
    load_experiment(best)  # a valid experiment file, as robustarm run reads it
    tuning = load_tuning(folder / "tiny.toml")
    again = score_design(tuning, best)
    assert again.values == pytest.approx(report["best"]["value"], rel=1e-12)
    held = score_design(tuning, best, holdout=True)
    assert held.values == pytest.approx(report["best"]["holdout"]["value"], rel=1e-12)


def test_reproducible_from_the_seed(tuned: tuple[Path, dict], tmp_path: Path) -> None:
    folder, report = tuned
    again = tune(load_tuning(folder / "tiny.toml"), tmp_path / "again", threads=1, quiet=True)
    assert again.report["best_params"] == report["best_params"]
    assert again.report["best"]["value"] == report["best"]["value"]


def _trials(path: Path) -> list:
    import optuna

    storage = optuna.storages.RDBStorage(f"sqlite:///{path}")
    summaries = optuna.get_all_study_summaries(storage)
    assert len(summaries) <= 1
    if not summaries:
        return []
    return optuna.load_study(study_name=summaries[0].study_name, storage=storage).get_trials()


def _complete(db: Path) -> int:
    """A's finished trials, read with plain sqlite3 (an Optuna storage opened here while A
    creates the schema would race it)."""
    if not db.is_file():
        return 0
    try:
        with sqlite3.connect(db, timeout=30) as connection:
            rows = connection.execute("SELECT COUNT(*) FROM trials WHERE state = 'COMPLETE'")
            return int(rows.fetchone()[0])
    except sqlite3.OperationalError:  # no trials table yet
        return 0


@pytest.fixture(scope="module")
def shared(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """A study that process A (a subprocess) starts, process B (this one) joins, A is killed
    in, and C (this one again) resumes."""
    import optuna

    folder = tmp_path_factory.mktemp("shared")
    path = _file(folder)
    out = folder / "out"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    a = subprocess.Popen(
        [sys.executable, "-m", "robustarm", "tune", str(path), "--out", str(out), "--trials",
         "1000", "--threads", "1", "--quiet"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    db = out / "study.sqlite"
    deadline = time.monotonic() + 240
    complete = optuna.trial.TrialState.COMPLETE
    while time.monotonic() < deadline:
        if _complete(db) >= 2:
            break
        assert a.poll() is None, a.stderr.read() if a.stderr else ""
        time.sleep(0.2)
    before = {t.number: t.params for t in _trials(db) if t.state == complete}
    # B joins the running study for 2 s (at least one trial: the clock is read before each).
    tune(load_tuning(path), out, resume=True, threads=1, trials=10**6, timeout=2.0, quiet=True)
    a.send_signal(signal.SIGKILL)
    a.wait(timeout=30)
    joined = _trials(db)
    tune(load_tuning(path), out, resume=True, threads=1, trials=len(joined) + 2, quiet=True)
    return {"before": before, "joined": joined, "after": _trials(db)}


def test_two_processes_on_one_study_file_give_one_study(shared: dict) -> None:
    trials = shared["joined"]
    numbers = [t.number for t in trials]
    assert numbers == list(range(len(numbers)))  # one numbering: one study
    processes = {t.user_attrs.get("process") for t in trials}
    assert len(processes) >= 2  # A's trials and B's


def test_resume_after_a_kill_continues_the_same_study(shared: dict) -> None:
    after = {t.number: t for t in shared["after"]}
    for number, params in shared["before"].items():
        assert after[number].params == params  # the trials before the kill are kept
    assert len(after) == len(shared["joined"]) + 2


BAD = [
    ("colour = 1\n", "colour: unknown key in the tuning file"),
    (TINY.replace('metric = "late_max_error"', 'metric = "error"'), "objectives.metric = 'error'"),
    (TINY.replace("low = 10.0", "low = 5000.0"), "expected finite low < high"),
    (TINY.replace('target = "controller.rho.rate"', 'target = "controller.rho.rat"'), "rat"),
    (TINY.replace("omega_n = [3.0, 20.0]", "omega_n = [3.0]"), "expected [low, high]"),
    (TINY.replace('statistic = "p95"', 'statistic = "q95"'), "statistic = 'q95'"),
]


@pytest.mark.parametrize(("text", "words"), BAD)
def test_bad_files_one_line_exit_2_no_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, words: str
) -> None:
    path = _file(tmp_path, text)
    out = tmp_path / "out"
    assert main(["tune", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err
    assert not out.exists()


def test_two_objectives_give_a_pareto_front(tmp_path: Path) -> None:
    text = TINY.replace("trials = 4", 'trials = 4\nsampler = "nsga2"') + (
        '[[objectives]]\nmetric = "torque_total_variation"\nstatistic = "p95"\n'
    )
    outcome = tune(_file(tmp_path, text), tmp_path / "out", threads=1, quiet=True)
    front = outcome.report["pareto"]
    assert front and (tmp_path / "out" / "pareto.png").is_file()
    values = [tuple(p["values"]) for p in front]
    for a in values:  # no member of the front dominates another
        assert not any(b != a and b[0] <= a[0] and b[1] <= a[1] for b in values)


def test_report_shows_the_tuning(tuned: tuple[Path, dict]) -> None:
    from robustarm.output.report import write_report

    page = write_report(tuned[0] / "out").read_text(encoding="utf-8")
    assert "Tuning tiny" in page and "summary.md" in page and "data:image/png" in page


def test_a_dask_cluster_scores_the_trials_of_one_study(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        out = tmp_path / "dask"
        outcome = tune(
            load_tuning(_file(tmp_path)), out, quiet=True, cluster=cluster.scheduler_address
        )
    trials = _trials(out / "study.sqlite")
    assert outcome.trials_run == 4 == len(trials)
    assert all(t.state.name == "COMPLETE" for t in trials)
    report = json.loads((out / "tuning.json").read_text())
    assert report["trials"]["complete"] == 4 and report["best_params"]
    # The best trial's value is its design's score, recomputed here on the same plants.
    best = min(trials, key=lambda t: t.values[0])
    tuning = load_tuning(_file(tmp_path))
    again = score(evaluate(tuning.plants(), tuning.design(best.params)), tuning.file.objectives,
                  tuning.file.constraints)  # fmt: skip
    assert again.values[0] == pytest.approx(best.values[0], rel=1e-12)


def test_an_unreachable_cluster_is_refused_before_the_folder(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot connect"):
        tune(load_tuning(_file(tmp_path)), tmp_path / "never", cluster="tcp://127.0.0.1:9")
    assert not (tmp_path / "never").exists()


def test_the_tuning_plants_are_the_campaigns_runs(tmp_path: Path) -> None:
    """With no design overrides, tuning plant j is the uncertainty campaign's run j (the same
    draws and sensor-noise seed: one sampling code path)."""
    from robustarm.workflows.campaign.sampling import run_spec
    from robustarm.workflows.tune.plants import design_configs

    tuning = load_tuning(_file(tmp_path))
    plants = tuning.plants()
    configs = design_configs(plants, [])
    assert len(configs) == plants.size
    for j, config in enumerate(configs):
        assert config == run_spec(tuning.campaign, j).config
